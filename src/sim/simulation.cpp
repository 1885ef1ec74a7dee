#include "visforce/sim/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>

#include "sim/integrate.hpp"
#include "visforce/sim/monitor.hpp"

namespace visforce {

std::size_t output_sample_count(const SimulationOptions& o) {
  check(o);
  // 1e-9 absorbs the rounding of duration · rate when it is meant to be a whole number.
  return static_cast<std::size_t>(std::floor(o.duration * o.output_rate + 1e-9)) + 1;
}

SimulationResult simulate(const ClosedLoop& loop, const LoopState& x0, const SimulationOptions& o) {
  check(o);
  SimulationResult r;
  auto rec = integrate::grid_recorder<LoopState, LoopSample>(
      o, r, AssumptionMonitor(o.singular_det, loop.plant().parameters().wall.rest_point[0], "the wall", r),
      [&loop](double t, const LoopState& x, LoopSample& s) { loop.evaluate(t, x, s); },
      [](const LoopSample& s) { return sample_finite(s); }, [](AssumptionMonitor& m, const LoopSample& s) { m.watch(s); });
  const std::uint64_t evaluations_before = loop.rhs_evaluations();
  integrate::run(loop, x0, o, segment_ends(loop.plant().parameters(), o.duration), rec, r);
  r.rhs_evaluations = loop.rhs_evaluations() - evaluations_before;
  return r;
}

}  // namespace visforce
