#pragma once
// What the two-link arm's linearisation (equilibrium.cpp) and a chain's (chain_linearisation.cpp)
// share: the loop they are about, the differences' step, the observer's part.
#include <string>

#include <Eigen/Core>

#include "core/format.hpp"
#include "visforce/core/target_observer.hpp"
#include "visforce/sim/scenario.hpp"

namespace visforce::analysis_detail {

/// The scenario with the target at rest where the run ends and no disturbance.
inline Scenario at_rest(const Scenario& sc) {
  Scenario r = sc;
  const Vec2 p = sc.plant.target.position_at(sc.simulation.duration);
  r.plant.target = TargetMotion{};
  r.plant.target.kind = TargetMotionKind::static_target;
  r.plant.target.position = p;
  r.controller.target = r.plant.target;
  r.plant.disturbance = Disturbance{};
  r.has_disturbance = false;
  return r;
}

/// Gauss–Newton towards an equilibrium (a chain's, the three-dimensional loop's) stops when a step no
/// longer lowers the residual, or after this many steps; a step longer than kMaxGaussNewtonStep
/// [rad or m] is shortened to it, so that a far start does not jump branches.
inline constexpr int kMaxGaussNewtonSteps = 100;
inline constexpr double kMaxGaussNewtonStep = 0.2;

/// "(v0, v1, ...)" with format_short: a joint vector in a message.
inline std::string vector_text(const Eigen::VectorXd& v) {
  std::string out = "(";
  for (Eigen::Index i = 0; i < v.size(); ++i) out += (i ? ", " : "") + format_short(v[i]);
  return out + ")";
}

/// Central differences: the step h = 1e-6 of each variable's scale balances the truncation error
/// (h² |f'''|, about 1e-12 relative) against the rounding (1e-16 |f| / h, about 1e-10 relative).
inline constexpr double kDefaultStep = 1e-6;

/// The estimated loop's part of a linearisation (ObserverLinearisation, ChainObserverLinearisation)
/// from the controller's parameters `cp` and the partials found: σ_m as the sampled controller
/// resolves it (from the camera when not given).
template <class ObserverLin, class Parameters, class Row, class Column>
void set_observer(ObserverLin& o, const Parameters& cp, double camera_scale, const Scenario& sc, double p_hat,
                  const Row& C_m, const Column& G_p, const Column& G_v) {
  o.parameters = cp.observer;
  const CameraSensing camera = sc.sensing ? sc.sensing->camera : CameraSensing{};
  o.parameters.measurement_noise = measurement_noise_of(cp.observer, camera_scale, camera.noise, camera.quantization);
  o.image = cp.image;
  o.p_hat = p_hat;
  o.C_m = C_m;
  o.G_p = G_p;
  o.G_v = G_v;
}

}  // namespace visforce::analysis_detail
