// The paper's loop on a URDF arm (the chain layer) against the closed form: one controller update, one
// closed-loop right-hand side and a whole paper_stability run on models/two_link.urdf (compare
// bench_closed_loop.cpp's BM_ControllerUpdate, BM_ClosedLoopRhs, BM_PaperStabilitySimulate on the
// closed-form TwoLinkArm, the same arm), and the right-hand side of the three-link planar arm.
#include <benchmark/benchmark.h>

#include <string>

#include "visforce/chain/chain_scenario.hpp"
#include "visforce/chain/chain_simulation.hpp"
#include "visforce/io/scenario_file.hpp"

namespace {

using namespace visforce;

Scenario paper_stability() { return load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/paper_stability.yaml"); }

PlanarChain chain(const std::string& file, const std::string& tip, double gravity) {
  return PlanarChain(RobotModel::from_urdf({VISFORCE_SOURCE_DIR "/models/" + file, "base_link", tip, "tool",
                                            "camera_optical", Eigen::Vector3d(0, -gravity, 0)}));
}

// paper_stability's loop on two_link.urdf (its gravity, 0, along −Y_w).
ChainClosedLoop two_link_loop() {
  const Scenario sc = paper_stability();
  return make_chain_loop(sc, chain("two_link.urdf", "link2", sc.plant.arm.gravity));
}

// The state of bench_closed_loop.cpp's mid_transient_state().
ChainState mid_transient_state() { return {1.6, -1.7, 0.4, -0.8, 0.0, 0.0, 0.0}; }

void BM_ChainControllerUpdateTwoLinkUrdf(benchmark::State& state) {
  const ChainClosedLoop loop = two_link_loop();
  ChainControllerOutput out = loop.controller().make_output();
  const Eigen::Vector2d q(1.6, -1.7), dq(0.4, -0.8);
  const ChainMeasurement m{0.5, q, dq, Vec2(3.0, 0.0), Vec2(12.0, -250.0)};
  for (auto _ : state) {
    loop.controller().update(m, out);
    benchmark::DoNotOptimize(out.tau.data());
  }
}
BENCHMARK(BM_ChainControllerUpdateTwoLinkUrdf);

void BM_ChainClosedLoopRhsTwoLinkUrdf(benchmark::State& state) {
  const ChainClosedLoop loop = two_link_loop();
  ChainLoopWorkspace w = loop.make_workspace();
  ChainState x = mid_transient_state(), dx(x.size());
  for (auto _ : state) {
    benchmark::DoNotOptimize(x.data());
    loop.rhs(x, dx, 0.5, w);
    benchmark::DoNotOptimize(dx.data());
  }
}
BENCHMARK(BM_ChainClosedLoopRhsTwoLinkUrdf);

void BM_ChainClosedLoopRhsThreeLink(benchmark::State& state) {
  const PlanarChain arm = chain("three_link_planar.urdf", "link3", 9.81);
  ChainControllerParameters cp;
  cp.K_xi = Eigen::Vector3d::Constant(0.1);
  cp.K_p = Eigen::Vector3d(1.0, 0.5, 0.2);
  ChainPlantParameters pp;
  pp.wall.rest_point = Vec2(0.5, 0.0);
  const ChainClosedLoop loop(arm, pp, ChainController(arm, cp), ChainOutputWeights{Eigen::Vector3d::Ones(), Vec2::Ones()});
  ChainLoopWorkspace w = loop.make_workspace();
  ChainState x = loop.initial_state(Eigen::Vector3d(0.2, 1.0, -1.1), Eigen::Vector3d(0.4, -0.8, 0.3)), dx(x.size());
  for (auto _ : state) {
    benchmark::DoNotOptimize(x.data());
    loop.rhs(x, dx, 0.5, w);
    benchmark::DoNotOptimize(dx.data());
  }
}
BENCHMARK(BM_ChainClosedLoopRhsThreeLink);

void BM_ChainPaperStabilitySimulateTwoLinkUrdf(benchmark::State& state) {
  const Scenario sc = paper_stability();
  const ChainClosedLoop loop = two_link_loop();
  const ChainState x0 = chain_initial_state(sc, loop);
  for (auto _ : state) benchmark::DoNotOptimize(simulate(loop, x0, sc.simulation).samples.size());
}
BENCHMARK(BM_ChainPaperStabilitySimulateTwoLinkUrdf)->Unit(benchmark::kMillisecond);

}  // namespace
