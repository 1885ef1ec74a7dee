#include "visforce/chain/chain_certificate.hpp"

#include <cmath>
#include <limits>
#include <random>

namespace visforce {

ChainConfigurationTerms chain_configuration_terms(const PlanarChain& arm, const std::vector<Eigen::VectorXd>& configurations,
                                                  double min_det) {
  ChainConfigurationTerms t;
  t.counts = visit_configurations(arm, configurations, min_det, [&](const Eigen::VectorXd& q, const PlanarChainData& d) {
    t.q.push_back(q);
    t.J_y.push_back(d.J_y);
    t.J_tool.push_back(d.J_tool);
    t.M.push_back(d.M);
  });
  return t;
}

ChainScan scan_chain_configurations(const ChainDissipationModel& m, const ChainConfigurationTerms& t,
                                    std::optional<double> gamma) {
  ChainScan s;
  for (std::size_t i = 0; i < t.q.size(); ++i) {
    if (const auto g = chain_gamma_min(m, t.J_y[i], t.J_tool[i], t.M[i])) {
      if (!s.gamma_min_certifiable || *g > *s.gamma_min_certifiable) {
        s.gamma_min_certifiable = *g;
        s.gamma_worst_q = t.q[i];
      }
    } else {
      ++s.not_certifiable;
    }
    if (gamma) {
      const double e = smallest_eigenvalue(chain_theorem2_P(m, t.J_y[i], t.J_tool[i], t.M[i], *gamma));
      if (!s.P_min_eig || e < *s.P_min_eig) {
        s.P_min_eig = e;
        s.P_min_q = t.q[i];
      }
    }
  }
  s.used = t.counts.used;
  s.excluded = t.counts.excluded;
  s.min_manipulability = t.counts.min_manipulability;
  return s;
}

ChainScan scan_chain_configurations(const ChainDissipationModel& m, const PlanarChain& arm,
                                    const std::vector<Eigen::VectorXd>& configurations, double min_det,
                                    std::optional<double> gamma) {
  return scan_chain_configurations(m, chain_configuration_terms(arm, configurations, min_det), gamma);
}

std::vector<Eigen::VectorXd> box_samples(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, std::size_t count,
                                         std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  // The draw, not std::uniform_real_distribution, whose algorithm the standard leaves open: 53 random
  // bits as a double in [0, 1), the same on every standard library.
  const auto unit = [&rng] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  std::vector<Eigen::VectorXd> out(count, Eigen::VectorXd(lower.size()));
  for (Eigen::VectorXd& q : out) {
    for (Eigen::Index i = 0; i < lower.size(); ++i) q[i] = lower[i] + (upper[i] - lower[i]) * unit();
  }
  return out;
}

}  // namespace visforce
