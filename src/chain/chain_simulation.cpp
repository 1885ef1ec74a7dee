#include "visforce/chain/chain_simulation.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "sim/integrate.hpp"
#include "visforce/sim/monitor.hpp"

namespace visforce {
namespace {

// What the integrators call: the loop with its workspace (one per run).
struct ChainSystem {
  const ChainClosedLoop& loop;
  ChainLoopWorkspace& workspace;
  void operator()(const ChainState& x, ChainState& dxdt, double t) const noexcept { loop.rhs(x, dxdt, t, workspace); }
};

}  // namespace

void check_initial_state(const ChainClosedLoop& loop, const ChainState& x0) {
  const std::size_t size = static_cast<std::size_t>(2 * loop.dof() + 3);
  if (x0.size() != size) {
    throw std::invalid_argument("the initial state has " + std::to_string(x0.size()) + " entries: the loop's has " +
                                std::to_string(size) + " (q, dq and the three integrals)");
  }
}

bool sample_finite(const ChainSample& s) {
  return s.q.allFinite() && s.dq.allFinite() && s.ddq.allFinite() && s.tau.allFinite() && s.s.allFinite() &&
         s.xi.allFinite() && std::isfinite(s.V) && std::isfinite(s.uv) && std::isfinite(s.z_norm);
}

ChainSimulationResult simulate(const ChainClosedLoop& loop, const ChainState& x0, const SimulationOptions& o) {
  check(o);
  check_initial_state(loop, x0);
  ChainSimulationResult r;
  ChainLoopWorkspace w = loop.make_workspace();
  auto rec = integrate::grid_recorder<ChainState, ChainSample>(
      o, r, AssumptionMonitor(o.singular_det, loop.plant().wall.rest_point[0], "the wall", r.events, r.status),
      [&](double t, const ChainState& x, ChainSample& s) { loop.evaluate(t, x, w, s); },
      [](const ChainSample& s) { return sample_finite(s); },
      [](AssumptionMonitor& m, const ChainSample& s) {
        m.watch(s.t, s.manipulability, "sqrt det(J_y J_y^T)", s.in_contact, s.p_tool[0], s.in_image, s.f);
      });
  const std::uint64_t evaluations_before = loop.rhs_evaluations();
  PlantParameters breaks;  // segment_ends() reads the target motion and the disturbance alone
  breaks.target = loop.plant().target;
  breaks.disturbance = loop.plant().disturbance;
  integrate::run(ChainSystem{loop, w}, x0, o, segment_ends(breaks, o.duration), rec, r);
  r.rhs_evaluations = loop.rhs_evaluations() - evaluations_before;
  return r;
}

}  // namespace visforce
