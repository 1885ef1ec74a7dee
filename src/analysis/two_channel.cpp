#include "visforce/analysis/two_channel.hpp"

#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

namespace visforce {
namespace {

// Q − ½εᵀε − B_w B_wᵀ/(2γ_w²): A' of gamma_e_min.
Mat4 A_prime(const DissipationModel& m, const Mat2& J_p, const Mat2& M, double gamma_w) {
  const Mat4 B_w = estimated_loop_B_w(m, J_p, M);
  return dissipation_Q(m, J_p) - half_output_weight(m) - (B_w * B_w.transpose()) / (2.0 * gamma_w * gamma_w);
}

}  // namespace

Vec4 estimation_error_B(const DissipationModel& m, const Mat2& J_p, const Mat2& M) {
  // The controller's ṡ_c differs from ṡ by K_xy diag(0, 1)(ṗ̂_wo − ṗ_wo) = −(0, (λ/z_wo) e_v,y), so its
  // torque M K_p J_pᵀ K_Fc ṡ_c leaves −M K_p J_pᵀ K_Fc (0, (λ/z_wo) e_v,y) in the ξ-row.
  const Vec2 KFc_Kxy_ey(0.0, m.K_Fc[1] * m.camera_scale);
  Vec4 b = Vec4::Zero();
  b.head<2>() = -M * m.K_p.asDiagonal() * J_p.transpose() * KFc_Kxy_ey;
  return b;
}

Mat4 estimated_loop_B_w(const DissipationModel& m, const Mat2& J_p, const Mat2& M) {
  DissipationModel known = m;
  known.loop = TargetVelocity::known;
  return dissipation_B(known, J_p, M);
}

Mat4 two_channel_P(const DissipationModel& m, const Mat2& J_p, const Mat2& M, double gamma_w, double gamma_e) {
  const Vec4 b = estimation_error_B(m, J_p, M);
  return A_prime(m, J_p, M, gamma_w) - (b * b.transpose()) / (2.0 * gamma_e * gamma_e);
}

std::optional<double> gamma_e_min(const DissipationModel& m, const Mat2& J_p, const Mat2& M, double gamma_w) {
  const Mat4 A = A_prime(m, J_p, M, gamma_w);
  Eigen::LLT<Mat4> llt(A);
  if (llt.info() != Eigen::Success || min_eigenvalue(A) <= 0.0) return std::nullopt;
  // λ_max(b bᵀ, A') = bᵀA'⁻¹b = ‖L⁻¹b‖² with A' = L Lᵀ.
  const Vec4 y = llt.matrixL().solve(estimation_error_B(m, J_p, M));
  return std::sqrt(0.5 * y.squaredNorm());
}

namespace {

class TwoChannelScanner {
 public:
  TwoChannelScanner(const DissipationModel& m, const TwoLinkArm& arm, double min_det, double gamma_w)
      : m_(m), arm_(arm), min_det_(min_det) {
    s_.gamma_w = gamma_w;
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
    if (const auto g = gamma_e_min(m_, d.J_p, d.M, s_.gamma_w)) {
      if (!s_.gamma_e_certifiable || *g > *s_.gamma_e_certifiable) {
        s_.gamma_e_certifiable = *g;
        s_.gamma_e_worst_q = q;
      }
    } else {
      ++s_.not_certifiable;
      const double a = min_eigenvalue(A_prime(m_, d.J_p, d.M, s_.gamma_w));
      if (a < worst_a_) {
        worst_a_ = a;
        s_.worst_uncertifiable_q = q;
      }
    }
  }

  TwoChannelScan result() {
    if (!std::isfinite(s_.min_abs_det_J)) s_.min_abs_det_J = 0.0;
    return s_;
  }

 private:
  const DissipationModel& m_;
  const TwoLinkArm& arm_;
  double min_det_;
  TwoChannelScan s_;
  double worst_a_ = std::numeric_limits<double>::infinity();
};

}  // namespace

TwoChannelScan scan_two_channel(const DissipationModel& m, const TwoLinkArm& arm,
                                const std::vector<Vec2>& configurations, double min_det, double gamma_w) {
  TwoChannelScanner s(m, arm, min_det, gamma_w);
  for (const Vec2& q : configurations) s.add(q);
  return s.result();
}

TwoChannelScan scan_two_channel(const DissipationModel& m, const TwoLinkArm& arm, const JointRegion& region,
                                double gamma_w) {
  TwoChannelScanner s(m, arm, region.min_det, gamma_w);
  for (std::size_t i = 0; i < region.size(); ++i) s.add(region.point(i));
  return s.result();
}

}  // namespace visforce
