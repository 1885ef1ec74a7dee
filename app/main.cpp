// visforce: the command line.
#include <array>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "visforce/certify.hpp"
#include "visforce/output.hpp"
#include "visforce/tune.hpp"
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

int certify(const std::string& file, const std::vector<std::string>& sets, const std::string& out_dir,
            bool worst_case) {
  const Scenario sc = visforce::load_scenario_file(file, sets);
  const fs::path dir = out_dir.empty() ? fs::path("out") / sc.name : fs::path(out_dir);
  const visforce::Certificate c = visforce::certify(sc, worst_case);
  fs::create_directories(dir);
  visforce::write_file_atomically(dir / "certificate.json", visforce::certificate_json(c).dump(2) + "\n");
  std::cout << visforce::certificate_table(c) << "-> " << (dir / "certificate.json").string() << "\n";
  return kOk;
}

// "[lo,hi]" or "lo,hi" -> {lo, hi}; false when it is neither.
bool parse_bounds(const std::string& text, std::array<double, 2>& out) {
  std::string t;
  for (char ch : text) {
    if (ch != '[' && ch != ']' && ch != ' ') t += ch;
  }
  char* end = nullptr;
  const double lo = std::strtod(t.c_str(), &end);
  if (end == t.c_str() || *end != ',') return false;
  const char* rest = end + 1;
  const double hi = std::strtod(rest, &end);
  if (end == rest || *end != '\0') return false;
  out = {lo, hi};
  return true;
}

int tune(const std::string& file, const std::vector<std::string>& sets, const std::string& out_dir,
         const std::string& loop, const std::vector<std::string>& bounds) {
  const Scenario sc = visforce::load_scenario_file(file, sets);
  visforce::TuneOptions o;
  if (loop != "known" && loop != "unknown") {
    std::cerr << "error: --loop = " << loop << ": must be one of known | unknown\n";
    return kBadInput;
  }
  o.loop = loop == "known" ? visforce::TargetVelocity::known : visforce::TargetVelocity::unknown;
  for (const std::string& b : bounds) {
    const auto eq = b.find('=');
    const std::string key = b.substr(0, eq);
    std::array<double, 2> range{};
    if (eq == std::string::npos || (key != "K_xi" && key != "K_p") || !parse_bounds(b.substr(eq + 1), range)) {
      std::cerr << "error: --bounds " << b << ": must read K_xi=[lo,hi] or K_p=[lo,hi]\n";
      return kBadInput;
    }
    (key == "K_xi" ? o.K_xi_bounds : o.K_p_bounds) = range;
  }
  const visforce::TuneResult r = visforce::tune(sc, o);
  const fs::path dir = out_dir.empty() ? fs::path("out") / r.tuned.name : fs::path(out_dir);
  auto g = [](const std::optional<double>& v) { return v ? std::to_string(*v) : std::string("none (not certifiable)"); };
  nlohmann::ordered_json j;
  j["scenario"] = sc.name;
  j["loop"] = loop;
  j["bounds"] = {{"K_xi", o.K_xi_bounds}, {"K_p", o.K_p_bounds}};
  j["before"] = {{"K_xi", {r.K_xi_before[0], r.K_xi_before[1]}}, {"K_p", {r.K_p_before[0], r.K_p_before[1]}},
                 {"gamma_region", r.gamma_before ? nlohmann::ordered_json(*r.gamma_before) : nullptr}};
  j["after"] = {{"K_xi", {r.K_xi[0], r.K_xi[1]}}, {"K_p", {r.K_p[0], r.K_p[1]}},
                {"gamma_region", r.gamma_after ? nlohmann::ordered_json(*r.gamma_after) : nullptr}};
  j["evaluations"] = r.evaluations;
  fs::create_directories(dir);
  visforce::write_file_atomically(dir / "tune.json", j.dump(2) + "\n");
  visforce::write_file_atomically(dir / (r.tuned.name + ".yaml"), visforce::scenario_to_yaml(r.tuned));
  std::cout << sc.name << ", " << loop << " loop, region gamma: " << g(r.gamma_before) << " -> " << g(r.gamma_after)
            << "\n  K_xi = [" << r.K_xi[0] << ", " << r.K_xi[1] << "], K_p = [" << r.K_p[0] << ", " << r.K_p[1]
            << "]  (" << r.evaluations << " evaluations)\n-> " << (dir / (r.tuned.name + ".yaml")).string() << "\n";
  return kOk;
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

  bool no_worst_case = false;
  CLI::App* certify_cmd =
      app.add_subcommand("certify", "certify Theorems 1 and 2 for both loops, write certificate.json");
  certify_cmd->add_option("scenario", file, "scenario file (YAML)")->required();
  certify_cmd->add_option("--out", out_dir, "output folder (default out/<name>)");
  certify_cmd->add_option("--set", sets, "override a key, e.g. --set analysis.gamma=3")->take_all();
  certify_cmd->add_flag("--no-worst-case", no_worst_case, "skip the worst-case search");

  std::string loop = "unknown";
  std::vector<std::string> bounds;
  CLI::App* tune_cmd = app.add_subcommand("tune", "choose K_xi and K_p that minimise the certified gamma over the region");
  tune_cmd->add_option("scenario", file, "scenario file (YAML)")->required();
  tune_cmd->add_option("--out", out_dir, "output folder (default out/<name>_tuned)");
  tune_cmd->add_option("--set", sets, "override a key before tuning")->take_all();
  tune_cmd->add_option("--loop", loop, "known | unknown (default unknown, the implementable loop)");
  tune_cmd->add_option("--bounds", bounds, "bounds on each gain, e.g. --bounds K_xi=[0.1,100] K_p=[0.1,100]")
      ->take_all();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kOk : kBadInput;
  }

  try {
    if (*run_cmd) return run(file, sets, out_dir, dump);
    if (*certify_cmd) return certify(file, sets, out_dir, !no_worst_case);
    if (*tune_cmd) return tune(file, sets, out_dir, loop, bounds);
    if (*validate_cmd) {
      const Scenario sc = visforce::load_scenario_file(file, sets);
      std::cout << file << ": valid (" << sc.name << ")\n";
      return kOk;
    }
  } catch (const visforce::ScenarioError& e) {
    return report(e);
  } catch (const std::invalid_argument& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << "\n";
    return kInternal;
  }
  return kInternal;
}
