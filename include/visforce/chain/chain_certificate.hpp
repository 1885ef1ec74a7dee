#pragma once
// Theorem 1's precondition and Theorem 2's certificate over a set of configurations of a planar chain:
// a run's samples, or a seeded sample of its joint limits (ConfigurationScan's counterpart for n joints).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "visforce/chain/chain_dissipation.hpp"
#include "visforce/chain/planar_chain.hpp"

namespace visforce {

struct ChainScan {
  std::size_t used = 0;             ///< configurations with √det(J_y J_yᵀ) >= min_det
  std::size_t excluded = 0;         ///< left out below it
  std::size_t not_certifiable = 0;  ///< no γ makes P ⪰ 0 there
  double min_manipulability = 0;    ///< over every configuration, used or not [m^2]
  std::optional<double> gamma_min_certifiable;  ///< max of γ_min(q) over the certifiable configurations
  Eigen::VectorXd gamma_worst_q;                ///< where
  std::optional<double> P_min_eig;  ///< the smallest eigenvalue of P(γ) at the given γ over the used ones
  Eigen::VectorXd P_min_q;          ///< where

  /// The γ that holds over the whole set, or nullopt when some configuration has none (or none was used).
  std::optional<double> gamma_min() const { return not_certifiable == 0 ? gamma_min_certifiable : std::nullopt; }
  /// γ works everywhere in the set.
  bool holds() const { return P_min_eig.has_value() && *P_min_eig >= 0.0 && not_certifiable == 0; }
};

/// What a scan of configurations counts, whatever it computes at each.
struct ConfigurationCounts {
  std::size_t used = 0, excluded = 0;
  double min_manipulability = 0;  ///< over every configuration, used or not [m^2]
};

/// Calls visit(q, data) for each configuration with √det(J_y J_yᵀ) >= min_det, `data` holding the arm's
/// terms at (q, q̇ = 0); the others are excluded.
template <class Visit>
ConfigurationCounts visit_configurations(const PlanarChain& arm, const std::vector<Eigen::VectorXd>& configurations,
                                         double min_det, Visit&& visit) {
  ConfigurationCounts c;
  c.min_manipulability = std::numeric_limits<double>::infinity();
  PlanarChainData d = arm.make_data();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(arm.dof());
  for (const Eigen::VectorXd& q : configurations) {
    arm.controller_terms(q, zero, d);
    const double manipulability = std::sqrt(std::max(0.0, (d.J_y * d.J_y.transpose()).determinant()));
    c.min_manipulability = std::min(c.min_manipulability, manipulability);
    if (manipulability < min_det) {
      ++c.excluded;
      continue;
    }
    ++c.used;
    visit(q, d);
  }
  if (!std::isfinite(c.min_manipulability)) c.min_manipulability = 0.0;
  return c;
}

/// The arm's terms of the certificate (J_y, J_tool, M at q̇ = 0) at each used configuration: they do
/// not depend on the gains, so scans of one set at many gains (`tune`) compute them once.
struct ChainConfigurationTerms {
  ConfigurationCounts counts;
  std::vector<Eigen::VectorXd> q;  ///< the used configurations, in the given order
  std::vector<TaskJacobian> J_y, J_tool;
  std::vector<Eigen::MatrixXd> M;
};

/// visit_configurations's used configurations and their terms.
ChainConfigurationTerms chain_configuration_terms(const PlanarChain& arm, const std::vector<Eigen::VectorXd>& configurations,
                                                  double min_det);

/// Scans `configurations` with the chain's J_y, J_tool and M; `gamma`: where P's smallest eigenvalue
/// is reported (none: not reported).
ChainScan scan_chain_configurations(const ChainDissipationModel& m, const PlanarChain& arm,
                                    const std::vector<Eigen::VectorXd>& configurations, double min_det,
                                    std::optional<double> gamma);
/// The same scan over terms computed once.
ChainScan scan_chain_configurations(const ChainDissipationModel& m, const ChainConfigurationTerms& terms,
                                    std::optional<double> gamma);

/// `count` configurations drawn uniformly from the box [lower, upper] by a std::mt19937_64 seeded with
/// `seed` (joint after joint, configuration after configuration): the same set on every machine.
std::vector<Eigen::VectorXd> box_samples(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, std::size_t count,
                                         std::uint64_t seed);

}  // namespace visforce
