// The hot path never allocates (issue: performance): many controller updates, closed-loop
// right-hand sides and integrator steps (dopri5 controlled, dopri5 dense output, RK4), and the
// sampled controller's captures and ticks, under a replaced global operator new that counts
// (allocation_counter.hpp); a sampled run allocates as much for 4 s as for 1 s.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <boost/numeric/odeint.hpp>

#include "allocation_counter.hpp"
#include "sim/rendered_frames.hpp"
#include "visforce/sim/closed_loop.hpp"
#include "visforce/core/controller.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/sim/sampled_simulation.hpp"

namespace {

using namespace visforce;
namespace odeint = boost::numeric::odeint;

// Gain A has everything switched on: a moving target (ṗ_wo known to the controller) and the
// supply and L2 integrals; paper_stability is the static case.
Scenario scenario(const char* name) {
  return load_scenario_file(std::string(VISFORCE_SOURCE_DIR "/scenarios/") + name + ".yaml");
}

// The counter itself: an explicit call of operator new (which the compiler may not elide) is seen.
TEST(Allocation, CounterSeesAnAllocation) {
  long n = 0;
  {
    AllocationCounter counter;
    void* p = ::operator new(64);
    ::operator delete(p);
    n = counter.count();
  }
  EXPECT_EQ(n, 1);
}

TEST(Allocation, ControllerUpdateAllocatesNothing) {
  for (const char* name : {"paper_stability", "paper_l2_gain_a"}) {
    const Scenario sc = scenario(name);
    const PassivityController controller(sc.controller);
    ControllerOutput out;
    double sum = 0;
    AllocationCounter counter;
    for (int i = 0; i < 10000; ++i) {
      const Measurement m{1e-4 * i, Vec2(1.6 + 1e-5 * i, -1.7), Vec2(0.4, -0.8), Vec2(3.0, 0.0), Vec2(12.0, -250.0)};
      controller.update(m, out);
      sum += out.tau[0] + controller.update(m)[1];
      controller.update(m, TwoLinkArm::trig(m.q), out);
      sum += out.tau[1];
    }
    EXPECT_EQ(counter.count(), 0) << name;
    EXPECT_TRUE(std::isfinite(sum));
  }
}

TEST(Allocation, RightHandSideAndEvaluateAllocateNothing) {
  for (const char* name : {"paper_stability", "paper_l2_gain_a"}) {
    const Scenario sc = scenario(name);
    const ClosedLoop loop = make_closed_loop(sc);
    LoopState x = initial_state(sc), dx{};
    LoopSample sample;
    AllocationCounter counter;
    for (int i = 0; i < 10000; ++i) {
      loop(x, dx, 1e-4 * i);
      loop.evaluate(1e-4 * i, x, sample);
      x[2] += 1e-6 * dx[2];
    }
    EXPECT_EQ(counter.count(), 0) << name;
    EXPECT_EQ(loop.rhs_evaluations(), 10000u);
  }
}

TEST(Allocation, Rk4StepsAllocateNothing) {
  const Scenario sc = scenario("paper_l2_gain_a");
  const ClosedLoop loop = make_closed_loop(sc);
  odeint::runge_kutta4<LoopState> stepper;
  LoopState x = initial_state(sc);
  AllocationCounter counter;
  double t = 0;
  for (int i = 0; i < 5000; ++i) {
    stepper.do_step(std::cref(loop), x, t, 1e-4);
    t += 1e-4;
  }
  EXPECT_EQ(counter.count(), 0);
  EXPECT_GT(loop.rhs_evaluations(), 0u);
}

TEST(Allocation, Dopri5ControlledStepsAllocateNothing) {
  const Scenario sc = scenario("paper_l2_gain_a");
  const ClosedLoop loop = make_closed_loop(sc);
  auto stepper = odeint::make_controlled(1e-12, 1e-9, odeint::runge_kutta_dopri5<LoopState>());
  LoopState x = initial_state(sc);
  double t = 0, dt = 1e-4;
  int accepted = 0;
  AllocationCounter counter;
  for (int i = 0; i < 5000 && t < 1.0; ++i) {
    if (stepper.try_step(std::cref(loop), x, t, dt) == odeint::success) ++accepted;
  }
  EXPECT_EQ(counter.count(), 0);
  EXPECT_GT(accepted, 10);
}

TEST(Allocation, Dopri5DenseOutputStepsAllocateNothing) {
  const Scenario sc = scenario("paper_l2_gain_a");
  const ClosedLoop loop = make_closed_loop(sc);
  auto dense = odeint::make_dense_output(1e-12, 1e-9, odeint::runge_kutta_dopri5<LoopState>());
  dense.initialize(initial_state(sc), 0.0, 1e-4);
  LoopState xs;
  double checksum = 0;
  AllocationCounter counter;
  for (int i = 0; i < 2000 && dense.current_time() < 1.0; ++i) {
    const auto [t0, t1] = dense.do_step(std::cref(loop));
    dense.calc_state(0.5 * (t0 + t1), xs);
    checksum += xs[0];
  }
  EXPECT_EQ(counter.count(), 0);
  EXPECT_TRUE(std::isfinite(checksum));
}

// Every sensor feature on, so that each of their paths runs: noise, dropouts, quantisation, the
// force sensor's delay line and filter, and clipping.
SensingOptions every_sensor() {
  SensingOptions o;
  o.control_rate = 1000;
  o.camera.rate = 30;
  o.camera.latency = 0.033;
  o.camera.noise = 0.5;
  o.camera.quantization = 0.25;
  o.camera.dropout = 0.2;
  o.force_sensor.latency = 0.003;
  o.force_sensor.noise = 0.1;
  o.force_sensor.cutoff = 50;
  o.torque_limit = Vec2(1.0, 1.0);
  return o;
}

TEST(Allocation, SampledControllerCaptureAndTickAllocateNothing) {
  const Scenario sc = scenario("paper_l2_gain_a");
  SampledController c(PassivityController(sc.controller), every_sensor(), 10.0);
  double sum = 0;
  AllocationCounter counter;
  for (int k = 0; k < 10000; ++k) {
    while (c.capture_time(c.next_frame()) <= c.tick_time(c.next_tick()) + kScheduleTolerance) {
      c.capture(Vec2(12.0 + 1e-3 * k, -30.0), 0.05);
    }
    const TickResult& r = c.tick(Vec2(1.55 + 1e-5 * k, -1.5), Vec2(0.05, -0.1), Vec2(18.5, 0.0));
    sum += r.tau[0] + r.s_used[1];
  }
  EXPECT_EQ(counter.count(), 0);
  EXPECT_TRUE(std::isfinite(sum));
  EXPECT_EQ(c.next_tick(), 10000u);
  EXPECT_EQ(c.next_frame(), 300u);  // t_j = j / 30 <= 9.999 s
  EXPECT_GT(c.report().saturated_ticks, 0u);
}

// A rendered camera's frames are kept for camera.csv in records made when the run starts: keeping
// one, on either arm (a chain's q has n entries), allocates nothing, nor does one beyond the list.
TEST(Allocation, KeepingAFrameAllocatesNothing) {
  class Source final : public FrameSource {
    FrameCapture capture(std::uint64_t, double, const Eigen::Ref<const Eigen::VectorXd>& q, const Vec2&,
                         const Vec2& f) noexcept override {
      FrameCapture c;
      c.f = f + Vec2(q[0], 0.0);
      return c;
    }
  } source;
  std::vector<CameraFrameRecord> two;
  std::vector<ChainCameraFrameRecord> chain;
  ChainCameraFrameRecord blank;
  blank.q = Eigen::VectorXd::Zero(5);
  sim_detail::RenderedFrames<CameraFrameRecord> a(source, two, 100, CameraFrameRecord{});
  sim_detail::RenderedFrames<ChainCameraFrameRecord> b(source, chain, 100, blank);
  const Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(5, 0.1, 0.5);
  {
    AllocationCounter counter;
    for (std::uint64_t j = 0; j < 120; ++j) {
      const double t = static_cast<double>(j) / 30;
      a.capture(j, t, Vec2(0.2, -0.1), 0.1, Vec2(0.3, 0.1), Vec2(1.0, 2.0));
      b.capture(j, t, q, 0.7, Vec2(0.3, 0.1), Vec2(1.0, 2.0));
    }
    EXPECT_EQ(counter.count(), 0);
  }
  a.finish();
  b.finish();
  ASSERT_EQ(two.size(), 100u);
  ASSERT_EQ(chain.size(), 100u);
  EXPECT_EQ(two[99].j, 99u);
  EXPECT_EQ(chain[99].q, q);
  EXPECT_EQ(chain[99].theta, 0.7);
  EXPECT_EQ(chain[99].capture.f, Vec2(1.1, 2.0));
}

// The result, the frames and the delay line are sized once for the run: 4 s of ticks (4,000, and
// 120 frames) cost no more allocations than 1 s. No event fires here (an event's text allocates).
// The target moves over [0, 10] s so that both runs have the same list of breakpoints (just the
// end): with the scenario's [0, 2] s, the 4 s run's list holds one more and allocates once more.
// It moves at 0.01 m/s, so that 4 s of motion stay well inside the arm's reach.
TEST(Allocation, SampledSimulationAllocationsDoNotGrowWithTheTicks) {
  Scenario sc = scenario("paper_l2_gain_a");
  sc.plant.target.interval = {0.0, 10.0};
  sc.plant.target.velocity = Vec2(0.0, 0.01);
  const ClosedLoop loop = make_closed_loop(sc);
  // Without the camera's latency (it makes this loop's gain large) and the limits (the clipping's
  // event would allocate).
  SensingOptions o = every_sensor();
  o.camera.latency = 0;
  o.torque_limit = Vec2(INFINITY, INFINITY);
  long counts[2] = {0, 0};
  const double durations[2] = {1.0, 4.0};
  for (int i = 0; i < 2; ++i) {
    SimulationOptions opt = sc.simulation;
    opt.duration = durations[i];
    SimulationResult r;
    {
      AllocationCounter counter;
      r = simulate_sampled(loop, initial_state(sc), opt, o);
      counts[i] = counter.count();
    }
    ASSERT_EQ(r.status, RunStatus::ok) << durations[i];
    EXPECT_TRUE(r.events.empty()) << durations[i] << " s: " << r.events.front().detail;
    ASSERT_TRUE(r.sensing.has_value());
    EXPECT_EQ(r.sensing->ticks, static_cast<std::uint64_t>(1000 * durations[i]) + 1);
  }
  EXPECT_EQ(counts[0], counts[1]);
  EXPECT_GT(counts[0], 0);  // the samples, at least: the counter saw the run
}

}  // namespace

