#pragma once
// The target observer: a Kalman filter on the target's position p_wo in Σ_w, run on the frames'
// capture times (docs/observer.md). The eye-in-hand camera moves with the arm, whose motion the
// encoders give exactly, so a frame is a measurement of the target alone,
// p_wo,j = p_wc(q(t_j)) + (ẑ_wo/λ) c_j (from (4), (7)). Frames arrive in order: updating at t_j
// when frame j arrives and predicting to each tick without storing is the exact filter for
// time-stamped, delayed measurements.
#include <array>
#include <cstdint>
#include <optional>

#include <Eigen/Core>

#include "visforce/core/enum_names.hpp"
#include "visforce/core/types.hpp"

namespace visforce {

/// `controller.observer.model`: the target's motion between frames as the filter models it, each
/// axis independently: constant velocity driven by white acceleration, or constant acceleration
/// driven by white jerk.
enum class MotionModel { cv, ca };

inline constexpr std::array<EnumName<MotionModel>, 2> kMotionModelNames{{{MotionModel::cv, "cv"}, {MotionModel::ca, "ca"}}};
constexpr const auto& enum_names(MotionModel) { return kMotionModelNames; }

/// `controller.observer`.
struct ObserverParameters {
  MotionModel model = MotionModel::cv;
  /// q, the spectral density of the white acceleration (cv) [m²/s³] or jerk (ca) [m²/s⁵], > 0.
  /// Absent: default_process_noise(model).
  std::optional<double> process_noise;
  /// σ_m, the standard deviation of each coordinate of a position measurement [m], > 0. Absent:
  /// derived from the camera (default_measurement_noise).
  std::optional<double> measurement_noise;
  /// ẑ_wo, the controller's belief of the depth [m], > 0. Absent: the true z_wo. It is the
  /// controller's depth everywhere: in the measurement, the predicted image and ṡ (18).
  std::optional<double> depth;
  /// The prior of the first frame: position variance σ_m², velocity and acceleration variances
  /// from these standard deviations [m/s], [m/s²], > 0; the position is the first measurement,
  /// velocity and acceleration zero.
  double initial_velocity_std = 1.0;
  double initial_acceleration_std = 10.0;  ///< ca only
  /// [Hz], > 0: the camera rate of the continuous loop (no `sensing`), where the filter takes the
  /// exact image at t_j = j / rate. With `sensing` the frames are the camera's.
  double rate = 30.0;
};

/// The default q of each model: 1e-3 m²/s³ (cv), 1e-2 m²/s⁵ (ca). The rule that √(qT) be the change of
/// the highest modelled derivative over one frame T (Bar-Shalom, Li and Kirubarajan, 2001, §6.2),
/// for a target accelerating up to 0.2 m/s² with a jerk up to 0.6 m/s³ (the scenarios' sine: A ω²,
/// A ω³) at 30 Hz; docs/observer.md gives what it buys against a wrong depth.
double default_process_noise(MotionModel model);
/// q resolved: the one given, else the model's default.
inline double process_noise_of(const ObserverParameters& p) {
  return p.process_noise ? *p.process_noise : default_process_noise(p.model);
}

/// σ_m from the camera: the image noise σ [px] and the quantisation step Δ [px] (variance Δ²/12)
/// through the measurement model, σ_m = (ẑ_wo/λ) √(σ² + Δ²/12 + σ_0²), where σ_0 = 0.1 px is the
/// floor of an exact camera (the filter needs σ_m > 0, and the image model itself rounds).
double default_measurement_noise(double scale, double pixel_noise, double quantization);
/// σ_m of `p`: its measurement_noise when given, else default_measurement_noise from the camera.
inline double measurement_noise_of(const ObserverParameters& p, double scale, double pixel_noise, double quantization) {
  return p.measurement_noise ? *p.measurement_noise : default_measurement_noise(scale, pixel_noise, quantization);
}

/// The estimate at one instant: position, velocity and (ca) acceleration in Σ_w.
struct TargetEstimate {
  Vec2 position{0, 0};      ///< p̂_wo [m]
  Vec2 velocity{0, 0};      ///< ṗ̂_wo [m/s]
  Vec2 acceleration{0, 0};  ///< p̈̂_wo [m/s²], zero for cv
};

/// Per axis the state is (p, ṗ, p̈) (p̈ ≡ 0 with zero variance for cv); both axes share one
/// covariance, since the model, the noises and the prior are the same for each.
class TargetObserver {
 public:
  using Mat3 = Eigen::Matrix3d;

  /// Throws std::invalid_argument naming the key (under `controller.observer`) when a parameter is
  /// not positive and finite; `measurement_std` is σ_m resolved.
  TargetObserver(const ObserverParameters& parameters, double measurement_std);

  const ObserverParameters& parameters() const { return p_; }
  double measurement_std() const { return sigma_m_; }
  /// q resolved (process_noise_of).
  double process_noise() const { return q_; }

  /// Back to no frame.
  void reset() noexcept;
  bool initialised() const { return initialised_; }
  /// The capture time of the last frame used [s].
  double time() const { return t_; }
  /// Frames used since the start.
  std::uint64_t updates() const { return updates_; }

  /// Frame j's measurement p_wo,j taken at t_j, later than the last: the prior from the first,
  /// else predict from the last frame's time to t_j, then update. Allocation-free, never throws.
  void update(double t_j, const Vec2& measurement) noexcept;
  /// The estimate predicted to t >= time() (the posterior itself at t = time()), without storing.
  TargetEstimate predict(double t) const noexcept;

  /// The posterior covariance of each axis' (p, ṗ, p̈) at time().
  const Mat3& covariance() const { return P_; }
  /// The last update's Kalman gain (per axis, on the predicted state).
  const Eigen::Vector3d& gain() const { return K_; }

  /// Φ(Δ) and Q(Δ) of the model over Δ >= 0 (3 × 3; for cv the third row and column are zero).
  Mat3 transition(double dt) const noexcept;
  Mat3 process_covariance(double dt) const noexcept;

 private:
  ObserverParameters p_;
  double sigma_m_;
  double q_;
  bool initialised_ = false;
  double t_ = 0;
  std::uint64_t updates_ = 0;
  Eigen::Matrix<double, 3, 2> x_ = Eigen::Matrix<double, 3, 2>::Zero();  // columns: x, y axes
  Mat3 P_ = Mat3::Zero();
  Eigen::Vector3d K_ = Eigen::Vector3d::Zero();
};

}  // namespace visforce
