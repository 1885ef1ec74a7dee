// TargetObserver against independent derivations: a batch least-squares fit of a constant-velocity
// target, the covariance of the Riccati recursion written in its textbook (non-Joseph) form with the
// process covariance integrated numerically, and the information form of least squares.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Dense>

#include "visforce/core/target_observer.hpp"

namespace {

using namespace visforce;
using Mat3 = Eigen::Matrix3d;

// Frames at 30 Hz of a target on p(t) = p0 + v t, with seeded Gaussian noise of σ per coordinate.
struct Frames {
  std::vector<double> t;
  std::vector<Vec2> z;
};

Frames line_frames(int n, double sigma, std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  std::normal_distribution<double> noise(0.0, sigma);  // the draws only need to be fixed here
  const Vec2 p0(0.3, 0.3), v(-0.02, 0.05);
  Frames f;
  for (int j = 0; j < n; ++j) {
    const double t = j / 30.0;
    f.t.push_back(t);
    f.z.push_back(p0 + v * t + Vec2(noise(engine), noise(engine)));
  }
  return f;
}

TEST(TargetObserver, ConstantVelocityFilterIsTheLeastSquaresLineOnceThePriorIsNegligible) {
  const double sigma = 1e-3;
  const Frames f = line_frames(100, sigma, 7);
  ObserverParameters p;
  p.process_noise = 1e-300;       // q → 0: the model is the exact line least squares assumes
  p.initial_velocity_std = 10.0;  // prior information 1e-2 s²/m² against ~1e8 from the frames
  TargetObserver obs(p, sigma);
  for (std::size_t j = 0; j < f.t.size(); ++j) obs.update(f.t[j], f.z[j]);

  // Least squares: min Σ ‖z_j − a − b t_j‖² per axis, by QR of [1, t_j].
  Eigen::MatrixXd A(f.t.size(), 2);
  Eigen::MatrixXd Z(f.t.size(), 2);
  for (std::size_t j = 0; j < f.t.size(); ++j) {
    A(j, 0) = 1.0;
    A(j, 1) = f.t[j];
    Z.row(j) = f.z[j].transpose();
  }
  const Eigen::MatrixXd ab = A.colPivHouseholderQr().solve(Z);
  for (double t : {f.t.back(), f.t.back() + 0.05}) {
    const TargetEstimate e = obs.predict(t);
    for (int i = 0; i < 2; ++i) {
      // The prior's weight moves the estimate by about 1e-10 of v; rounding in the 100 updates
      // adds about 1e-14. 1e-9 m and m/s leave room for both and would catch any modelling slip
      // (a wrong Φ or gain shifts the estimate by the noise level, 1e-4 and more).
      EXPECT_NEAR(e.position[i], ab(0, i) + ab(1, i) * t, 1e-9) << "axis " << i << " at t = " << t;
      EXPECT_NEAR(e.velocity[i], ab(1, i), 1e-9) << "axis " << i;
    }
  }
  // And the covariance is the least squares' σ²(AᵀA)⁻¹ (the prior again negligible).
  const Eigen::Matrix2d cov = sigma * sigma * (A.transpose() * A).inverse();
  const double T = f.t.back();
  // The posterior is of (p(T), ṗ): transform the covariance of (a, b) with p(T) = a + b T.
  Eigen::Matrix2d G;
  G << 1, T, 0, 1;
  const Eigen::Matrix2d expected = G * cov * G.transpose();
  for (int r = 0; r < 2; ++r) {
    for (int c = 0; c < 2; ++c) {
      EXPECT_NEAR(obs.covariance()(r, c), expected(r, c), 1e-9 * std::abs(expected(r, c)));
    }
  }
}

// ∫₀ᵀ Φ(τ) G q Gᵀ Φ(τ)ᵀ dτ by composite Simpson with 2000 intervals: exact to rounding for the
// polynomial integrands of degree <= 4 the models give.
Mat3 process_covariance_by_quadrature(MotionModel model, double q, double T) {
  const auto phi = [&](double s) {
    Mat3 F = Mat3::Identity();
    F(0, 1) = s;
    if (model == MotionModel::ca) {
      F(0, 2) = s * s / 2;
      F(1, 2) = s;
    }
    return F;
  };
  const Eigen::Vector3d G = model == MotionModel::ca ? Eigen::Vector3d(0, 0, 1) : Eigen::Vector3d(0, 1, 0);
  const int n = 2000;
  Mat3 sum = Mat3::Zero();
  for (int i = 0; i <= n; ++i) {
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    const Eigen::Vector3d g = phi(T * i / n) * G;
    sum += w * q * g * g.transpose();
  }
  return sum * (T / n) / 3.0;
}

class ObserverRiccati : public ::testing::TestWithParam<MotionModel> {};

TEST_P(ObserverRiccati, CovarianceFollowsTheRiccatiRecursion) {
  const MotionModel model = GetParam();
  ObserverParameters p;
  p.model = model;
  p.process_noise = model == MotionModel::ca ? 50.0 : 2.0;
  const double sigma = 2e-4;
  TargetObserver obs(p, sigma);
  // Uneven frame times, as lost frames make them.
  const std::vector<double> t{0.0, 1 / 30.0, 2 / 30.0, 4 / 30.0, 5 / 30.0, 8 / 30.0, 9 / 30.0, 10 / 30.0};
  Mat3 P = Mat3::Zero();
  P(0, 0) = sigma * sigma;
  P(1, 1) = p.initial_velocity_std * p.initial_velocity_std;
  if (model == MotionModel::ca) P(2, 2) = p.initial_acceleration_std * p.initial_acceleration_std;
  obs.update(t[0], Vec2(0.3, 0.3));
  for (std::size_t j = 1; j < t.size(); ++j) {
    const double T = t[j] - t[j - 1];
    Mat3 F = Mat3::Identity();
    F(0, 1) = T;
    if (model == MotionModel::ca) {
      F(0, 2) = T * T / 2;
      F(1, 2) = T;
    } else {
      F(2, 2) = 0;
    }
    const Mat3 Pp = F * P * F.transpose() + process_covariance_by_quadrature(model, *p.process_noise, T);
    const Eigen::RowVector3d H(1, 0, 0);
    const double S = H * Pp * H.transpose() + sigma * sigma;
    P = Pp - Pp * H.transpose() * H * Pp / S;  // the textbook form, not the filter's Joseph form
    obs.update(t[j], Vec2(0.3 + 0.01 * t[j], 0.3));
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        // The two forms differ by rounding only; relative 1e-9 of the largest entry of the row
        // (entries span several decades) allows for the subtraction in the textbook form.
        const double scale = std::max(std::abs(P(r, r)), std::abs(P(c, c)));
        EXPECT_NEAR(obs.covariance()(r, c), P(r, c), 1e-9 * scale)
            << "frame " << j << " entry (" << r << ", " << c << ")";
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Models, ObserverRiccati, ::testing::Values(MotionModel::cv, MotionModel::ca));

TEST(TargetObserver, ConstantAccelerationModelTracksAParabolaExactly) {
  // Noise-free frames of p(t) = p0 + v t + a t²/2: the ca filter's error decays to rounding, a cv
  // filter keeps a lag. Independent of the filter's algebra: the truth is the parabola.
  ObserverParameters p;
  p.model = MotionModel::ca;
  p.process_noise = 1e-6;
  TargetObserver ca(p, 1e-5);
  p.model = MotionModel::cv;
  TargetObserver cv(p, 1e-5);
  const Vec2 p0(0.3, 0.3), v(0.0, 0.05), a(0.0, 0.2);
  const auto truth = [&](double t) { return Vec2(p0 + v * t + 0.5 * a * t * t); };
  for (int j = 0; j < 300; ++j) {
    ca.update(j / 30.0, truth(j / 30.0));
    cv.update(j / 30.0, truth(j / 30.0));
  }
  const double t = 300 / 30.0;
  // The ca prediction to the next frame: 1e-8 m against a cv lag of about a·T² ≈ 2e-4 m.
  EXPECT_NEAR((ca.predict(t).position - truth(t)).norm(), 0.0, 1e-8);
  EXPECT_NEAR((ca.predict(t).velocity - (v + a * t)).norm(), 0.0, 1e-6);
  EXPECT_GT((cv.predict(t).position - truth(t)).norm(), 1e-5);
}

TEST(TargetObserver, PredictionDoesNotStoreAndResetForgets) {
  ObserverParameters p;
  TargetObserver obs(p, 1e-4);
  EXPECT_FALSE(obs.initialised());
  obs.update(0.0, Vec2(0.3, 0.3));
  obs.update(1 / 30.0, Vec2(0.3, 0.301));
  const TargetEstimate before = obs.predict(0.1);
  (void)obs.predict(0.5);
  EXPECT_EQ(obs.predict(0.1).position, before.position);
  EXPECT_EQ(obs.updates(), 2u);
  obs.reset();
  EXPECT_FALSE(obs.initialised());
  EXPECT_EQ(obs.updates(), 0u);
}

TEST(TargetObserver, RefusesNonPositiveParametersNamingTheKey) {
  const auto message = [](ObserverParameters p, double sigma) {
    try {
      TargetObserver obs(p, sigma);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  ObserverParameters p;
  p.process_noise = 0;
  EXPECT_NE(message(p, 1e-4).find("controller.observer.process_noise = 0: must be > 0"), std::string::npos);
  EXPECT_NE(message(ObserverParameters{}, -1).find("controller.observer.measurement_noise = -1"), std::string::npos);
  p = ObserverParameters{};
  p.initial_velocity_std = std::nan("");
  EXPECT_NE(message(p, 1e-4).find("initial_velocity_std"), std::string::npos);
  p = ObserverParameters{};
  p.rate = -30;
  EXPECT_NE(message(p, 1e-4).find("controller.observer.rate = -30"), std::string::npos);
}

TEST(TargetObserver, DefaultMeasurementNoiseCombinesNoiseQuantisationAndTheFloor) {
  // σ_m = √(σ² + Δ²/12 + 0.1²) / scale, at λ / z = 2000 px/m.
  EXPECT_DOUBLE_EQ(default_measurement_noise(2000, 0, 0), 0.1 / 2000);
  EXPECT_DOUBLE_EQ(default_measurement_noise(2000, 0.5, 1.0), std::sqrt(0.25 + 1.0 / 12 + 0.01) / 2000);
}

}  // namespace
