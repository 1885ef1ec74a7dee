// Loads a scenario file and runs it as `visforce run` does, through run_scenario, which picks the
// plant (analytic or MuJoCo) and the integrator the file names; prints what the run ended with.
// Usage: 02_run_scenario SCENARIO.yaml [KEY=VALUE ...]   (the same overrides as `visforce run --set`)
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "visforce/io/scenario_file.hpp"
#include "visforce/run/run_scenario.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s SCENARIO.yaml [KEY=VALUE ...]\n", argv[0]);
    return 2;
  }
  visforce::Scenario scenario;
  try {
    scenario = visforce::load_scenario_file(argv[1], std::vector<std::string>(argv + 2, argv + argc));
  } catch (const visforce::ScenarioError& e) {
    for (const std::string& problem : e.problems()) std::fprintf(stderr, "%s: %s\n", argv[1], problem.c_str());
    return 2;
  }

  try {
    const visforce::RunResult result = visforce::run_scenario(scenario);
    const visforce::SimulationResult& sim = result.simulation;
    std::printf("scenario %s\n", scenario.name.c_str());
    std::printf("status %s\n", visforce::to_string(sim.status));
    std::printf("samples %zu\n", sim.samples.size());
    std::printf("events %zu\n", sim.events.size());
    std::printf("final_t %.17g\n", sim.final_time);
    // The augmented state starts with q1, q2, q̇1, q̇2 (sim/closed_loop.hpp).
    std::printf("final_q %.17g %.17g\n", sim.final_state[0], sim.final_state[1]);
    if (!sim.samples.empty()) {
      const visforce::LoopSample& last = sim.samples.back();
      std::printf("final_force %.17g %.17g\n", last.F[0], last.F[1]);
      std::printf("final_s %.17g %.17g\n", last.s[0], last.s[1]);
    }
    return sim.status == visforce::RunStatus::ok ? 0 : 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", argv[1], e.what());
    return 2;
  }
}
