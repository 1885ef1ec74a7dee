// The viewer's HTTP server on cpp-httplib: a fixed table of static files and the API's routes.
#include "visforce/view/view_server.hpp"

#include <httplib.h>
#include <unistd.h>

#include <array>
#include <fstream>
#include <map>
#include <vector>
#include <sstream>
#include <stdexcept>

#include "visforce/io/output.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/report/plot.hpp"
#include "visforce/run/run_scenario.hpp"
#include "visforce/run/write_run.hpp"

#ifndef VISFORCE_VIEW_BUILD_ROOT
#define VISFORCE_VIEW_BUILD_ROOT ""
#endif
#ifndef VISFORCE_VIEW_INSTALL_ROOT
#define VISFORCE_VIEW_INSTALL_ROOT ""
#endif

namespace visforce::view {
namespace {

using json = nlohmann::ordered_json;

struct StaticFile {
  const char* url;
  const char* file;  ///< relative to the web root
  const char* type;
};

// Every file the server answers; any other path is 404 (no request path touches the file system).
constexpr std::array<StaticFile, 6> kStaticFiles{{
    {"/", "index.html", "text/html; charset=utf-8"},
    {"/view.js", "view.js", "text/javascript; charset=utf-8"},
    {"/view.css", "view.css", "text/css; charset=utf-8"},
    {"/lib/three.min.js", "lib/three.min.js", "text/javascript; charset=utf-8"},
    {"/lib/dygraph.min.js", "lib/dygraph.min.js", "text/javascript; charset=utf-8"},
    {"/lib/dygraph.min.css", "lib/dygraph.min.css", "text/css; charset=utf-8"},
}};

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("visforce view: cannot read " + path.string());
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// JSON text; invalid UTF-8 (a value echoed in a message) replaced, never thrown.
std::string text_of(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

Reply json_answer(int status, const json& body) { return {status, "application/json", text_of(body)}; }

void send(httplib::Response& res, const Reply& reply) {
  res.status = reply.status;
  res.set_content(reply.body, reply.content_type.c_str());
}

// A scenario's name as a file name: letters, digits, '_', '-' and '.', not starting with '.'.
bool safe_name(const std::string& name) {
  if (name.empty() || name.size() > 128 || name.front() == '.') return false;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                    c == '-' || c == '.';
    if (!ok) return false;
  }
  return true;
}

}  // namespace

std::filesystem::path default_web_root() {
  // Beside the running program (an installed visforce moved with its prefix), where it was
  // installed (the Python package's interpreter runs from elsewhere), or the build tree.
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  std::vector<std::filesystem::path> places;
  if (!ec) places.push_back(exe.parent_path().parent_path() / "share" / "visforce" / "view");
  for (const char* p : {VISFORCE_VIEW_INSTALL_ROOT, VISFORCE_VIEW_BUILD_ROOT}) {
    if (*p != '\0') places.emplace_back(p);
  }
  std::string tried;
  for (const auto& p : places) {
    if (std::filesystem::exists(p / "index.html")) return p;
    tried += (tried.empty() ? "" : ", ") + p.string();
  }
  throw std::runtime_error("visforce view: the page's files are in none of " + tried);
}

struct ViewServer::Impl {
  std::shared_ptr<const ViewApi> api;
  ServerOptions options;
  httplib::Server server;
  std::map<std::string, std::pair<std::string, std::string>> files;  // url -> (type, content)
  int port = 0;

  Reply save(std::string_view body) const;
};

Reply ViewServer::Impl::save(std::string_view body) const {
  if (options.out_dir.empty()) {
    return json_answer(403, json{{"error", "saving on the server needs visforce view --out DIR; the page's download needs none"}});
  }
  // {"set": [...], "what": "scenario" | "run"}: `what` is read here, the rest is the API's request.
  json request = json::parse(body.begin(), body.end(), nullptr, false);
  if (request.is_discarded() || !request.is_object()) {
    return json_answer(400, json{{"problems", {"request: must be a JSON object"}}});
  }
  const std::string what = request.value("what", std::string("scenario"));
  if (what != "scenario" && what != "run" && what != "figures") {
    return json_answer(400, json{{"problems", {"request.what = " + what + ": must be scenario, run or figures"}}});
  }
  request.erase("what");
  const std::string inner = text_of(request);
  try {
    const auto [name, yaml] = api->resolved_yaml(inner);
    if (!safe_name(name)) {
      return json_answer(400, json{{"problems", {"name = " + name + ": a saved file's name must be letters, digits, _, - and ."}}});
    }
    std::filesystem::create_directories(options.out_dir);
    std::filesystem::path written;
    if (what == "scenario") {
      written = options.out_dir / (name + ".yaml");
      write_file_atomically(written, yaml);
    } else {
      // The run folder, as visforce run writes it; with its figures, as visforce plot draws them.
      const Scenario sc = load_scenario_text(yaml);
      written = options.out_dir / name;
      write_run(sc, run_scenario(sc), written);
      if (what == "figures") {
        PlotOptions plot;
        plot.out_dir = written / "figures";
        plot_folders({written}, plot);
        written = plot.out_dir;
      }
    }
    return json_answer(200, json{{"written", written.string()}});
  } catch (const ScenarioError& e) {
    return json_answer(400, json{{"problems", e.problems()}});
  } catch (const std::exception& e) {
    return json_answer(500, json{{"error", e.what()}});
  }
}

ViewServer::ViewServer(std::shared_ptr<const ViewApi> api, ServerOptions options) : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.api = std::move(api);
  s.options = std::move(options);
  for (const StaticFile& f : kStaticFiles) s.files[f.url] = {f.type, read_file(s.options.web_root / f.file)};

