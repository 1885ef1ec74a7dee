#include "visforce/sim/monitor.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/format.hpp"

namespace visforce {

bool sample_finite(const LoopSample& s) {
  return s.q.allFinite() && s.dq.allFinite() && s.ddq.allFinite() && s.tau.allFinite() && s.s.allFinite() &&
         s.xi.allFinite() && std::isfinite(s.V) && std::isfinite(s.uv) && std::isfinite(s.z_norm) &&
         s.p_wo_hat.allFinite() && s.dp_wo_hat.allFinite();
}

void AssumptionMonitor::watch(const LoopSample& s) {
  flag(std::abs(s.det_J) < singular_det_, singular_, s.t, EventKind::jacobian_near_singular, [&] {
    return "|det J_p| = " + format_short(std::abs(s.det_J)) + " m^2 < " + format_short(singular_det_) +
           " (Assumption 1)";
  });
  flag(!s.in_contact, lost_contact_, s.t, EventKind::contact_lost, [&] {
    return "penetration x0 - x = " + format_short(x0_ - s.p_wc[0]) + " m < 0: " + contact_ +
           " no longer touches the end-effector";
  });
  flag(!s.in_image, outside_, s.t, EventKind::target_outside_image, [&] {
    return "f = (" + format_short(s.f[0]) + ", " + format_short(s.f[1]) + ") px lies outside the image";
  });
}

void AssumptionMonitor::note(double t, EventKind kind, std::string detail) {
  r_.events.push_back({t, kind, std::move(detail)});
  if (r_.status == RunStatus::ok) r_.status = RunStatus::assumption_violated;
}

void AssumptionMonitor::fail(double t, EventKind kind, std::string detail) {
  r_.events.push_back({t, kind, std::move(detail)});
  r_.status = RunStatus::failed;
}

std::vector<double> segment_ends(const PlantParameters& plant, double duration) {
  std::vector<double> ends;
  plant.target.breakpoints(duration, ends);
  plant.disturbance.breakpoints(duration, ends);
  ends.push_back(duration);
  std::sort(ends.begin(), ends.end());
  ends.erase(std::unique(ends.begin(), ends.end()), ends.end());
  return ends;
}

}  // namespace visforce
