#pragma once
// Local stability of the sampled loop (docs/sampled-loop.md) at its equilibrium: the sampling
// pattern repeats with the period P, so the loop linearised at the equilibrium is a linear periodic
// system, and the monodromy Φ over one period decides local exponential stability (ρ(Φ) < 1).
// The margins are the latencies and the control rate at which ρ reaches 1 (docs/margins.md).
#include <complex>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "visforce/core/controller.hpp"
#include "visforce/core/target_observer.hpp"
#include "visforce/sim/scenario.hpp"
#include "visforce/analysis/progress.hpp"

namespace visforce {

/// The equilibrium x* of a scenario: the target at rest where the run ends (p_wo(duration)), s = 0
/// (F_x = F_dx, c_y = c_dy), q̇ = 0, on the elbow branch of q(0).
struct Equilibrium {
  Vec2 q{0, 0};     ///< [rad]
  Vec2 p_wc{0, 0};  ///< (x0 − F_dx / k_ex, y_wo − c_dy z_wo / λ) [m]
  Vec2 p_wo{0, 0};  ///< the target at rest [m]
  Vec2 tau{0, 0};   ///< the controller's torque there, g − J_pᵀF [N m]
};

/// Throws std::invalid_argument naming the reason when p_wc* is out of the arm's reach or J_p is
/// singular there (|det J_p| < analysis.singular_det).
Equilibrium equilibrium(const Scenario& scenario);

/// The period of the sampling pattern: the least common multiple of the control period and the
/// camera period, as the number of ticks and of frames it holds.
struct SamplingPeriod {
  double period = 0;        ///< P [s]
  std::uint64_t ticks = 0;  ///< P · control_rate
  std::uint64_t frames = 0; ///< P · camera.rate
};

/// Throws std::invalid_argument when the rates are not commensurate with P <= 1 s (to 1e-9).
SamplingPeriod sampling_period(const SensingOptions& sensing);

/// The monodromy of the sampled loop linearised at x*, with noise, dropouts and torque limits off.
/// Its state at a tick where a capture also happens (the start of the period): δq, δq̇, the c_y of
/// every frame captured before and still to be used, the force sensor's filtered readings the
/// next ticks still need (the filter's state and the delay line), and with the observer the
/// posteriors (p̂, ṗ̂, and p̈̂ for ca, of the y axis) of those frames and of the last one captured.
struct Monodromy {
  SamplingPeriod period;
  Eigen::MatrixXd Phi;
  std::vector<std::complex<double>> eigenvalues;  ///< by decreasing modulus
  double rho = 0;         ///< max |eig Φ|
  double decay_rate = 0;  ///< −ln ρ / P [1/s]
  /// A chain's (analysis/chain_margins.hpp): the dimension of the self-motion left out of the
  /// eigenvalues, and max |Φ V − V| over its basis V. 0 on the two-link arm.
  int self_motion = 0;
  double self_motion_residual = 0;
};

/// The estimated loop's part of the linearisation (target_velocity: estimated): the frame's
/// measurement of the target, δp_wo,y = C_m δx at capture (PassivityController::
/// target_measurement of the frame's image and the encoders), and the torque's partials in the
/// estimate predicted to the tick, p̂_wo,y (image: predicted only) and ṗ̂_wo,y. Only the y axis
/// enters the law; the x axis's posterior feeds nothing back.
struct ObserverLinearisation {
  ObserverParameters parameters;  ///< measurement_noise resolved as the sampled controller does
  ImageSource image = ImageSource::frame;
  double p_hat = 0;               ///< p̂_wo,y* = p_wo,y(q*, f*): the measurement at x* [m]
  Eigen::Matrix<double, 1, 4> C_m;
  Eigen::Matrix<double, 2, 1> G_p;  ///< ∂τ/∂p̂_wo,y [N m / m]
  Eigen::Matrix<double, 2, 1> G_v;  ///< ∂τ/∂ṗ̂_wo,y [N m s / m]
};

/// The linearisation the monodromy is built from, at x*: the plant under a held torque
/// (δẋ = A δx + B δτ), what the sensors read (δc_y = C_c δx, δF = C_F δx) and the controller's
/// torque (δτ = G_x δx + G_F δF̃ + G_c δc_y, + G_p δp̂_wo,y + G_v δṗ̂_wo,y with the observer).
/// Central differences of the nonlinear model.
struct SampledLinearisation {
  Equilibrium x_star;
  Eigen::Matrix4d A;
  Eigen::Matrix<double, 4, 2> B;
  Eigen::Matrix<double, 1, 4> C_c;
  Eigen::Matrix<double, 2, 4> C_F;
  Eigen::Matrix<double, 2, 4> G_x;
  Eigen::Matrix2d G_F;
  Eigen::Matrix<double, 2, 1> G_c;
  std::optional<ObserverLinearisation> observer;  ///< the estimated loop only
};

/// The observer's periodic steady state for frames every `frame_period` [s], dropouts off: its
/// own Riccati recursion (transition, process_covariance and the update of TargetObserver),
/// from the first frame's prior, iterated until the gain changes by at most 1e-13 of itself.
/// The posterior then follows x̂_j = A x̂_{j−1} + K p_wo,j on each axis, A = (I − K H) Φ(T).
struct SteadyStateObserver {
  Eigen::Vector3d gain = Eigen::Vector3d::Zero();  ///< K on (p, ṗ, p̈); K_3 = 0 for cv
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  ///< the posterior's P
  Eigen::Matrix3d posterior_map = Eigen::Matrix3d::Zero();  ///< A = (I − K H) Φ(T)
  std::uint64_t iterations = 0;  ///< frames until convergence
};
/// Throws std::invalid_argument when the gain has not converged within 10⁶ frames.
SteadyStateObserver steady_state_observer(const TargetObserver& observer, double frame_period);

/// `step`: the relative step of the central differences (the default balances truncation, about
/// step² relative, against rounding, about 1e-16 / step).
SampledLinearisation linearise_sampled_loop(const Scenario& scenario, double step = 1e-6);

/// Φ for the scenario's `sensing` (required: throws std::invalid_argument without one).
Monodromy monodromy(const Scenario& scenario);
/// Φ from a linearisation, for other sensing options (the margins vary the latencies and rates).
Monodromy monodromy(const SampledLinearisation& linearisation, const SensingOptions& sensing);

/// Eigenvalues of the continuous loop's Jacobian (21) at x*, by decreasing real part.
std::vector<std::complex<double>> continuous_eigenvalues(const Scenario& scenario);

/// A margin: the value, or none with the reason.
struct Margin {
  std::optional<double> value;
  std::string reason;  ///< when there is no value
};

/// The largest camera latency L such that ρ < 1 for every latency in [0, L], at the scenario's
/// rates: ρ is constant on each interval between consecutive crossings t_k − t_j, scanned upwards
/// from 0 to `max_latency`.
Margin camera_delay_margin(const SampledLinearisation& lin, const SensingOptions& sensing, double max_latency);
/// The same for the force sensor's latency, in whole control periods.
Margin force_delay_margin(const SampledLinearisation& lin, const SensingOptions& sensing, double max_latency);
/// The lowest control rate of `rates` at which the loop, and at every higher rate of the list, is
/// stable.
Margin control_rate_margin(const SampledLinearisation& lin, const SensingOptions& sensing, std::vector<double> rates);

/// ρ over camera rates × latencies, in parallel; rates outer, latencies inner. A cell whose
/// period cannot be formed is NaN.
struct MarginsMap {
  std::vector<double> rates, latencies;
  std::vector<double> rho;  ///< rates.size() × latencies.size()
};
/// `progress` is told of each finished cell.
MarginsMap margins_map(const SampledLinearisation& lin, const SensingOptions& sensing, const MarginsOptions& options,
                       const ProgressCallback& progress = {});

/// Everything `visforce margins` reports for a scenario with `sensing` (analysis.margins or its
/// defaults for the ranges), of the two-link arm's linearisation or a chain's.
template <class Linearisation>
struct BasicMarginsReport {
  Linearisation linearisation;
  Monodromy at_operating_point;
  std::vector<std::complex<double>> continuous;
  Margin camera, force_sensor, control_rate;
  MarginsMap map;
};
using MarginsReport = BasicMarginsReport<SampledLinearisation>;
/// Throws std::invalid_argument (bad input: exit 2) without `sensing`, on the MuJoCo plant, or when
/// the equilibrium or the period cannot be formed. `progress` is told of each finished cell of the map.
MarginsReport margins(const Scenario& scenario, const ProgressCallback& progress = {});

/// margins.json: the keys of docs/margins.md, the resolved scenario last.
/// `resolved`: the scenario as io dumps it (scenario_to_json), which this layer cannot write.
nlohmann::ordered_json margins_json(const Scenario& scenario, const MarginsReport& report,
                                    const nlohmann::ordered_json& resolved);
/// margins_map.csv: camera_rate,latency,rho; rho empty where the cell has no period.
std::string margins_map_csv(const MarginsMap& map);

}  // namespace visforce
