// `visforce view`: the local web viewer (src/view, docs/viewer.md).
#include <spawn.h>

#include <iostream>
#include <memory>

#include "commands.hpp"
#include "visforce/config.hpp"
#if VISFORCE_HAS_VIEW
#include "visforce/view/view_server.hpp"
#endif

extern char** environ;

namespace visforce::cli {
#if VISFORCE_HAS_VIEW
namespace {

// The scenario shown when none is given: camera_30hz, installed beside the command or in the source tree.
std::string default_scenario() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  for (const std::filesystem::path& p :
       {exe.parent_path().parent_path() / "share/visforce/scenarios/camera_30hz.yaml",
        std::filesystem::path("scenarios/camera_30hz.yaml")}) {
    if (std::filesystem::exists(p)) return p.string();
  }
  throw BadInput("visforce view: no scenario given, and scenarios/camera_30hz.yaml is not here: name one");
}

bool loopback(const std::string& host) { return host == "127.0.0.1" || host == "localhost" || host == "::1"; }

// Opens `url` in the desktop's browser, if there is one; a failure is a message, not an error.
void open_browser(const std::string& url) {
  const char* argv[] = {"xdg-open", url.c_str(), nullptr};
  pid_t pid = 0;
  if (posix_spawnp(&pid, "xdg-open", nullptr, nullptr, const_cast<char**>(argv), environ) != 0) {
    std::cerr << "visforce view: cannot start xdg-open; open " << url << " yourself\n";
  }
}

}  // namespace
#endif

Command add_view(CLI::App& app) {
  struct Options {
    std::string file, host = "127.0.0.1", out_dir;
    std::vector<std::string> sets;
    int port = 0;
    bool open = false;
    double max_duration = 120;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("view", "a local web page where the arm moves, the plots follow and the numbers are sliders");
  cmd->add_option("scenario", o->file, "scenario file (YAML; default scenarios/camera_30hz.yaml)");
  add_set_option(cmd, o->sets, "sensing.camera.latency=0.05");
  cmd->add_option("--host", o->host, "address to listen on (default 127.0.0.1: this machine only)");
  cmd->add_option("--port", o->port, "port (default 0: a free one, printed)")->check(CLI::Range(0, 65535));
  cmd->add_option("--out", o->out_dir, "folder the page's Save writes scenarios and run folders to (default: none)")
      ->type_name("DIR");
  cmd->add_option("--max-duration", o->max_duration, "longest simulation.duration a request may ask for [s]")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--open", o->open, "open the page in the desktop's browser");
  cmd->footer("Example: visforce view scenarios/camera_30hz.yaml --open\nExit status: 0 the server stopped; 130 "
              "stopped by Ctrl-C; 2 bad input; 1 the address cannot be bound or the page's files read (docs/command-line.md)");
  return {cmd, [o]() -> int {
#if VISFORCE_HAS_VIEW
            const std::string file = o->file.empty() ? default_scenario() : o->file;
            view::ViewLimits limits;
            limits.max_duration = o->max_duration;
            auto api = std::make_shared<const view::ViewApi>(file, o->sets, limits);
            view::ServerOptions options;
            options.host = o->host;
            options.port = o->port;
            options.out_dir = o->out_dir;
            std::unique_ptr<view::ViewServer> server;
            try {
              options.web_root = view::default_web_root();
              server = std::make_unique<view::ViewServer>(api, options);
            } catch (const std::runtime_error& e) {  // a port in use, the page's files missing
              std::cerr << "error: " << e.what() << "\n";
              return kFileError;
            }
            if (!loopback(o->host)) {
              std::cerr << "warning: visforce view listens on " << o->host
                        << ": anyone who reaches this address can run scenarios on this machine\n";
            }
            std::cout << "visforce view: " << server->url() << " (Ctrl-C stops)" << std::endl;
            if (o->open) open_browser(server->url());
            return server->serve() ? kOk : kFileError;
#else
            (void)o;
            throw BadInput("visforce view: this visforce was built without the viewer (VISFORCE_WITH_VIEW=OFF)");
#endif
          }};
}

}  // namespace visforce::cli
