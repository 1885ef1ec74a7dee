// SampledController against the semantics of `sensing` (docs/sampled-loop.md), each computed
// independently here: the frame schedule in integer arithmetic, the noise streams re-drawn from
// the stated generator, the statistics of 10⁴ frames, quantisation, the force filter's step
// response, the force latency and the torque clipping.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "visforce/io/scenario_file.hpp"
#include "visforce/sim/sampled_controller.hpp"

namespace {

using namespace visforce;

Scenario gain_a_scenario() { return load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/paper_l2_gain_a.yaml"); }

// A state near paper_l2_gain_a's start, in contact, where no term of (19) vanishes.
const Vec2 kQ(1.55, -1.5), kDq(0.05, -0.1), kF(18.5, 0.0), kImage(12.0, -30.0);

// Samples of one quantity: mean, standard deviation (with N − 1) and the fraction within one
// standard deviation σ of the true mean μ.
struct Stats {
  double mean = 0, sd = 0, within_one_sigma = 0;
};

Stats stats(const std::vector<double>& x, double mu, double sigma) {
  Stats s;
  const double n = static_cast<double>(x.size());
  for (double v : x) s.mean += v / n;
  for (double v : x) s.sd += (v - s.mean) * (v - s.mean) / (n - 1);
  s.sd = std::sqrt(s.sd);
  for (double v : x) s.within_one_sigma += (std::abs(v - mu) <= sigma ? 1.0 : 0.0) / n;
  return s;
}

// The bounds of a Gaussian sample of n draws, at 5 standard deviations of each estimator (a correct
// implementation fails with probability below 1e-6 per check): the mean's is σ/√n, the standard
// deviation's σ/√(2(n − 1)), that of the fraction within ±σ √(p(1 − p)/n) with p = erf(1/√2).
void expect_gaussian(const std::vector<double>& x, double mu, double sigma, const char* what) {
  const double n = static_cast<double>(x.size());
  const Stats s = stats(x, mu, sigma);
  const double p = std::erf(1.0 / std::numbers::sqrt2);
  EXPECT_NEAR(s.mean, mu, 5 * sigma / std::sqrt(n)) << what;
  EXPECT_NEAR(s.sd, sigma, 5 * sigma / std::sqrt(2 * (n - 1))) << what;
  // A uniform distribution of the same σ puts 57.7 % within ±σ: 0.68 ± 0.023 tells them apart.
  EXPECT_NEAR(s.within_one_sigma, p, 5 * std::sqrt(p * (1 - p) / n)) << what;
}

// --- the frame schedule ------------------------------------------------------------------------

// Rates 1000 Hz / 30 Hz, latency 0.033 s. In units of 1/30000 s, t_k = 30 k, t_j = 1000 j and the
// latency is 990, all integers: frame j has arrived at tick k when 1000 j + 990 <= 30 k + 3e-5
// (the 1e-9 s tolerance), i.e. exactly when 1000 j + 990 <= 30 k, since both sides are whole. The
// frame in use is the largest such j, frame 0 before any has arrived.
//
// Latency 0.004 s (120 units) as well: there frame 3 arrives at exactly t = 0.104 s = tick 104,
// but in floating point 3/30 + 0.004 = 0.10400000000000001 > 104/1000: only the tolerance makes
// the two coincide, as the specification says they must.
std::uint64_t frame_in_use(std::uint64_t k, std::uint64_t latency_units = 990) {
  std::uint64_t j = 0;
  while (1000 * (j + 1) + latency_units <= 30 * k) ++j;
  return j;
}

SensingOptions camera_30hz(double latency = 0.033) {
  SensingOptions o;
  o.control_rate = 1000;
  o.camera.rate = 30;
  o.camera.latency = latency;
  return o;
}

// Drives `c` as a plant would: before tick k, every frame with t_j <= t_k (1000 j <= 30 k in the
// same units) is captured.
const TickResult& tick_at(SampledController& c, std::uint64_t k) {
  while (1000 * c.next_frame() <= 30 * k) c.capture(kImage + Vec2(1.0 * c.next_frame(), 0), 0.1);
  return c.tick(kQ, kDq, kF);
}

TEST(SampledSchedule, FrameInUseAtTheFirst200TicksMatchesTheIntegerTable) {
  for (const auto& [latency, units] : {std::pair{0.033, 990u}, std::pair{0.004, 120u}}) {
    SCOPED_TRACE(latency);
    SampledController c(PassivityController(gain_a_scenario().controller), camera_30hz(latency), 1.0);
    double max_age = 0;
    std::uint64_t used = 0;
    for (std::uint64_t k = 0; k < 200; ++k) {
      const TickResult& r = tick_at(c, k);
      const std::uint64_t j = frame_in_use(k, units);
      ASSERT_EQ(r.frame, j) << "tick " << k;
      // t_k − t_j in exact arithmetic is (30 k − 1000 j) / 30000; the two quotients are each
      // rounded once, so the difference is within a few 1e-17 s of it.
      const double age = static_cast<double>(30 * k - 1000 * j) / 30000.0;
      EXPECT_NEAR(r.frame_age, age, 1e-15) << "tick " << k;
      EXPECT_FALSE(r.stale) << "tick " << k;
      max_age = std::max(max_age, age);
      used = j + 1;
      // The frame's own c_y (θ = 0.1 at capture, f_x = 12 + j) enters s.
      const double c_y = std::sin(0.1) * (kImage[0] + static_cast<double>(j)) + std::cos(0.1) * kImage[1];
      EXPECT_NEAR(r.s_used[1], c_y - gain_a_scenario().controller.desired_image, 1e-12) << "tick " << k;
    }
    EXPECT_EQ(c.report().ticks, 200u);
    EXPECT_EQ(c.report().frames_captured, 6u);  // t_j <= 0.199 s: j = 0 … 5
    EXPECT_EQ(c.report().frames_used, used);    // every frame up to the last used, none lost
    EXPECT_NEAR(c.report().max_frame_age, max_age, 1e-15);
  }
  // Spot values of the tables: with 33 ms frame 1 arrives at tick 67 (66.33 rounded up), frame 3
  // at 133, and ticks up to 199 see frames 0 … 4; with 4 ms frame 3 arrives at tick 104.
  EXPECT_EQ(frame_in_use(66), 0u);
  EXPECT_EQ(frame_in_use(67), 1u);
  EXPECT_EQ(frame_in_use(132), 2u);
  EXPECT_EQ(frame_in_use(133), 3u);
  EXPECT_EQ(frame_in_use(199), 4u);
  EXPECT_EQ(frame_in_use(103, 120), 2u);
  EXPECT_EQ(frame_in_use(104, 120), 3u);
}

// With dropouts the newest frame that has arrived and is not lost is used; the lost flags come
// from the controller, the choice is recomputed here from the integer table.
TEST(SampledSchedule, LostFramesAreSkipped) {
  SensingOptions o = camera_30hz();
  o.camera.dropout = 0.5;
  o.seed = 7;
  SampledController c(PassivityController(gain_a_scenario().controller), o, 10.0);
  int lost = 0;
  for (std::uint64_t k = 0; k < 10000; ++k) {
    const TickResult& r = tick_at(c, k);
    std::uint64_t j = frame_in_use(k);
    while (j > 0 && c.frame(j).lost) --j;
    ASSERT_EQ(r.frame, j) << "tick " << k;
    // Stale: older than 3 periods + latency = (3000 + 990) / 30000 s.
    EXPECT_EQ(r.stale, 30 * k - 1000 * j > 3990) << "tick " << k;
  }
  for (std::uint64_t j = 0; j < c.next_frame(); ++j) lost += c.frame(j).lost;
  EXPECT_FALSE(c.frame(0).lost);
  EXPECT_EQ(c.report().frames_lost, static_cast<std::uint64_t>(lost));
  EXPECT_GT(lost, 0);
}

// --- the noise streams -------------------------------------------------------------------------

// The generator as docs/sampled-loop.md states it, written out again: mt19937_64, u = (x >> 11) 2⁻⁵³,
// Box–Muller (√(−2 ln(1 − u1)) cos 2πu2, … sin 2πu2).
struct ReferenceStream {
  std::mt19937_64 engine;
  double uniform() { return static_cast<double>(engine() >> 11) / 9007199254740992.0; }
  Vec2 normal_pair() {
    const double u1 = uniform(), u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(1.0 - u1));
    return {r * std::cos(2.0 * std::numbers::pi * u2), r * std::sin(2.0 * std::numbers::pi * u2)};
  }
};

TEST(SampledNoise, CameraAndForceStreamsAreTheStatedGenerator) {
  SensingOptions o;
  o.control_rate = 1000;
  o.camera.rate = 1000;
  o.camera.noise = 1.5;
  o.camera.dropout = 0.3;
  o.force_sensor.noise = 0.2;
  o.seed = 12345;
  SampledController c(PassivityController(gain_a_scenario().controller), o, 1.0);
  ReferenceStream camera{std::mt19937_64(2 * o.seed)}, force{std::mt19937_64(2 * o.seed + 1)};
  for (int k = 0; k < 500; ++k) {
    c.capture(kImage, 0.0);
    const TickResult& r = c.tick(kQ, kDq, kF);
    const double u = camera.uniform();
    const Vec2 z = camera.normal_pair(), zf = force.normal_pair();
    const CameraFrame& fr = c.frame(static_cast<std::uint64_t>(k));
    EXPECT_EQ(fr.lost, k > 0 && u < o.camera.dropout) << "frame " << k;
    // The same operations in the same order: equal to the last bit on any IEEE machine, but a
    // compiler may contract a·b + c into one fused operation; 4 ulps allow for that. The force
    // reading passes the filter with α = 1, y_{k−1} + (m_k − y_{k−1}): m_k up to one rounding of
    // the larger of the two, within 4 ulps of F_x ≈ 18 and 1e-15 of F_y ≈ 0.
    EXPECT_DOUBLE_EQ(fr.f[0], kImage[0] + o.camera.noise * z[0]) << "frame " << k;
    EXPECT_DOUBLE_EQ(fr.f[1], kImage[1] + o.camera.noise * z[1]) << "frame " << k;
    EXPECT_DOUBLE_EQ(r.F_reading[0], kF[0] + o.force_sensor.noise * zf[0]) << "tick " << k;
    EXPECT_NEAR(r.F_reading[1], kF[1] + o.force_sensor.noise * zf[1], 1e-15) << "tick " << k;
  }
}

// 10⁴ frames of a still image with noise σ = 2 px and dropout 0.25.
TEST(SampledNoise, TenThousandFramesHaveTheStatedStatistics) {
  SensingOptions o;
  o.camera.rate = 30;
  o.camera.noise = 2.0;
  o.camera.dropout = 0.25;
  o.seed = 2026;
  const int n = 10000;
  SampledController c(PassivityController(gain_a_scenario().controller), o, n / o.camera.rate);
  std::vector<double> fx, fy;
  double lost = 0, sxy = 0;
  for (int j = 0; j < n; ++j) {
    c.capture(kImage, 0.0);
    const CameraFrame& fr = c.frame(static_cast<std::uint64_t>(j));
    fx.push_back(fr.f[0]);
    fy.push_back(fr.f[1]);
    sxy += (fr.f[0] - kImage[0]) * (fr.f[1] - kImage[1]) / (o.camera.noise * o.camera.noise * n);
    if (j > 0) lost += fr.lost;
  }
  ASSERT_EQ(c.next_frame(), static_cast<std::uint64_t>(n));
  expect_gaussian(fx, kImage[0], o.camera.noise, "f_x");
  expect_gaussian(fy, kImage[1], o.camera.noise, "f_y");
  // The two components are independent: their correlation is within 5/√n of 0.
  EXPECT_NEAR(sxy, 0.0, 5.0 / std::sqrt(n));
  // Frames 1 … n − 1 are each lost with probability p: a binomial proportion, sd √(p(1 − p)/(n − 1)).
  const double p = o.camera.dropout, m = n - 1;
  EXPECT_NEAR(lost / m, p, 5 * std::sqrt(p * (1 - p) / m));
  EXPECT_FALSE(c.frame(0).lost);
  EXPECT_EQ(c.report().frames_lost, static_cast<std::uint64_t>(lost));
  EXPECT_EQ(c.report().frames_captured, static_cast<std::uint64_t>(n));
}

TEST(SampledNoise, TenThousandForceReadingsHaveTheStatedStatistics) {
  SensingOptions o;
  o.force_sensor.noise = 0.5;
  o.seed = 99;
  const int n = 10000;
  SampledController c(PassivityController(gain_a_scenario().controller), o, n / o.control_rate);
  c.capture(kImage, 0.0);
  std::vector<double> Fx, Fy;
  for (int k = 0; k < n; ++k) {
    const TickResult& r = c.tick(kQ, kDq, kF);
    Fx.push_back(r.F_reading[0]);
    Fy.push_back(r.F_reading[1]);
  }
  expect_gaussian(Fx, kF[0], o.force_sensor.noise, "F_x");
  expect_gaussian(Fy, kF[1], o.force_sensor.noise, "F_y");
}

// Frame 0 is never lost, even when nearly every other one is.
TEST(SampledNoise, FrameZeroIsNeverLost) {
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    SensingOptions o;
    o.camera.dropout = 0.999;
    o.seed = seed;
    SampledController c(PassivityController(gain_a_scenario().controller), o, 1.0);
    c.capture(kImage, 0.0);
    EXPECT_FALSE(c.frame(0).lost) << "seed " << seed;
  }
}

