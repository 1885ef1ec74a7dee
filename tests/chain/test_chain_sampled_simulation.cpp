// The sampled loop of a planar chain (simulate_sampled on ChainClosedLoop): on models/two_link.urdf
// it runs camera_30hz as the closed-form arm's sampled loop does, with every sensor effect and with
// either integrator, and observer_30hz's estimated loop, sampled and continuous; on the redundant three-link arm it converges under a 30 Hz camera one frame
// late, holds each joint within its URDF effort limit, and counts its ticks and frames.
#include "visforce/chain/chain_sampled_simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "chain/chain_fixtures.hpp"
#include "visforce/sim/sampled_simulation.hpp"

namespace visforce {
namespace {

using test::vec;

void check_same_sampled_run(Scenario sc, const char* what) {
  const ClosedLoop closed = make_closed_loop(sc);
  const ChainClosedLoop chain = test::two_link_chain_loop(sc);
  const SimulationResult a = simulate(sc, closed);
  const ChainSimulationResult b = simulate(sc, chain);
  ASSERT_EQ(a.samples.size(), b.samples.size()) << what;
  EXPECT_EQ(a.status, b.status) << what;
  ASSERT_EQ(a.events.size(), b.events.size()) << what;
  for (std::size_t i = 0; i < a.events.size(); ++i) {
    EXPECT_EQ(a.events[i].kind, b.events[i].kind) << what;
    EXPECT_EQ(a.events[i].t, b.events[i].t) << what;
  }
  ASSERT_EQ(a.sensing.has_value(), b.sensing.has_value()) << what;
  if (a.sensing) {
    EXPECT_EQ(a.sensing->ticks, b.sensing->ticks) << what;
    EXPECT_EQ(a.sensing->frames_lost, b.sensing->frames_lost) << what;
    EXPECT_EQ(a.sensing->frames_used, b.sensing->frames_used) << what;
    EXPECT_EQ(a.sensing->saturated_ticks, b.sensing->saturated_ticks) << what;
  }
  ASSERT_EQ(a.observer.has_value(), b.observer.has_value()) << what;
  if (a.observer) {
    EXPECT_EQ(a.observer->updates, b.observer->updates) << what;
    // The estimate's error energy [m²/s] and largest position error [m], from two runs equal to
    // rounding: relative 1e-9, with the energies' scale (1e-4 m²/s) as their floor.
    EXPECT_NEAR(a.observer->velocity_error_energy, b.observer->velocity_error_energy,
                1e-9 * std::max(1e-4, a.observer->velocity_error_energy)) << what;
    EXPECT_NEAR(a.observer->max_position_error, b.observer->max_position_error, 1e-9) << what;
  }
  double dq = 0, dtau = 0, ds = 0, dage = 0, dhat = 0, tau_peak = 0;
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    const LoopSample& x = a.samples[k];
    const ChainSample& y = b.samples[k];
    ASSERT_EQ(x.t, y.t);
    dq = std::max(dq, (vec(x.q) - y.q).cwiseAbs().maxCoeff());
    dtau = std::max(dtau, (vec(x.tau) - y.tau).cwiseAbs().maxCoeff());
    tau_peak = std::max(tau_peak, x.tau.cwiseAbs().maxCoeff());
    ds = std::max(ds, (x.s_used - y.s_used).cwiseAbs().maxCoeff());
    dage = std::max(dage, std::abs(x.frame_age - y.frame_age));
    dhat = std::max({dhat, (x.p_wo_hat - y.p_wo_hat).cwiseAbs().maxCoeff(), (x.dp_wo_hat - y.dp_wo_hat).cwiseAbs().maxCoeff()});
  }
  std::printf("[ measured ] %s on two_link.urdf vs TwoLinkArm, %zu samples: max|dq| %.3g rad, max|d tau| %.3g N m, "
              "max|d s_used| %.3g, max|d estimate| %.3g; steps %llu vs %llu\n",
              what, a.samples.size(), dq, dtau, ds, dhat, static_cast<unsigned long long>(a.steps),
              static_cast<unsigned long long>(b.steps));
  // The two right-hand sides and laws differ by rounding (~1e-13 relative, test_chain_loop); the
  // schedule, the noise draws and the frames are the same, so the runs differ by that rounding
  // carried along, far below the integrator's own error. s_used is in N and px (hundreds of px).
  EXPECT_LT(dq, 1e-9) << what;
  EXPECT_LT(dtau, 1e-9 * std::max(1.0, tau_peak)) << what;
  EXPECT_LT(ds, 1e-9 * 300) << what;
  EXPECT_EQ(dage, 0.0) << what;  // the frame in use at each tick is the same
  EXPECT_LT(dhat, 1e-9) << what;  // the observer's estimate [m, m/s]: from the same frames to rounding
}

// A camera that sees the model's image 0.25 px off and loses frame 3: what a FrameSource gives the
// loop, without rendering.
class OffsetSource final : public FrameSource {
 public:
  FrameCapture capture(std::uint64_t j, double, const Eigen::Ref<const Eigen::VectorXd>& q, const Vec2&,
                       const Vec2& f_model) noexcept override {
    joints = static_cast<int>(q.size());
    FrameCapture c;
    c.f = f_model + Vec2(0.25, -0.25);
    c.found = j != 3;
    return c;
  }
  int joints = 0;
};

// The sampled loop's frames from a FrameSource on a chain, as on the closed-form arm: the same frames
// captured at the same t_j from the same pose, the lost one raising the same target_lost event, and
// the runs the same to rounding (check_same_sampled_run's bounds).
TEST(ChainSampledTwoLink, FramesFromASourceRunAsOnTheClosedForm) {
  Scenario sc = test::paper("camera_30hz");
  sc.simulation.duration = 1.0;
  const ClosedLoop closed = make_closed_loop(sc);
  const ChainClosedLoop chain = test::two_link_chain_loop(sc);
  OffsetSource a_source, b_source;
  const SimulationResult a = simulate_sampled(closed, initial_state(sc), sc.simulation, *sc.sensing, &a_source);
  const ChainSimulationResult b =
      simulate_sampled(chain, chain_initial_state(sc, chain), sc.simulation, *sc.sensing, vec(sc.sensing->torque_limit),
                       &b_source);
  EXPECT_EQ(b_source.joints, 2);
  ASSERT_EQ(a.camera_frames.size(), 31u);
  ASSERT_EQ(b.camera_frames.size(), a.camera_frames.size());
  for (std::size_t j = 0; j < a.camera_frames.size(); ++j) {
    const CameraFrameRecord& x = a.camera_frames[j];
    const ChainCameraFrameRecord& y = b.camera_frames[j];
    EXPECT_EQ(x.j, y.j);
    EXPECT_EQ(x.t, y.t);
    EXPECT_EQ(x.capture.found, y.capture.found);
    EXPECT_LT((vec(x.q) - y.q).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_NEAR(y.theta, x.q[0] + x.q[1], 1e-9);
    EXPECT_LT((x.f_model - y.f_model).norm(), 1e-6);
    EXPECT_LT((x.capture.f - y.capture.f).norm(), 1e-6);
  }
  ASSERT_TRUE(a.sensing && b.sensing);
  EXPECT_EQ(b.sensing->frames_target_lost, 1u);
  EXPECT_EQ(b.sensing->frames_target_lost, a.sensing->frames_target_lost);
  ASSERT_EQ(a.events.size(), b.events.size());
  for (std::size_t i = 0; i < a.events.size(); ++i) {
    EXPECT_EQ(a.events[i].kind, b.events[i].kind);
    EXPECT_EQ(a.events[i].detail, b.events[i].detail);
  }
  double dq = 0;
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t k = 0; k < a.samples.size(); ++k) dq = std::max(dq, (vec(a.samples[k].q) - b.samples[k].q).cwiseAbs().maxCoeff());
  EXPECT_LT(dq, 1e-9);
}

// A frame lost at j = 0 stops the chain's run, as the closed-form arm's: the loop cannot start.
TEST(ChainSampledTwoLink, AFirstFrameWithoutTheTargetStopsTheRun) {
  class Blind final : public FrameSource {
    FrameCapture capture(std::uint64_t, double, const Eigen::Ref<const Eigen::VectorXd>&, const Vec2&,
                         const Vec2&) noexcept override {
      FrameCapture c;
      c.found = false;
      return c;
    }
  } source;
  const Scenario sc = test::paper("camera_30hz");
  const ChainClosedLoop chain = test::two_link_chain_loop(sc);
  const ChainSimulationResult r = simulate_sampled(chain, chain_initial_state(sc, chain), sc.simulation, *sc.sensing,
                                                   vec(sc.sensing->torque_limit), &source);
  EXPECT_EQ(r.status, RunStatus::failed);
  ASSERT_FALSE(r.events.empty());
  EXPECT_EQ(r.events.back().kind, EventKind::target_lost);
  EXPECT_NE(r.events.back().detail.find("cannot start without a first frame"), std::string::npos);
  EXPECT_EQ(r.camera_frames.size(), 1u);
}

TEST(ChainSampledTwoLink, Camera30HzRunsAsOnTheClosedForm) {
  check_same_sampled_run(test::paper("camera_30hz"), "camera_30hz");
}

TEST(ChainSampledTwoLink, TheEstimatedLoopRunsAsOnTheClosedForm) {
  // observer_30hz: the sampled estimated loop with image: predicted; then the same without
  // `sensing`, the continuous estimated loop, with image: frame.
  Scenario sc = test::paper("observer_30hz");
  check_same_sampled_run(sc, "observer_30hz");
  sc.sensing.reset();
  sc.controller.image = ImageSource::frame;
  // Without ticks the runs' dopri5 step sequences part (6744 against 6752 steps at rtol 1e-9), and
  // each run is then exact only to its tolerance: tightened, so that the integrator's error is far
  // below the 1e-9 compared.
  sc.simulation.rtol = sc.simulation.atol = 1e-12;
  check_same_sampled_run(sc, "observer_30hz, continuous");
}

TEST(ChainSampledTwoLink, EverySensorEffectAndRk4RunAsOnTheClosedForm) {
  Scenario sc = test::paper("camera_30hz");
  sc.simulation.duration = 3.0;
  SensingOptions& o = *sc.sensing;
  o.camera.noise = 0.7;
  o.camera.quantization = 0.25;
  o.camera.dropout = 0.2;
  o.force_sensor = {0.004, 0.3, 40.0};
  o.torque_limit = Vec2(9.0, 2.0);
  o.seed = 11;
  check_same_sampled_run(sc, "camera_30hz with every effect, dopri5");
  sc.simulation.integrator = Integrator::rk4;
  sc.simulation.step = 1e-4;
  check_same_sampled_run(sc, "camera_30hz with every effect, rk4");
}

// three_link_planar behind a 30 Hz camera whose frames arrive one frame late.
Scenario three_link_30hz() {
  Scenario sc = test::paper("three_link_planar");
  SensingOptions o;
  o.control_rate = 1000;
  o.camera.rate = 30;
  o.camera.latency = 0.033;
  sc.sensing = o;
  sc.urdf_arm->torque_limit = Eigen::Vector3d::Constant(INFINITY);
  return sc;
}

TEST(ChainSampledThreeLink, ConvergesBehindALateCamera) {
  const Scenario sc = three_link_30hz();
  const ChainClosedLoop loop = make_chain_loop(sc);
  const ChainSimulationResult r = simulate(sc, loop);
  ASSERT_EQ(r.status, RunStatus::ok);
  ASSERT_TRUE(r.sensing);
  // 10 s at 1 kHz: ticks 0 … 10000; frames 0 … 300 at 30 Hz, none lost; each in use at some tick
  // but the last, which arrives after the end.
  EXPECT_EQ(r.sensing->ticks, 10001u);
  EXPECT_EQ(r.sensing->frames_captured, 301u);
  EXPECT_EQ(r.sensing->frames_lost, 0u);
  EXPECT_EQ(r.sensing->frames_used, 300u);
  // A frame is in use from its arrival (latency after capture) until the next one's, one period on.
  EXPECT_GE(r.sensing->max_frame_age, 0.033);
  EXPECT_LE(r.sensing->max_frame_age, 0.033 + 1.0 / 30 + 1e-9);
  const ChainSample& end = r.samples.back();
  std::printf("[ measured ] three_link_planar at 30 Hz, 33 ms late: final |s| = (%.3g N, %.3g px), |xi| = %.3g\n",
              std::abs(end.s[0]), std::abs(end.s[1]), end.xi.norm());
  // After 10 s the errors have decayed by many orders from (−16.8 N, 40.8 px): the sampled loop
  // with this latency is stable at these gains, and the self-motion has stopped (ξ → 0).
  EXPECT_LT(std::abs(end.s[0]), 1e-6);
  EXPECT_LT(std::abs(end.s[1]), 1e-4);
  EXPECT_LT(end.xi.norm(), 1e-6);
}

TEST(ChainSampledThreeLink, EachJointStaysWithinItsUrdfEffortLimit) {
  Scenario sc = three_link_30hz();
  sc.simulation.duration = 1.0;
  const Eigen::Vector3d effort(30.0, 15.0, 5.0);  // models/three_link_planar.urdf's <limit effort>
  sc.urdf_arm->torque_limit = effort;
  const ChainClosedLoop loop = make_chain_loop(sc);
  const ChainSimulationResult r = simulate(sc, loop);
  ASSERT_TRUE(r.sensing);
  EXPECT_GT(r.sensing->saturated_ticks, 0u);
  Eigen::Vector3d peak = Eigen::Vector3d::Zero();
  for (const ChainSample& s : r.samples) peak = peak.cwiseMax(s.tau.cwiseAbs());
  for (int i = 0; i < 3; ++i) EXPECT_LE(peak[i], effort[i]) << "joint " << i;
  EXPECT_EQ(peak[0], effort[0]);  // the first joint's limit is reached: the start asks for 66 N m
  ASSERT_FALSE(r.events.empty());
  EXPECT_EQ(r.events.front().kind, EventKind::torque_saturated);
  EXPECT_NE(r.events.front().detail.find("exceeds the limit (30, 15, 5) N m"), std::string::npos)
      << r.events.front().detail;
}

TEST(ChainSampledThreeLink, TheEstimatedLoopTracksAMovingTarget) {
  // three_link_planar behind the late camera with the target moving along Y_w at 0.05 m/s for 2 s;
  // the controller feeds forward the observer's velocity (the cv model).
  Scenario sc = three_link_30hz();
  sc.plant.target.kind = TargetMotionKind::line;
  sc.plant.target.velocity = Vec2(0.0, 0.05);
  sc.plant.target.interval = {0.0, 2.0};
  sc.controller.target = sc.plant.target;
  sc.controller.target_velocity = TargetVelocity::estimated;
  const ChainClosedLoop loop = make_chain_loop(sc);
  const ChainSimulationResult r = simulate(sc, loop);
  ASSERT_EQ(r.status, RunStatus::ok);
  ASSERT_TRUE(r.observer);
  EXPECT_EQ(r.observer->updates, 300u);  // every frame that arrived within the run
  // A line target is what the cv model assumes: from 1 s on, its velocity is the target's to
  // 1e-6 m/s while it moves (the frames are exact: no noise, no quantisation).
  for (const ChainSample& s : r.samples) {
    if (s.t >= 1.0 && s.t <= 2.0) {
      ASSERT_NEAR(s.dp_wo_hat[1], 0.05, 1e-6) << s.t;
    }
  }
  const ChainSample& end = r.samples.back();
  EXPECT_LT(std::abs(end.s[0]), 1e-6);
  EXPECT_LT(std::abs(end.s[1]), 1e-4);
  EXPECT_NEAR(end.p_wo_hat[1], end.p_wo[1], 1e-6);
}

}  // namespace
}  // namespace visforce
