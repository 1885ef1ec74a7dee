// visforce: the command line.
#include <signal.h>
#include <unistd.h>

#include <iostream>
#include <vector>

#include "commands.hpp"
#if VISFORCE_HAS_URDF
#include "visforce/io/spatial_output.hpp"
#endif
#include "progress.hpp"
#include "visforce/io/file_error.hpp"
#include "visforce/io/machine_lacks.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/io/temp_files.hpp"
#include "visforce/config.hpp"
#include "visforce/version.hpp"

namespace visforce::cli {

void ScenarioOptions::add_to(CLI::App* app, bool with_out) {
  app->add_option("scenario", file, "scenario file (YAML)")->required();
  if (with_out) app->add_option("--out", out_dir, "output folder (default out/<scenario name>)")->type_name("DIR");
  add_set_option(app, sets, "controller.K_p=[5,2.5]");
  app->add_flag("--dump-scenario", dump, "print the resolved scenario (the file, its --set overrides and the defaults) as YAML and exit, writing nothing");
}

bool ScenarioOptions::dumped(const Scenario& scenario) const {
  if (dump) std::cout << scenario_to_yaml(scenario);
  return dump;
}

#if VISFORCE_HAS_URDF
bool ScenarioOptions::dumped(const SpatialScenario& scenario) const {
  if (dump) std::cout << scenario_yaml_of(spatial_scenario_to_json(scenario));
  return dump;
}
#endif

void add_set_option(CLI::App* app, std::vector<std::string>& sets, const std::string& example) {
  app->add_option("--set", sets, "override one key of the scenario, VALUE in YAML; repeat --set for more, before or after the "
                  "scenario, e.g. --set " + example)
      ->type_name("KEY=VALUE")
      ->expected(1)
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

std::filesystem::path ScenarioOptions::output_dir(const std::string& name) const {
  return out_dir.empty() ? std::filesystem::path("out") / name : std::filesystem::path(out_dir);
}

namespace {

// SIGINT / SIGTERM: the children killed, the temporary files removed, exit 128 + the signal (130,
// 143). Async-signal-safe, on whichever thread (a oneTBB worker too) the signal lands.
extern "C" void on_interrupt(int signo) {
  visforce::clean_up_for_signal();
  ::_exit(kInterrupted + signo);
}

void install_interrupt_handlers() {
  struct sigaction action {};
  action.sa_handler = on_interrupt;
  sigemptyset(&action.sa_mask);
  sigaddset(&action.sa_mask, SIGINT);
  sigaddset(&action.sa_mask, SIGTERM);
  for (const int signo : {SIGINT, SIGTERM}) {
    struct sigaction old {};
    // A signal ignored by the parent (`nohup`, a shell's background job) stays ignored.
    if (::sigaction(signo, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    ::sigaction(signo, &action, nullptr);
  }
}

}  // namespace

}  // namespace visforce::cli

int main(int argc, char** argv) {
  using namespace visforce::cli;
  CLI::App app{"visforce: passivity-based visual force feedback control of a two-link planar arm"};
  app.require_subcommand(1);
  app.footer("Example: visforce run scenarios/paper_stability.yaml --out out/paper_stability\n"
             "Each command's --help has its own example; exit statuses and shared options: docs/command-line.md");
  app.set_version_flag("--version", std::string(visforce::kVersion));
  const std::vector<Command> commands = {add_run(app), add_validate(app), add_certify(app), add_margins(app), add_tune(app), add_export_mjcf(app), add_sweep(app), add_sweep_merge(app), add_plot(app), add_report(app), add_schema(app), add_view(app)};
  // Before the command (visforce --quiet sweep ...) or after it (visforce sweep ... --quiet).
  app.add_flag("--quiet", quiet, "no progress line (one is drawn on stderr only when it is a terminal)");
  for (const Command& c : commands) {
    c.app->add_flag("--quiet", quiet, "no progress line (one is drawn on stderr only when it is a terminal)");
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kOk : kBadInput;
  }

  install_interrupt_handlers();
  try {
    for (const Command& c : commands) {
      if (c.app->parsed()) return c.run();
    }
  } catch (const visforce::MachineLacks& e) {
    // No GL context for the rendered camera (RenderingUnavailable), no ffmpeg (FfmpegUnavailable).
    std::cerr << "error: " << e.what() << "\n";
    return kMachineLacks;
  } catch (const visforce::ScenarioError& e) {
    for (const auto& p : e.problems()) std::cerr << "error: " << p << "\n";
    return kBadInput;
  } catch (const BadInput& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kBadInput;
  } catch (const visforce::FileError& e) {
    // The machine failed (a full disk, a file-size limit, a permission): no internal error.
    std::cerr << "error: " << e.what() << "\n";
    return kFileError;
  } catch (const std::filesystem::filesystem_error& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kFileError;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << "\n";
    return kInternal;
  }
  return kInternal;
}
