#pragma once
// The margins of the sampled loop on a planar URDF arm (arm.urdf, the chain layer): the monodromy,
// delay and rate margins and the map of margins.hpp, at an equilibrium of the chain. For n > 2
// joints the equilibria form a manifold of dimension n − 2 (the self-motion, invisible to s), along
// which the monodromy has n − 2 eigenvalues at 1 whatever the gains; the margins are those of the
// motion transversal to it (docs/margins.md). Built with VISFORCE_WITH_URDF.
#include <complex>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "visforce/analysis/margins.hpp"
#include "visforce/config.hpp"

#if VISFORCE_HAS_URDF
namespace visforce {

/// An equilibrium of a URDF arm's scenario: the target at rest where the run ends (p_wo(duration)),
/// s = 0 (the tool's x at x0 − F_dx / k_ex, the camera's y at y_wo − c_dy z_wo / λ), q̇ = 0. For
/// n > 2 the one nearest q(0) in the sense of Gauss–Newton: minimum-norm steps
/// q ← q − J_yᵀ(J_y J_yᵀ)⁻¹ r(q) from arm.q0 until the task residual r stops falling.
struct ChainEquilibrium {
  Eigen::VectorXd q;          ///< [rad or m]
  Vec2 p_tool{0, 0};          ///< the tool's origin there [m]
  Vec2 p_cam{0, 0};           ///< the camera's origin there [m]
  Vec2 p_wo{0, 0};            ///< the target at rest [m]
  Eigen::VectorXd tau;        ///< the controller's torque there, g − J_toolᵀF [N m]
  double residual = 0;        ///< max |r(q*)| [m]
  int iterations = 0;         ///< Gauss–Newton steps taken from q(0)
  double manipulability = 0;  ///< √det(J_y J_yᵀ) at q* [m^2]
  /// n × (n − 2): an orthonormal basis of null J_y(q*), the equilibrium manifold's tangent in q.
  Eigen::MatrixXd self_motion;
};

/// Throws std::invalid_argument naming the reason when Gauss–Newton does not reach s = 0 from
/// arm.q0 (the target or the wall out of reach) or J_y is singular there (√det(J_y J_yᵀ) <
/// simulation.singular_det), or when the scenario's arm is not arm.urdf.
ChainEquilibrium chain_equilibrium(const Scenario& scenario);

/// The estimated loop's part of the linearisation, as ObserverLinearisation for n joints.
struct ChainObserverLinearisation {
  ObserverParameters parameters;  ///< measurement_noise resolved as the sampled controller does
  ImageSource image = ImageSource::frame;
  double p_hat = 0;               ///< p̂_wo,y* [m]
  Eigen::Matrix<double, 1, Eigen::Dynamic> C_m;  ///< 1 × 2n
  Eigen::VectorXd G_p;            ///< ∂τ/∂p̂_wo,y, n entries [N m / m]
  Eigen::VectorXd G_v;            ///< ∂τ/∂ṗ̂_wo,y [N m s / m]
};

/// SampledLinearisation for n joints: δx = (δq, δq̇) ∈ R²ⁿ, δτ ∈ Rⁿ. Central differences of the
/// chain's nonlinear loop (ChainClosedLoop under a held torque, ChainController's law).
struct ChainSampledLinearisation {
  ChainEquilibrium x_star;
  Eigen::MatrixXd A;                                 ///< 2n × 2n
  Eigen::MatrixXd B;                                 ///< 2n × n
  Eigen::Matrix<double, 1, Eigen::Dynamic> C_c;      ///< 1 × 2n
  Eigen::Matrix<double, 2, Eigen::Dynamic> C_F;      ///< 2 × 2n
  Eigen::MatrixXd G_x;                               ///< n × 2n
  Eigen::Matrix<double, Eigen::Dynamic, 2> G_F;      ///< n × 2
  Eigen::VectorXd G_c;                               ///< n × 1
  std::optional<ChainObserverLinearisation> observer;  ///< the estimated loop only
};

/// Throws as chain_equilibrium(); `step` as linearise_sampled_loop's.
ChainSampledLinearisation linearise_chain_sampled_loop(const Scenario& scenario, double step = 1e-6);

/// Φ for `sensing`, its state that of monodromy() with δq, δq̇ of n joints. `eigenvalues`, `rho` and
/// `decay_rate` are those of Φ on the quotient by the self-motion: the columns (δq ∈ null J_y(q*),
/// the rest 0) span an invariant subspace on which Φ is the identity, `self_motion` its dimension and
/// `self_motion_residual` max |Φ V − V| over that basis V (the finite differences' error).
Monodromy monodromy(const ChainSampledLinearisation& linearisation, const SensingOptions& sensing);

/// Eigenvalues of the continuous loop's Jacobian at x*, on the quotient by the self-motion (where
/// it has n − 2 zeros), by decreasing real part.
std::vector<std::complex<double>> chain_continuous_eigenvalues(const Scenario& scenario);

/// The margins and the map of margins.hpp for a chain's linearisation.
Margin camera_delay_margin(const ChainSampledLinearisation& lin, const SensingOptions& sensing, double max_latency);
Margin force_delay_margin(const ChainSampledLinearisation& lin, const SensingOptions& sensing, double max_latency);
Margin control_rate_margin(const ChainSampledLinearisation& lin, const SensingOptions& sensing, std::vector<double> rates);
MarginsMap margins_map(const ChainSampledLinearisation& lin, const SensingOptions& sensing, const MarginsOptions& options,
                       const ProgressCallback& progress = {});

using ChainMarginsReport = BasicMarginsReport<ChainSampledLinearisation>;
/// `visforce margins` on a URDF arm. Throws std::invalid_argument as margins() does, and as
/// chain_equilibrium().
ChainMarginsReport chain_margins(const Scenario& scenario, const ProgressCallback& progress = {});

/// margins.json of a chain: the two-link file's keys, with the equilibrium's q and τ of n entries,
/// p_tool and p_cam for p_wc, and `self_motion` (dimension, basis, residual, Gauss–Newton steps).
nlohmann::ordered_json margins_json(const Scenario& scenario, const ChainMarginsReport& report,
                                    const nlohmann::ordered_json& resolved);

}  // namespace visforce
#endif
