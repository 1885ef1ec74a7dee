#pragma once
// The margins of the three-dimensional sampled loop (docs/three-d.md, "Margins"): its equilibrium,
// the loop linearised there under the sampled controller's semantics, the monodromy over one period
// of the sampling pattern, and the delay and rate margins and the map of margins.hpp. A 7-joint arm
// has a one-dimensional self-motion (n − 6) along which the equilibria lie: the monodromy has an
// eigenvalue 1 there whatever the gains, and the margins are those of the motion transversal to it.
// Built with VISFORCE_WITH_URDF.
#include <complex>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "visforce/analysis/chain_margins.hpp"
#include "visforce/analysis/margins.hpp"
#include "visforce/config.hpp"

#if VISFORCE_HAS_URDF
#include "visforce/spatial/spatial_scenario.hpp"

namespace visforce {

/// An equilibrium of a three-dimensional scenario: the target at rest where the run ends
/// (p_o(duration)), s = 0 (the normal force F_d, the metric image error at c_d, R_c = R_d), q̇ = 0:
/// the one Gauss–Newton reaches from initial.q with minimum-norm steps q ← q + (K J_y)⁺ s(q), where
/// ∂s/∂q = −K(q) J_y(q) (ṡ with the target at rest), until |s| stops falling.
struct SpatialEquilibrium {
  Eigen::VectorXd q;                            ///< [rad]
  Eigen::Vector3d p_tool, p_cam, p_o;           ///< [m]
  Eigen::VectorXd tau;                          ///< the controller's torque there, g − J_t,vᵀF [N m]
  double residual = 0;                          ///< max |s(q*)| [N, px, 1]
  int iterations = 0;                           ///< Gauss–Newton steps from initial.q
  double manipulability = 0;                    ///< √det(J_y J_yᵀ) at q*
  Eigen::MatrixXd self_motion;                  ///< n × (n − 6): an orthonormal basis of null J_y(q*)
};

/// Throws std::invalid_argument naming the reason when Gauss–Newton does not reach s = 0 from
/// initial.q, or J_y is singular there (√det(J_y J_yᵀ) < simulation.singular_det).
SpatialEquilibrium spatial_equilibrium(const SpatialScenario& scenario);

/// The sampled loop linearised at x*, for monodromy_of: δx = (δq, δq̇) ∈ R²ⁿ, δτ ∈ Rⁿ; a frame
/// measures s_c ∈ R² (WallTask::frame_image_error of the true image), the force sensor's first
/// channel the normal force nᵀF (its second carries nothing). Central differences of the nonlinear
/// loop (SpatialClosedLoop under a held torque, SpatialController::update_from_measurements).
struct SpatialSampledLinearisation {
  SpatialEquilibrium x_star;
  Eigen::MatrixXd A;                             ///< 2n × 2n
  Eigen::MatrixXd B;                             ///< 2n × n
  Eigen::Matrix<double, 2, Eigen::Dynamic> C_c;  ///< ∂s_c/∂x of a frame, 2 × 2n
  Eigen::Matrix<double, 2, Eigen::Dynamic> C_F;  ///< the readings: (∂(nᵀF)/∂x, 0), 2 × 2n
  Eigen::MatrixXd G_x;                           ///< ∂τ/∂x, n × 2n
  Eigen::Matrix<double, Eigen::Dynamic, 2> G_F;  ///< ∂τ/∂F̃ (its second column 0), n × 2
  Eigen::Matrix<double, Eigen::Dynamic, 2> G_c;  ///< ∂τ/∂s_c, n × 2
  std::optional<ChainObserverLinearisation> observer;  ///< none: the three-dimensional loop has no observer yet
};

/// Throws as spatial_equilibrium(); `step` as linearise_sampled_loop's.
SpatialSampledLinearisation linearise_spatial_sampled_loop(const SpatialScenario& scenario, double step = 1e-6);

/// Φ for `sensing`, on the quotient by the self-motion (chain_margins.hpp's monodromy).
Monodromy monodromy(const SpatialSampledLinearisation& linearisation, const SensingOptions& sensing);

/// Eigenvalues of the continuous loop's Jacobian at x*, on the quotient by the self-motion, by
/// decreasing real part.
std::vector<std::complex<double>> spatial_continuous_eigenvalues(const SpatialScenario& scenario);

Margin camera_delay_margin(const SpatialSampledLinearisation& lin, const SensingOptions& sensing, double max_latency);
Margin force_delay_margin(const SpatialSampledLinearisation& lin, const SensingOptions& sensing, double max_latency);
Margin control_rate_margin(const SpatialSampledLinearisation& lin, const SensingOptions& sensing, std::vector<double> rates);
MarginsMap margins_map(const SpatialSampledLinearisation& lin, const SensingOptions& sensing, const MarginsOptions& options,
                       const ProgressCallback& progress = {});

using SpatialMarginsReport = BasicMarginsReport<SpatialSampledLinearisation>;
/// `visforce margins` of a three-dimensional scenario. Throws std::invalid_argument without
/// `sensing`, on the MuJoCo plant, for the estimated loop, and as spatial_equilibrium().
SpatialMarginsReport spatial_margins(const SpatialScenario& scenario, const ProgressCallback& progress = {});

/// margins.json: the planar file's keys, with the equilibrium's q, τ, p_tool, p_cam, p_o, and
/// `self_motion` as a chain's.
nlohmann::ordered_json margins_json(const SpatialScenario& scenario, const SpatialMarginsReport& report,
                                    const nlohmann::ordered_json& resolved);

}  // namespace visforce
#endif
