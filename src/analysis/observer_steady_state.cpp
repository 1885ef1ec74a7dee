// The target observer's periodic steady state: the Kalman gain its Riccati recursion converges to
// for frames at a fixed period, which the linearised estimated loop uses (docs/margins.md).
#include <stdexcept>
#include <string>

#include "core/format.hpp"
#include "visforce/analysis/margins.hpp"

namespace visforce {

SteadyStateObserver steady_state_observer(const TargetObserver& observer, double T) {
  if (!(T > 0)) throw std::invalid_argument("the observer's frame period = " + format_shortest(T) + " s: must be > 0");
  using Mat3 = Eigen::Matrix3d;
  const ObserverParameters& p = observer.parameters();
  const double R = observer.measurement_std() * observer.measurement_std();
  const Mat3 F = observer.transition(T), Q = observer.process_covariance(T);
  // The recursion of TargetObserver::update from the first frame's prior, frame after frame.
  Mat3 P = Mat3::Zero();
  P(0, 0) = R;
  P(1, 1) = p.initial_velocity_std * p.initial_velocity_std;
  if (p.model == MotionModel::ca) P(2, 2) = p.initial_acceleration_std * p.initial_acceleration_std;
  Eigen::Vector3d K(1, 0, 0);
  const Eigen::RowVector3d H(1, 0, 0);
  // 10⁶ frames of 3 × 3 products take well under a second; a filter still moving after them has a
  // posterior map so close to the unit circle that no latency margin would mean much.
  constexpr std::uint64_t kMaxFrames = 1000000;
  for (std::uint64_t n = 1; n <= kMaxFrames; ++n) {
    const Mat3 Pp = F * P * F.transpose() + Q;
    const Eigen::Vector3d K_new = Pp.col(0) / (Pp(0, 0) + R);
    const Mat3 IKH = Mat3::Identity() - K_new * H;
    P = IKH * Pp * IKH.transpose() + R * K_new * K_new.transpose();
    // 1e-13: far below the central differences' 1e-10, and above the recursion's own rounding
    // (about 1e-16 of K), which it would otherwise never get under.
    const bool converged = (K_new - K).lpNorm<Eigen::Infinity>() <= 1e-13 * K_new.lpNorm<Eigen::Infinity>();
    K = K_new;
    if (converged) return {K, P, IKH * F, n};
  }
  throw std::invalid_argument("controller.observer.process_noise = " + format_shortest(observer.process_noise()) +
                              " against measurement_noise = " + format_shortest(observer.measurement_std()) +
                              " m: the Kalman gain for frames every " + format_short(T) +
                              " s has not converged within 1e6 frames (the margins need its steady state)");
}

}  // namespace visforce
