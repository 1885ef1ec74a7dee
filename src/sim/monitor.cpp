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
  watch(s.t, std::abs(s.det_J), "|det J_p|", s.in_contact, s.p_wc[0], s.in_image, s.f);
}

void AssumptionMonitor::watch(double t, double singular, const char* measure, bool in_contact, double x, bool in_image,
                              const Vec2& f) {
  flag(singular < singular_det_, singular_, t, EventKind::jacobian_near_singular, [&] {
    return std::string(measure) + " = " + format_short(singular) + " m^2 < " + format_short(singular_det_) +
           " (Assumption 1)";
  });
  flag(!in_contact, lost_contact_, t, EventKind::contact_lost, [&] {
    return std::string("penetration ") + penetration_ + " = " + format_short(x0_ - x) + " m < 0: " + contact_ +
           " no longer touches the end-effector";
  });
  flag(!in_image, outside_, t, EventKind::target_outside_image, [&] {
    return "f = (" + format_short(f[0]) + ", " + format_short(f[1]) + ") px lies outside the image";
  });
}

void AssumptionMonitor::note(double t, EventKind kind, std::string detail) {
  events_.push_back({t, kind, std::move(detail)});
  if (status_ == RunStatus::ok) status_ = RunStatus::assumption_violated;
}

void AssumptionMonitor::fail(double t, EventKind kind, std::string detail) {
  events_.push_back({t, kind, std::move(detail)});
  status_ = RunStatus::failed;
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