  const std::size_t body_limit = s.api->limits().max_request_bytes;
  s.server.set_payload_max_length(body_limit);
  const int threads = std::max(2, s.options.threads);
  s.server.new_task_queue = [threads] { return new httplib::ThreadPool(static_cast<std::size_t>(threads)); };
  s.server.set_keep_alive_timeout(2);
  s.server.set_read_timeout(10);
  s.server.set_write_timeout(30);

  s.server.set_pre_routing_handler([&s](const httplib::Request& req, httplib::Response& res) {
    if (req.method == "GET" || req.method == "HEAD") {
      const auto f = s.files.find(req.path);
      if (f == s.files.end() && req.path.rfind("/api/", 0) != 0) {
        res.status = 404;
        res.set_content(text_of(json{{"error", "no such page: " + req.path}}), "application/json");
        return httplib::Server::HandlerResponse::Handled;
      }
      if (f != s.files.end()) {
        res.set_header("Cache-Control", "no-cache");
        res.set_content(f->second.second, f->second.first.c_str());
        return httplib::Server::HandlerResponse::Handled;
      }
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
  s.server.Get("/api/scenario", [&s](const httplib::Request&, httplib::Response& res) { send(res, s.api->scenario()); });
  s.server.Post("/api/validate", [&s](const httplib::Request& req, httplib::Response& res) { send(res, s.api->validate(req.body)); });
  s.server.Post("/api/run", [&s](const httplib::Request& req, httplib::Response& res) { send(res, s.api->run(req.body)); });
  s.server.Post("/api/margins", [&s](const httplib::Request& req, httplib::Response& res) { send(res, s.api->margins(req.body)); });
  s.server.Post("/api/frame", [&s](const httplib::Request& req, httplib::Response& res) { send(res, s.api->frame(req.body)); });
  s.server.Post("/api/map", [&s](const httplib::Request& req, httplib::Response& res) { send(res, s.api->map(req.body)); });
  s.server.Post("/api/certify", [&s](const httplib::Request& req, httplib::Response& res) { send(res, s.api->certify(req.body)); });
  s.server.Post("/api/save", [&s](const httplib::Request& req, httplib::Response& res) { send(res, s.save(req.body)); });
  s.server.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;
    std::string why = res.status == 413 ? "request: larger than the viewer takes" : "no such route: " + req.path;
    res.set_content(text_of(json{{"error", why}}), "application/json");
  });
  s.server.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
    std::string what = "internal error";
    try {
      if (ep) std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      what += std::string(": ") + e.what();
    } catch (...) {
    }
    res.status = 500;
    res.set_content(text_of(json{{"error", what}}), "application/json");
  });

  s.port = s.options.port == 0 ? s.server.bind_to_any_port(s.options.host)
                               : (s.server.bind_to_port(s.options.host, s.options.port) ? s.options.port : -1);
  if (s.port <= 0) {
    throw std::runtime_error("visforce view: cannot listen on " + s.options.host + ":" +
                             std::to_string(s.options.port));
  }
}

ViewServer::~ViewServer() { stop(); }

int ViewServer::port() const { return impl_->port; }

std::string ViewServer::url() const {
  const std::string& h = impl_->options.host;
  const std::string host = h.find(':') != std::string::npos ? "[" + h + "]" : h;
  return "http://" + host + ":" + std::to_string(impl_->port) + "/";
}

bool ViewServer::serve() { return impl_->server.listen_after_bind(); }

void ViewServer::stop() { impl_->server.stop(); }

}  // namespace visforce::view