TEST(SampledNoise, QuantisationRoundsToMultiples) {
  // Without noise, by hand: 12.3 / 0.5 = 24.6 → 25 → 12.5; −250.26 / 0.5 = −500.52 → −501 → −250.5.
  SensingOptions o;
  o.camera.quantization = 0.5;
  SampledController c(PassivityController(gain_a_scenario().controller), o, 1.0);
  const double theta = 0.3;
  c.capture(Vec2(12.3, -250.26), theta);
  EXPECT_EQ(c.frame(0).f, Vec2(12.5, -250.5));
  EXPECT_NEAR(c.frame(0).c_y, std::sin(theta) * 12.5 + std::cos(theta) * -250.5, 1e-12);

  // With noise: every component is a whole multiple of q (0.25, a power of two, so f / q is exact),
  // and the one nearest to the noisy value the stated generator gives.
  o.camera.quantization = 0.25;
  o.camera.noise = 0.7;
  o.seed = 5;
  SampledController n(PassivityController(gain_a_scenario().controller), o, 1.0);
  ReferenceStream camera{std::mt19937_64(2 * o.seed)};
  for (int j = 0; j < 30; ++j) {
    n.capture(kImage, 0.0);
    camera.uniform();
    const Vec2 noisy = kImage + o.camera.noise * camera.normal_pair();
    for (int i = 0; i < 2; ++i) {
      const double f = n.frame(static_cast<std::uint64_t>(j)).f[i];
      EXPECT_EQ(f / 0.25, std::round(f / 0.25)) << "frame " << j;
      EXPECT_LE(std::abs(f - noisy[i]), 0.125 + 1e-12) << "frame " << j;
    }
  }
}

