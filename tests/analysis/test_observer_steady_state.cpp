// steady_state_observer(): the target observer's periodic Kalman gain against the observer itself
// fed frames, against the stabilising solution of the Riccati equation by an independent
// algorithm (the stable invariant subspace of its symplectic matrix), and its posterior map
// against one more update.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "visforce/analysis/margins.hpp"

namespace {

using namespace visforce;

struct Case {
  std::string name;
  ObserverParameters parameters;
  double sigma_m;  // [m]
};

// The default (camera_30hz: σ_m = 0.1 px / 2000 px/m), a slow filter (little process noise
// against much measurement noise: over a hundred frames to converge) and constant acceleration.
std::vector<Case> cases() {
  ObserverParameters cv;
  ObserverParameters slow;
  slow.process_noise = 1e-4;
  ObserverParameters ca;
  ca.model = MotionModel::ca;
  ca.process_noise = 10.0;
  return {{"cv", cv, 5e-5}, {"slow", slow, 2e-3}, {"ca", ca, 5e-5}};
}

constexpr double kPeriod = 1.0 / 30.0;

// The filter's prior covariance M solves M = F M Fᵀ − F M Hᵀ (H M Hᵀ + R)⁻¹ H M Fᵀ + Q, the
// control Riccati equation with A = Fᵀ, B = Hᵀ. Its stabilising solution is X = U₂ U₁⁻¹ for the
// eigenvectors [U₁; U₂] of Z = [[A + G A⁻ᵀ Q, −G A⁻ᵀ], [−A⁻ᵀ Q, A⁻ᵀ]] (G = B R⁻¹ Bᵀ) whose
// eigenvalues lie inside the unit circle (Laub, 1979). n: the states that move (2 for cv).
Eigen::VectorXd gain_by_invariant_subspace(const TargetObserver& o, int n) {
  const Eigen::MatrixXd F = o.transition(kPeriod).topLeftCorner(n, n), Q = o.process_covariance(kPeriod).topLeftCorner(n, n);
  const double R = o.measurement_std() * o.measurement_std();
  const Eigen::MatrixXd A = F.transpose(), Ait = A.inverse().transpose();
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(n, n);
  G(0, 0) = 1.0 / R;
  Eigen::MatrixXd Z(2 * n, 2 * n);
  Z << A + G * Ait * Q, -G * Ait, -Ait * Q, Ait;
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(Z);
  Eigen::MatrixXcd U(2 * n, n);
  int k = 0;
  for (int i = 0; i < 2 * n; ++i) {
    if (std::abs(solver.eigenvalues()[i]) < 1.0) U.col(k++) = solver.eigenvectors().col(i);
  }
  EXPECT_EQ(k, n) << "a symplectic matrix has n eigenvalues inside the unit circle";
  const Eigen::MatrixXd M = (U.bottomRows(n) * U.topRows(n).inverse()).real();
  return M.col(0) / (M(0, 0) + R);
}

TEST(SteadyStateObserver, IsTheGainOfTheObserverFedFrames) {
  for (const Case& c : cases()) {
    const SteadyStateObserver ss = steady_state_observer(TargetObserver(c.parameters, c.sigma_m), kPeriod);
    TargetObserver filter(c.parameters, c.sigma_m);
    // The gain does not depend on the measurements; frames for twice the frames it took.
    for (std::uint64_t j = 0; j <= 2 * ss.iterations; ++j) filter.update(static_cast<double>(j) * kPeriod, Vec2(0.3, 0.4));
    // Both run the same recursion; after convergence to 1e-13 of K, a few more frames move it by
    // less than that again.
    EXPECT_LT((filter.gain() - ss.gain).lpNorm<Eigen::Infinity>(), 1e-12 * ss.gain.lpNorm<Eigen::Infinity>()) << c.name;
    EXPECT_LT((filter.covariance() - ss.covariance).lpNorm<Eigen::Infinity>(), 1e-12 * ss.covariance.lpNorm<Eigen::Infinity>())
        << c.name;
    if (c.parameters.model == MotionModel::cv) {
      EXPECT_EQ(ss.gain[2], 0.0) << "cv: p̈ ≡ 0";
    }
  }
}

TEST(SteadyStateObserver, SolvesTheRiccatiEquation) {
  for (const Case& c : cases()) {
    const TargetObserver o(c.parameters, c.sigma_m);
    const SteadyStateObserver ss = steady_state_observer(o, kPeriod);
    const int n = c.parameters.model == MotionModel::ca ? 3 : 2;
    const Eigen::VectorXd K = gain_by_invariant_subspace(o, n);
    // The eigenvectors of Z, whose eigenvalues λ and 1/λ span up to 1e7 here, carry a relative
    // error of up to ε times that spread; the iteration stops within 1e-13 of K: 1e-10 of K
    // (4e-12 measured for cv).
    EXPECT_LT((ss.gain.head(n) - K).lpNorm<Eigen::Infinity>(), 1e-10 * K.lpNorm<Eigen::Infinity>())
        << c.name << ": " << ss.gain.transpose() << " against " << K.transpose();
  }
}

// One more frame on the converged filter: its posterior is A x̂ + K z, A = (I − K H) Φ(T).
TEST(SteadyStateObserver, PosteriorMapIsOneUpdate) {
  for (const Case& c : cases()) {
    const SteadyStateObserver ss = steady_state_observer(TargetObserver(c.parameters, c.sigma_m), kPeriod);
    TargetObserver filter(c.parameters, c.sigma_m);
    std::uint64_t j = 0;
    // A target accelerating along y, so that every component of the state is non-zero (ca).
    const auto y = [](double t) { return 0.4 + 0.05 * t + 0.2 * t * t; };
    for (; j <= 2 * ss.iterations; ++j) filter.update(static_cast<double>(j) * kPeriod, Vec2(0.3, y(static_cast<double>(j) * kPeriod)));
    const TargetEstimate before = filter.predict(filter.time());
    const double t = static_cast<double>(j) * kPeriod, z = y(t) + 1e-3;
    filter.update(t, Vec2(0.3, z));
    const TargetEstimate after = filter.predict(t);
    const Eigen::Vector3d x(before.position[1], before.velocity[1], before.acceleration[1]);
    const Eigen::Vector3d expected = ss.posterior_map * x + ss.gain * z;
    const Eigen::Vector3d got(after.position[1], after.velocity[1], after.acceleration[1]);
    // Rounding of quantities of about 1 (m, m/s, m/s²) through a few 3 × 3 products, and the
    // gain's last 1e-12: 1e-11 absolute.
    EXPECT_LT((got - expected).lpNorm<Eigen::Infinity>(), 1e-11) << c.name;
  }
}

TEST(SteadyStateObserver, RefusesANonPositivePeriod) {
  const TargetObserver o(ObserverParameters{}, 5e-5);
  EXPECT_THROW(steady_state_observer(o, 0.0), std::invalid_argument);
}

}  // namespace
