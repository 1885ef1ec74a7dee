#pragma once
// The controller of a planar chain as it runs on hardware: the semantics of `sensing`
// (docs/sampled-loop.md) with ChainController's law. At each tick t_k it takes the newest camera
// frame that has arrived and the force sensor's reading, forms s from them, computes τ_k by (19),
// (26) with the chain's Jacobians, clips it to the joints' limits and holds it until t_{k+1}.
#include <cstdint>
#include <optional>

#include <Eigen/Core>

#include "visforce/chain/chain_controller.hpp"
#include "visforce/sim/sampled_sensors.hpp"
#include "visforce/sim/sensing.hpp"

namespace visforce {

/// What the chain's controller did at one tick.
struct ChainTickResult : TickTiming {
  Eigen::VectorXd tau;               ///< τ_k after clipping, held until t_{k+1}
  ChainControllerOutput controller;  ///< the update itself, τ before clipping
  TargetEstimate estimate;           ///< estimated loop: the observer's prediction to t_k
};

class ChainSampledController {
 public:
  /// `torque_limit`: one limit per joint, > 0 (+inf: none); sensing.torque_limit is not used. Throws
  /// std::invalid_argument as check(SensingOptions) does, and naming sensing.torque_limit when it
  /// does not have one positive entry per joint. Reserves what a run of `duration` [s] needs.
  ChainSampledController(const ChainController& controller, const SensingOptions& sensing,
                         const Eigen::VectorXd& torque_limit, double duration);

  const ChainController& controller() const { return controller_; }
  const SampledSensors& sensors() const { return sensors_; }
  const Eigen::VectorXd& torque_limit() const { return limit_; }

  void reset();
  /// Frame j = next_frame() from the true image f(t_j) [px], the image's rotation θ(t_j) [rad] and
  /// the encoders' q(t_j), from which the estimated loop's frame measures the target
  /// (ChainController::target_measurement).
  void capture(const Vec2& f, double theta, const Eigen::Ref<const Eigen::VectorXd>& q, bool found = true) noexcept;
  /// Tick k = next_tick() at t_k from the exact q, q̇ and the true contact force F(t_k); the
  /// estimated loop first updates its observer with the frames arrived since the last tick, as
  /// SampledController does, and predicts it to t_k.
  const ChainTickResult& tick(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& dq,
                              const Vec2& F) noexcept;
  const ChainTickResult& last_tick() const { return last_; }
  /// The estimated loop's observer (none otherwise).
  const std::optional<TargetObserver>& observer() const { return observer_; }

 private:
  ChainController controller_;
  SampledSensors sensors_;
  Eigen::VectorXd limit_;
  ChainTickResult last_;
  std::optional<TargetObserver> observer_;
  std::uint64_t observed_ = 0;  // frames [0, observed_) have updated the observer
  PlanarChainData scratch_;     // the controller's model at a capture
};

}  // namespace visforce
