#include "visforce/sim/sampled_events.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/format.hpp"

namespace visforce {
namespace {

// Appended piece by piece: GCC 12 warns (-Wrestrict, a false positive) on "(" + std::string.
std::string pair_text(const Vec2& v) {
  std::string out = "(";
  out += format_short(v[0]);
  out += ", ";
  out += format_short(v[1]);
  out += ")";
  return out;
}

}  // namespace

void SampledEventWatch::watch(const TickResult& k) {
  if (k.saturated && !saturated_) {
    saturated_ = true;
    monitor_.note(k.t, EventKind::torque_saturated,
                  "tau = " + pair_text(k.controller.tau) + " N m exceeds the limit " + pair_text(limit_) +
                      " N m: clipped");
  }
  if (k.stale && !stale_) {
    monitor_.note(k.t, EventKind::camera_stale,
                  "the frame in use was captured at " + format_short(k.t - k.frame_age) + " s, " +
                      format_short(k.frame_age) + " s ago: more than 3 camera periods + the latency");
  }
  stale_ = k.stale;
}

bool SampledEventWatch::rates_bounded(double t, const Vec2& dq) {
  const double rate = std::max(std::abs(dq[0]), std::abs(dq[1]));
  if (!(rate > divergence_rate_)) return true;
  monitor_.fail(t, EventKind::diverged,
                "|dq| = " + format_short(rate) + " rad/s > sensing.divergence_rate = " +
                    format_short(divergence_rate_) + " rad/s: the sampled loop is unstable");
  return false;
}

}  // namespace visforce
