#include "visforce/gamma_map.hpp"

#include <charconv>
#include <cmath>

#include "visforce/output.hpp"

namespace visforce {
namespace {

void append(std::string& out, double v) {
  if (v == 0.0) v = 0.0;  // no "-0" in the file
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 17);
  out.append(buf, res.ptr);
}

}  // namespace

std::string gamma_map_csv(const DissipationModel& m, const TwoLinkArm& arm, const JointRegion& region) {
  std::string out = kGammaMapHeader;
  out += '\n';
  out.reserve(region.size() * 80);
  ArmData d;
  for (std::size_t i = 0; i < region.size(); ++i) {
    const Vec2 q = region.point(i);
    const double det = std::abs(arm.jacobian_determinant(q));
    append(out, q[0]);
    out += ',';
    append(out, q[1]);
    out += ',';
    append(out, det);
    out += ',';
    if (det < region.min_det) {
      out += ",singular\n";
      continue;
    }
    arm.compute(q, Vec2::Zero(), d);
    const std::optional<double> g = gamma_min(m, d.J_p, d.M);
    if (g && std::isfinite(*g)) {
      append(out, *g);
      out += ",certifiable\n";
    } else {
      out += ",no_gamma\n";
    }
  }
  return out;
}

void write_gamma_maps(const Scenario& sc, const std::filesystem::path& dir) {
  const ClosedLoop closed = make_closed_loop(sc);
  const TwoLinkArm& arm = closed.controller().arm();
  for (const TargetVelocity loop : {TargetVelocity::known, TargetVelocity::unknown}) {
    const DissipationModel m = DissipationModel::from(sc.controller, sc.weights, loop);
    const std::string name = loop == TargetVelocity::known ? "gamma_map_known.csv" : "gamma_map_unknown.csv";
    write_file_atomically(dir / name, gamma_map_csv(m, arm, sc.region));
  }
}

}  // namespace visforce
