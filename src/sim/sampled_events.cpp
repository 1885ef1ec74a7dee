#include "visforce/sim/sampled_events.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/format.hpp"

namespace visforce {
namespace {

// Appended piece by piece: GCC 12 warns (-Wrestrict, a false positive) on "(" + std::string.
std::string vector_text(const Eigen::Ref<const Eigen::VectorXd>& v) {
  std::string out = "(";
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (i > 0) out += ", ";
    out += format_short(v[i]);
  }
  out += ")";
  return out;
}

}  // namespace

void SampledEventWatch::watch(const TickTiming& k, const Eigen::Ref<const Eigen::VectorXd>& tau) {
  if (k.saturated && !saturated_) {
    saturated_ = true;
    monitor_.note(k.t, EventKind::torque_saturated,
                  "tau = " + vector_text(tau) + " N m exceeds the limit " + vector_text(limit_) +
                      " N m: clipped");
  }
  if (k.stale && !stale_) {
    monitor_.note(k.t, EventKind::camera_stale,
                  "the frame in use was captured at " + format_short(k.t - k.frame_age) + " s, " +
                      format_short(k.frame_age) + " s ago: more than 3 camera periods + the latency");
  }
  stale_ = k.stale;
}

bool SampledEventWatch::rates_bounded(double t, const Eigen::Ref<const Eigen::VectorXd>& dq) {
  double rate = 0;
  for (Eigen::Index i = 0; i < dq.size(); ++i) rate = std::max(rate, std::abs(dq[i]));
  if (!(rate > divergence_rate_)) return true;
  monitor_.fail(t, EventKind::diverged,
                "|dq| = " + format_short(rate) + " rad/s > sensing.divergence_rate = " +
                    format_short(divergence_rate_) + " rad/s: the sampled loop is unstable");
  return false;
}

bool SampledEventWatch::frame_found(std::uint64_t j, double t, const FrameCapture& capture) {
  if (capture.found || target_lost_) return true;
  target_lost_ = true;
  const std::string what = "frame " + std::to_string(j) + " (t_j = " + format_short(t) + " s): " +
                           (capture.touches_border ? "the target's blob touches the image border"
                                                   : "the detector found no target");
  if (j == 0) {
    monitor_.fail(t, EventKind::target_lost, what + "; the loop cannot start without a first frame");
    return false;
  }
  monitor_.note(t, EventKind::target_lost, what + "; the controller keeps its last frame");
  return true;
}

void SampledEventWatch::finish(std::vector<Event>& events, const std::optional<SensingReport>& sensing) {
  if (!sensing || sensing->frames_target_lost == 0) return;
  for (Event& e : events) {
    if (e.kind != EventKind::target_lost) continue;
    e.detail += " (" + std::to_string(sensing->frames_target_lost) + " frames lost to the detector in all)";
    return;
  }
}

}  // namespace visforce
