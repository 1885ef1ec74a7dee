#include "visforce/chain/chain_sampled_controller.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/format.hpp"

namespace visforce {

ChainSampledController::ChainSampledController(const ChainController& controller, const SensingOptions& sensing,
                                               const Eigen::VectorXd& torque_limit, double duration)
    : controller_(controller),
      sensors_(sensing, duration),
      limit_(torque_limit),
      last_{TickTiming{}, Eigen::VectorXd::Zero(controller_.arm().dof()), controller_.make_output()} {
  const int n = controller_.arm().dof();
  if (limit_.size() != n) {
    throw std::invalid_argument("sensing.torque_limit: has " + std::to_string(limit_.size()) +
                                " entries: the arm has " + std::to_string(n) + " joints");
  }
  for (int i = 0; i < n; ++i) {
    if (!(limit_[i] > 0)) {
      throw std::invalid_argument("sensing.torque_limit[" + std::to_string(i) + "] = " + format_shortest(limit_[i]) +
                                  ": must be > 0 (.inf: no limit)");
    }
  }
  reset();
}

void ChainSampledController::reset() {
  sensors_.reset();
  static_cast<TickTiming&>(last_) = TickTiming{};
  last_.tau.setZero();
}

const ChainTickResult& ChainSampledController::tick(const Eigen::Ref<const Eigen::VectorXd>& q,
                                                    const Eigen::Ref<const Eigen::VectorXd>& dq,
                                                    const Vec2& F) noexcept {
  ChainTickResult& r = last_;
  const ChainControllerParameters& p = controller_.parameters();
  const CameraFrame& fr = sensors_.read(F, p.desired_force, p.desired_image, r);
  controller_.update_from_error(ChainMeasurement{r.t, q, dq, r.F_reading, fr.f}, r.s_used, r.controller);
  r.saturated = clip_torque(r.controller.tau, limit_, r.tau);
  sensors_.count_tick(r.saturated);
  return r;
}

}  // namespace visforce