// --- the force sensor --------------------------------------------------------------------------

// A unit step (a step of −3 on F_y) after tick 0 through the filter with cutoff 50 Hz at 1 kHz:
// y_0 = m_0 = 0 and y_k = 1 − (1 − α)^k with α = 1 − exp(−2π 50 / 1000).
TEST(SampledForce, FilterStepResponse) {
  SensingOptions o;
  o.control_rate = 1000;
  o.force_sensor.cutoff = 50;
  SampledController c(PassivityController(gain_a_scenario().controller), o, 1.0);
  const double alpha = 1.0 - std::exp(-2.0 * std::numbers::pi * 50.0 / 1000.0);
  EXPECT_NEAR(c.force_filter_gain(), alpha, 1e-15);
  c.capture(kImage, 0.0);
  for (int k = 0; k < 60; ++k) {
    const Vec2 F = k == 0 ? Vec2(0, 0) : Vec2(1, -3);
    const TickResult& r = c.tick(kQ, kDq, F);
    const double y = 1.0 - std::pow(1.0 - alpha, k);
    // The recursion and the closed form differ by a rounding per tick: 1e-14 is 60 of them at 1.
    EXPECT_NEAR(r.F_reading[0], y, 1e-14) << "tick " << k;
    EXPECT_NEAR(r.F_reading[1], -3 * y, 3e-14) << "tick " << k;
  }
}

