// visforce: the command line.
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "visforce/output.hpp"
#include "visforce/scenario.hpp"
#include "visforce/simulation.hpp"
#include "visforce/version.hpp"

namespace {

namespace fs = std::filesystem;
using visforce::Scenario;

// Exit statuses of every command.
constexpr int kOk = 0;
constexpr int kInternal = 1;
constexpr int kBadInput = 2;
constexpr int kAssumptionBroken = 3;

int report(const visforce::ScenarioError& e) {
  for (const auto& p : e.problems()) std::cerr << "error: " << p << "\n";
  return kBadInput;
}

int run(const std::string& file, const std::vector<std::string>& sets, const std::string& out_dir, bool dump) {
  const Scenario sc = visforce::load_scenario_file(file, sets);
  if (dump) {
    std::cout << visforce::scenario_to_yaml(sc);
    return kOk;
  }
  const fs::path dir = out_dir.empty() ? fs::path("out") / sc.name : fs::path(out_dir);
  const visforce::ClosedLoop loop = visforce::make_closed_loop(sc);
  const visforce::SimulationResult r = visforce::simulate(loop, visforce::initial_state(sc), sc.simulation);
  fs::create_directories(dir);
  visforce::write_file_atomically(dir / "trajectory.csv", visforce::trajectory_csv(r));
  visforce::write_file_atomically(dir / "summary.json", visforce::run_summary(sc, loop, r).dump(2) + "\n");
  for (const auto& e : r.events) std::cerr << "event at t = " << e.t << " s: " << e.kind << ": " << e.detail << "\n";
  std::cerr << sc.name << ": " << visforce::to_string(r.status) << ", " << r.samples.size() << " samples, "
            << r.steps << " steps -> " << dir.string() << "\n";
  return r.status == visforce::RunStatus::ok ? kOk : kAssumptionBroken;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"visforce: passivity-based visual force feedback control of a two-link planar arm"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(visforce::kVersion));

  std::string file, out_dir;
  std::vector<std::string> sets;
  bool dump = false;

  CLI::App* run_cmd = app.add_subcommand("run", "simulate a scenario, write trajectory.csv and summary.json");
  run_cmd->add_option("scenario", file, "scenario file (YAML)")->required();
  run_cmd->add_option("--out", out_dir, "output folder (default out/<name>)");
  run_cmd->add_option("--set", sets, "override a key, e.g. --set controller.K_p=[5,2.5]")->take_all();
  run_cmd->add_flag("--dump-scenario", dump, "print the resolved scenario as YAML and exit");

  CLI::App* validate_cmd = app.add_subcommand("validate", "check a scenario file, write nothing");
  validate_cmd->add_option("scenario", file, "scenario file (YAML)")->required();
  validate_cmd->add_option("--set", sets, "override a key before validation")->take_all();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kOk : kBadInput;
  }

  try {
    if (*run_cmd) return run(file, sets, out_dir, dump);
    if (*validate_cmd) {
      const Scenario sc = visforce::load_scenario_file(file, sets);
      std::cout << file << ": valid (" << sc.name << ")\n";
      return kOk;
    }
  } catch (const visforce::ScenarioError& e) {
    return report(e);
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << "\n";
    return kInternal;
  }
  return kInternal;
}