namespace {

// The estimated loop's hot path: the observer's update and prediction inside the sampled
// controller's captures and ticks, and the continuous estimated loop's right-hand side.
TEST(Allocation, EstimatedLoopAllocatesNothing) {
  Scenario sc = scenario("paper_l2_gain_a");
  sc.controller.target_velocity = TargetVelocity::estimated;
  sc.controller.image = ImageSource::predicted;
  sc.controller.observer.model = MotionModel::ca;
  SampledController c(PassivityController(sc.controller), every_sensor(), 10.0);
  const ClosedLoop loop = make_closed_loop(sc);
  TargetObserver observer(sc.controller.observer, 1e-4);
  observer.update(0.0, Vec2(0.3, 0.3));
  observer.update(1 / 30.0, Vec2(0.3, 0.301));
  LoopState x = ClosedLoop::initial_state(sc.q0, Vec2(0.01, -0.02)), dxdt{};
  LoopSample s;
  double sum = 0;
  AllocationCounter counter;
  for (int k = 0; k < 10000; ++k) {
    const Vec2 q(1.55 + 1e-5 * k, -1.5);
    while (c.capture_time(c.next_frame()) <= c.tick_time(c.next_tick()) + kScheduleTolerance) {
      c.capture(Vec2(12.0 + 1e-3 * k, -30.0), q);
    }
    sum += c.tick(q, Vec2(0.05, -0.1), Vec2(18.5, 0.0)).tau[0];
    loop.derivative(x, dxdt, 0.05, observer);
    loop.evaluate(0.05, x, observer, s);
    sum += dxdt[kDq1] + s.dp_wo_hat[1];
  }
  EXPECT_EQ(counter.count(), 0);
  EXPECT_TRUE(std::isfinite(sum));
  EXPECT_GT(c.observer()->updates(), 200u);  // the 300 frames less the lost ones (dropout 0.2) and the last in flight
}

}  // namespace