// Latency 3 ms at 1 kHz is L = 3 ticks: the reading at tick k is the force at tick k − 3, the
// force at tick 0 before that. The forces are whole numbers, so the comparison is exact.
TEST(SampledForce, LatencyDelaysTheReadingByWholeTicks) {
  SensingOptions o;
  o.control_rate = 1000;
  o.force_sensor.latency = 0.003;
  SampledController c(PassivityController(gain_a_scenario().controller), o, 1.0);
  EXPECT_EQ(c.force_delay_ticks(), 3u);
  c.capture(kImage, 0.0);
  const auto force = [](int k) { return Vec2(10.0 + k, 100.0 - k * k); };
  for (int k = 0; k < 50; ++k) {
    const TickResult& r = c.tick(kQ, kDq, force(k));
    EXPECT_EQ(r.F_reading, force(std::max(0, k - 3))) << "tick " << k;
  }
}

// Latency and filter together: F̃_k = y_{k−L}, the filter's output L ticks ago (y_0 before), here
// with L = 7 (3.5 ms at 2 kHz) and cutoff 100 Hz.
TEST(SampledForce, LatencyAppliesToTheFilteredReading) {
  SensingOptions o;
  o.control_rate = 2000;
  o.force_sensor.latency = 0.0035;
  o.force_sensor.cutoff = 100;
  SampledController c(PassivityController(gain_a_scenario().controller), o, 1.0);
  EXPECT_EQ(c.force_delay_ticks(), 7u);
  c.capture(kImage, 0.0);
  const double alpha = 1.0 - std::exp(-2.0 * std::numbers::pi * 100.0 / 2000.0);
  std::vector<Vec2> y;
  for (int k = 0; k < 60; ++k) {
    const Vec2 m(std::sin(0.3 * k), k % 5);
    y.push_back(k == 0 ? m : Vec2(y.back() + alpha * (m - y.back())));
    const TickResult& r = c.tick(kQ, kDq, m);
    const Vec2& want = y[static_cast<std::size_t>(std::max(0, k - 7))];
    // The same recursion, term for term: a few roundings at most.
    EXPECT_NEAR(r.F_reading[0], want[0], 1e-13) << "tick " << k;
    EXPECT_NEAR(r.F_reading[1], want[1], 1e-13) << "tick " << k;
  }
}

