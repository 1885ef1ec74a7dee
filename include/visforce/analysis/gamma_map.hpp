#pragma once
// γ_min(q) of Theorem 2 at every point of a scenario's joint-space region, as a table a plot can draw:
// DIR/gamma_map_known.csv and DIR/gamma_map_unknown.csv, written next to certificate.json.
#include <string>

#include "visforce/analysis/certificate.hpp"
#include "visforce/analysis/dissipation.hpp"
#include "visforce/sim/scenario.hpp"

namespace visforce {

/// The header of a gamma map file. One row per grid point of the region, in the order of
/// JointRegion::point: q1, q2 [rad], |det J_p| [m^2], γ_min(q) (empty where there is none) and the
/// point's status: `certifiable`, `singular` (|det J_p| < min_det, left out) or `no_gamma` (Q − ½εᵀε
/// is not positive definite there, so no γ works). Never an infinity or a NaN.
inline constexpr const char* kGammaMapHeader = "q1,q2,abs_det_J,gamma_min,status";

/// The gamma map of the loop `m` of `arm` over `region`, 17 significant digits.
std::string gamma_map_csv(const DissipationModel& m, const TwoLinkArm& arm, const JointRegion& region);

/// The gamma map of `scenario`'s region for `loop`, with the controller's model (the one certify
/// uses). `visforce certify` writes it as DIR/gamma_map_known.csv and DIR/gamma_map_unknown.csv.
std::string gamma_map_csv(const Scenario& scenario, TargetVelocity loop);

}  // namespace visforce
