// examples/00_quickstart.cpp: a scenario with one gain changed, run as `visforce run` runs it.
#include <cstdio>

#include "visforce/io/scenario_file.hpp"
#include "visforce/run/run_scenario.hpp"

int main() {
  const visforce::Scenario sc = visforce::load_scenario_file("scenarios/paper_stability.yaml", {"controller.K_xi=[0.5,0.5]"});
  const visforce::RunResult run = visforce::run_scenario(sc);
  const visforce::LoopSample& last = run.simulation.samples.back();
  std::printf("%s: F_x = %.6f N, image error %.3g px\n", visforce::to_string(run.simulation.status), last.F[0], last.s[1]);
}
