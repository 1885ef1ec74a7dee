#pragma once
// `visforce certify` of a three-dimensional scenario (docs/three-d.md, "Certify"): for the known and
// the unknown loop, the scenario's run and, along it, Lemma 1's equality, uᵀν ≤ 0, Theorem 2's
// γ_min(q(t)) and P(q(t); γ) ⪰ 0 with the measured L2 bound; and over a joint box around the runs, a
// seeded multi-start search of λ_min(P(q; γ)) (search_spatial_region). A box in seven dimensions is
// not gridded: the search finding no violation is evidence, not proof (docs/three-d.md says how much).
#include <array>
#include <optional>
#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "visforce/config.hpp"
#if VISFORCE_HAS_URDF
#include "visforce/analysis/spatial_region_search.hpp"
#include "visforce/spatial/spatial_scenario.hpp"

namespace visforce {

struct SpatialLoopCertificate {
  TargetVelocity loop = TargetVelocity::known;
  RunStatus run_status = RunStatus::ok;
  std::size_t samples = 0;
  /// Lemma 1: the largest |V(t) − V(0) − ∫uᵀν − ∫xᵀBw| over the samples, and the largest uᵀν.
  double lemma1_residual = 0, max_uv = 0;
  double V_initial = 0;
  /// Theorem 2 along the run: the largest γ_min(q(t)) and where; nullopt when Q − ½εᵀε is not
  /// positive definite at some sample (no γ holds there).
  std::optional<double> gamma_min;
  double gamma_min_t = 0;
  Eigen::VectorXd gamma_min_q;
  /// With γ: the least λ_min(P(q(t); γ)) over the samples (γ = +∞ without one: λ_min(Q − ½εᵀε)).
  double P_min_eig = 0;
  /// ∫‖z‖², ∫‖w‖², and the run's bound ∫‖z‖² ≤ γ²∫‖w‖² + 2(V(0) − V(T)) (with γ).
  double z_energy = 0, w_energy = 0, V_final = 0;
  std::optional<bool> l2_bound_holds;
  SpatialRegionSearchResult region;  ///< at γ (+∞ without one)

  /// The run ended ok (a lost contact breaks Lemma 1's storage) and, with γ: P(γ) ⪰ 0 at every
  /// sample, no violation found in the box, and the measured bound holds; without: Q − ½εᵀε ≻ 0 at
  /// every sample and wherever the search looked.
  bool holds(const std::optional<double>& gamma) const;
};

struct SpatialCertificate {
  std::string scenario;
  std::optional<double> gamma;
  Eigen::VectorXd region_lower, region_upper;  ///< the box searched
  SpatialRegionSearchOptions search;           ///< its starts, budget and seed
  std::array<SpatialLoopCertificate, 2> loops; ///< known, unknown
  /// The known loop's verdict, as the planar certificate's (the unknown loop is reported).
  bool holds() const { return loops[0].holds(gamma); }
};

/// How far the default box reaches beyond the runs' joint ranges [rad].
inline constexpr double kSpatialRegionMargin = 0.1;

/// Certifies the scenario's loops. The box is the scenario's analysis.region.joints, or the joint
/// ranges both runs cover widened by kSpatialRegionMargin on each side, within the URDF's limits.
SpatialCertificate certify_spatial(const SpatialScenario& scenario);

nlohmann::ordered_json spatial_certificate_json(const SpatialCertificate& certificate);
/// A table a person reads at a glance.
std::string spatial_certificate_table(const SpatialCertificate& certificate);

}  // namespace visforce
#endif
