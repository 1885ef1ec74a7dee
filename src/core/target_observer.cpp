#include "visforce/core/target_observer.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/format.hpp"
#include "core/require.hpp"

namespace visforce {
double default_measurement_noise(double scale, double pixel_noise, double quantization) {
  constexpr double floor_px = 0.1;
  return std::sqrt(pixel_noise * pixel_noise + quantization * quantization / 12.0 + floor_px * floor_px) / scale;
}

double default_process_noise(MotionModel model) { return model == MotionModel::ca ? 1e-2 : 1e-3; }

TargetObserver::TargetObserver(const ObserverParameters& p, double measurement_std)
    : p_(p), sigma_m_(measurement_std), q_(process_noise_of(p)) {
  require_positive(q_, "controller.observer.", "process_noise");
  require_positive(measurement_std, "controller.observer.", "measurement_noise");
  if (p.depth) require_positive(*p.depth, "controller.observer.", "depth");
  require_positive(p.initial_velocity_std, "controller.observer.", "initial_velocity_std");
  require_positive(p.initial_acceleration_std, "controller.observer.", "initial_acceleration_std");
  require_positive(p.rate, "controller.observer.", "rate");
}

void TargetObserver::reset() noexcept {
  initialised_ = false;
  t_ = 0;
  updates_ = 0;
  x_.setZero();
  P_.setZero();
  K_.setZero();
}

TargetObserver::Mat3 TargetObserver::transition(double T) const noexcept {
  Mat3 F = Mat3::Identity();
  F(0, 1) = T;
  if (p_.model == MotionModel::ca) {
    F(0, 2) = 0.5 * T * T;
    F(1, 2) = T;
  } else {
    F(2, 2) = 0;
  }
  return F;
}

TargetObserver::Mat3 TargetObserver::process_covariance(double T) const noexcept {
  // ∫₀ᵀ Φ(τ) G q Gᵀ Φ(τ)ᵀ dτ for white noise entering the highest derivative of the model.
  const double q = q_, T2 = T * T, T3 = T2 * T;
  Mat3 Q = Mat3::Zero();
  if (p_.model == MotionModel::cv) {
    Q(0, 0) = T3 / 3;
    Q(0, 1) = Q(1, 0) = T2 / 2;
    Q(1, 1) = T;
  } else {
    Q << T3 * T2 / 20, T2 * T2 / 8, T3 / 6,
         T2 * T2 / 8,  T3 / 3,      T2 / 2,
         T3 / 6,       T2 / 2,      T;
  }
  return q * Q;
}

void TargetObserver::update(double t, const Vec2& z) noexcept {
  const double R = sigma_m_ * sigma_m_;
  ++updates_;
  if (!initialised_) {
    x_.setZero();
    x_.row(0) = z.transpose();
    P_.setZero();
    P_(0, 0) = R;
    P_(1, 1) = p_.initial_velocity_std * p_.initial_velocity_std;
    if (p_.model == MotionModel::ca) P_(2, 2) = p_.initial_acceleration_std * p_.initial_acceleration_std;
    K_ << 1, 0, 0;
    t_ = t;
    initialised_ = true;
    return;
  }
  const Mat3 F = transition(t - t_);
  const Mat3 Pp = F * P_ * F.transpose() + process_covariance(t - t_);
  const Eigen::Matrix<double, 3, 2> xp = F * x_;
  // H = (1, 0, 0) on each axis: S is scalar.
  const double S = Pp(0, 0) + R;
  K_ = Pp.col(0) / S;
  x_ = xp + K_ * (z.transpose() - xp.row(0));
  // Joseph form: symmetric and positive semi-definite in floating point.
  const Mat3 IKH = Mat3::Identity() - K_ * Eigen::RowVector3d(1, 0, 0);
  P_ = IKH * Pp * IKH.transpose() + R * K_ * K_.transpose();
  t_ = t;
}

TargetEstimate TargetObserver::predict(double t) const noexcept {
  const Eigen::Matrix<double, 3, 2> x = transition(t - t_) * x_;
  TargetEstimate e;
  e.position = x.row(0).transpose();
  e.velocity = x.row(1).transpose();
  e.acceleration = x.row(2).transpose();
  return e;
}

}  // namespace visforce
