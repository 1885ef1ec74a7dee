#include "visforce/chain/chain_certificate.hpp"

#include <cmath>
#include <limits>
#include <random>

namespace visforce {

ChainScan scan_chain_configurations(const ChainDissipationModel& m, const PlanarChain& arm,
                                    const std::vector<Eigen::VectorXd>& configurations, double min_det,
                                    std::optional<double> gamma) {
  ChainScan s;
  const ConfigurationCounts counts =
      visit_configurations(arm, configurations, min_det, [&](const Eigen::VectorXd& q, const PlanarChainData& d) {
        if (const auto g = chain_gamma_min(m, d.J_y, d.J_tool, d.M)) {
          if (!s.gamma_min_certifiable || *g > *s.gamma_min_certifiable) {
            s.gamma_min_certifiable = *g;
            s.gamma_worst_q = q;
          }
        } else {
          ++s.not_certifiable;
        }
        if (gamma) {
          const double e = smallest_eigenvalue(chain_theorem2_P(m, d.J_y, d.J_tool, d.M, *gamma));
          if (!s.P_min_eig || e < *s.P_min_eig) {
            s.P_min_eig = e;
            s.P_min_q = q;
          }
        }
      });
  s.used = counts.used;
  s.excluded = counts.excluded;
  s.min_manipulability = counts.min_manipulability;
  return s;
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
