#include "visforce/analysis/certificate.hpp"

#include <cmath>
#include <limits>

namespace visforce {
namespace {

class Scanner {
 public:
  Scanner(const DissipationModel& m, const TwoLinkArm& arm, double min_det, std::optional<double> gamma)
      : m_(m), arm_(arm), min_det_(min_det), gamma_(gamma) {
    s_.min_abs_det_J = std::numeric_limits<double>::infinity();
  }

  void add(const Vec2& q) {
    const double det = std::abs(arm_.jacobian_determinant(q));
    s_.min_abs_det_J = std::min(s_.min_abs_det_J, det);
    if (det < min_det_) {
      ++s_.excluded;
      return;
    }
    ++s_.used;
    ArmData d;
    arm_.compute(q, Vec2::Zero(), d);
    if (const auto g = gamma_min(m_, d.J_p, d.M)) {
      if (!s_.gamma_min_certifiable || *g > *s_.gamma_min_certifiable) {
        s_.gamma_min_certifiable = *g;
        s_.gamma_worst_q = q;
      }
    } else {
      ++s_.not_certifiable;
      const double a = min_eigenvalue(dissipation_Q(m_, d.J_p) - half_output_weight(m_));
      if (a < worst_a_) {
        worst_a_ = a;
        s_.worst_uncertifiable_q = q;
      }
    }
    if (gamma_) {
      const double e = min_eigenvalue(theorem2_P(m_, d.J_p, d.M, *gamma_));
      if (!s_.P_min_eig || e < *s_.P_min_eig) {
        s_.P_min_eig = e;
        s_.P_min_q = q;
      }
    }
  }

  ConfigurationScan result() {
    // Every configuration was singular: the γ-parts stay empty and no determinant is infinite.
    if (!std::isfinite(s_.min_abs_det_J)) s_.min_abs_det_J = 0.0;
    return s_;
  }

 private:
  const DissipationModel& m_;
  const TwoLinkArm& arm_;
  double min_det_;
  std::optional<double> gamma_;
  ConfigurationScan s_;
  double worst_a_ = std::numeric_limits<double>::infinity();
};

}  // namespace

ConfigurationScan scan_configurations(const DissipationModel& m, const TwoLinkArm& arm,
                                      const std::vector<Vec2>& configurations, double min_det,
                                      std::optional<double> gamma) {
  Scanner s(m, arm, min_det, gamma);
  for (const Vec2& q : configurations) s.add(q);
  return s.result();
}

ConfigurationScan scan_region(const DissipationModel& m, const TwoLinkArm& arm, const JointRegion& region,
                              std::optional<double> gamma) {
  Scanner s(m, arm, region.min_det, gamma);
  for (std::size_t i = 0; i < region.size(); ++i) s.add(region.point(i));
  return s.result();
}

}  // namespace visforce
