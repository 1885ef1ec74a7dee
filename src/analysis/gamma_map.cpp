#include "visforce/analysis/gamma_map.hpp"

#include <charconv>
#include <cmath>

#include "core/format.hpp"

namespace visforce {
namespace {

}  // namespace

std::string gamma_map_csv(const DissipationModel& m, const TwoLinkArm& arm, const JointRegion& region) {
  std::string out = kGammaMapHeader;
  out += '\n';
  out.reserve(region.size() * 80);
  ArmData d;
  for (std::size_t i = 0; i < region.size(); ++i) {
    const Vec2 q = region.point(i);
    const double det = std::abs(arm.jacobian_determinant(q));
    append_exact(out, q[0]);
    out += ',';
    append_exact(out, q[1]);
    out += ',';
    append_exact(out, det);
    out += ',';
    if (det < region.min_det) {
      out += ",singular\n";
      continue;
    }
    arm.compute(q, Vec2::Zero(), d);
    const std::optional<double> g = gamma_min(m, d.J_p, d.M);
    if (g && std::isfinite(*g)) {
      append_exact(out, *g);
      out += ",certifiable\n";
    } else {
      out += ",no_gamma\n";
    }
  }
  return out;
}

std::string gamma_map_csv(const Scenario& sc, TargetVelocity loop) {
  const ClosedLoop closed = make_closed_loop(sc);
  const DissipationModel m = DissipationModel::from(sc.controller, sc.weights, loop);
  return gamma_map_csv(m, closed.controller().arm(), sc.region);
}

}  // namespace visforce