// --- the torque ---------------------------------------------------------------------------------

// Camera at the control rate, no latency and no noise: the tick sees exactly what the continuous
// controller sees, so its τ before clipping is PassivityController::update's, and after clipping it
// is that τ clamped to the limits.
TEST(SampledTorque, ClippingAgainstTheContinuousLaw) {
  const PassivityController law(gain_a_scenario().controller);
  const auto measurement = [](int k) {
    const Vec2 q = kQ + Vec2(0.01 * k, -0.02 * k);
    return Measurement{k / 1000.0, q, kDq + Vec2(0.1 * k, 0.05), kF + Vec2(0.2 * k, 0), kImage + Vec2(-2.0 * k, 3.0)};
  };
  // Along these measurements |τ_1| grows and |τ_2| rises then falls: limits half-way between the
  // values of ticks 9 and 10 (τ_1) and 5 and 6 (τ_2) clip some ticks and not others, with no tick
  // within a rounding of a limit.
  const auto tau_at = [&](int k) -> Vec2 { return law.update(measurement(k)).cwiseAbs(); };
  SensingOptions o;
  o.control_rate = 1000;
  o.camera.rate = 1000;
  o.torque_limit = Vec2(0.5 * (tau_at(9)[0] + tau_at(10)[0]), 0.5 * (tau_at(5)[1] + tau_at(6)[1]));
  SampledController c(law, o, 1.0);
  std::uint64_t saturated = 0;
  for (int k = 0; k < 20; ++k) {
    const Measurement m = measurement(k);
    c.capture(m.f, m.q[0] + m.q[1]);
    const TickResult& r = c.tick(m.q, m.dq, m.F);
    const Vec2 tau = law.update(m);
    bool clipped = false;
    for (int i = 0; i < 2; ++i) {
      // The frame's c_y and the law's differ by roundings of sin θ f_x + cos θ f_y only.
      EXPECT_NEAR(r.controller.tau[i], tau[i], 1e-9 * (1 + std::abs(tau[i]))) << "tick " << k;
      const double lim = o.torque_limit[i];
      const double want = std::abs(tau[i]) > lim ? std::copysign(lim, tau[i]) : tau[i];
      EXPECT_NEAR(r.tau[i], want, 1e-9 * (1 + std::abs(want))) << "tick " << k;
      EXPECT_LE(std::abs(r.tau[i]), lim) << "tick " << k;
      clipped = clipped || std::abs(tau[i]) > lim;
    }
    EXPECT_EQ(r.saturated, clipped) << "tick " << k;
    saturated += clipped;
  }
  EXPECT_EQ(c.report().saturated_ticks, saturated);
  EXPECT_GT(saturated, 0u);
  EXPECT_LT(saturated, 20u);
}

// reset() starts over: the same calls give the same results, draws included.
TEST(SampledController, ResetRepeatsTheRun) {
  SensingOptions o = camera_30hz();
  o.camera.noise = 1;
  o.camera.dropout = 0.2;
  o.force_sensor.noise = 0.3;
  o.force_sensor.cutoff = 20;
  SampledController c(PassivityController(gain_a_scenario().controller), o, 1.0);
  std::vector<Vec2> first;
  for (std::uint64_t k = 0; k < 300; ++k) first.push_back(tick_at(c, k).tau);
  c.reset();
  EXPECT_EQ(c.next_tick(), 0u);
  EXPECT_EQ(c.next_frame(), 0u);
  for (std::uint64_t k = 0; k < 300; ++k) EXPECT_EQ(tick_at(c, k).tau, first[k]) << "tick " << k;
}

}  // namespace
