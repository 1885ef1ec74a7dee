#include "visforce/sim/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>

#include "sim/integrate.hpp"
#include "visforce/sim/monitor.hpp"

namespace visforce {
namespace {

using integrate::all_finite;

// Records the samples, watches the assumptions of the analysis, and owns the result.
class Recorder {
 public:
  Recorder(const ClosedLoop& loop, const SimulationOptions& o, SimulationResult& r)
      : loop_(loop), o_(o), r_(r), monitor_(o.singular_det, loop.plant().parameters().wall.rest_point[0], "the wall", r),
        n_(output_sample_count(o)) {
    r_.samples.reserve(n_);
  }

  const LoopState& last_recorded_state() const { return last_; }
  bool done() const { return k_ >= n_; }
  double next_time() const { return static_cast<double>(k_) / o_.output_rate; }

  // Records the sample at next_time() from the state there; false when it is not finite.
  bool record(const LoopState& x) {
    const double t = next_time();
    if (!all_finite(x)) return fail(t, EventKind::non_finite, "the state became non-finite");
    LoopSample s;
    loop_.evaluate(t, x, s);
    if (!sample_finite(s)) return fail(t, EventKind::non_finite, "a torque, error or storage value became non-finite");
    monitor_.watch(s);
    r_.samples.push_back(s);
    last_ = x;
    ++k_;
    return true;
  }

  bool fail(double t, EventKind kind, std::string detail) {
    monitor_.fail(t, kind, std::move(detail));
    return false;
  }

 private:
  const ClosedLoop& loop_;
  const SimulationOptions& o_;
  SimulationResult& r_;
  AssumptionMonitor monitor_;
  std::size_t n_;
  std::size_t k_ = 0;
  LoopState last_{};
};

}  // namespace

std::size_t output_sample_count(const SimulationOptions& o) {
  check(o);
  // 1e-9 absorbs the rounding of duration · rate when it is meant to be a whole number.
  return static_cast<std::size_t>(std::floor(o.duration * o.output_rate + 1e-9)) + 1;
}

SimulationResult simulate(const ClosedLoop& loop, const LoopState& x0, const SimulationOptions& o) {
  check(o);
  SimulationResult r;
  Recorder rec(loop, o, r);
  const std::uint64_t evaluations_before = loop.rhs_evaluations();
  integrate::run(loop, x0, o, segment_ends(loop.plant().parameters(), o.duration), rec, r);
  r.rhs_evaluations = loop.rhs_evaluations() - evaluations_before;
  return r;
}

}  // namespace visforce
