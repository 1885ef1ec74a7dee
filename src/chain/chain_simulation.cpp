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

// Records the samples and watches the assumptions, as simulate()'s recorder does for ClosedLoop.
class ChainRecorder {
 public:
  ChainRecorder(const ChainClosedLoop& loop, ChainLoopWorkspace& w, const SimulationOptions& o, ChainSimulationResult& r)
      : loop_(loop),
        w_(w),
        o_(o),
        r_(r),
        monitor_(o.singular_det, loop.plant().wall.rest_point[0], "the wall", r.events, r.status),
        n_(output_sample_count(o)) {
    r_.samples.reserve(n_);
  }

  const ChainState& last_recorded_state() const { return last_; }
  bool done() const { return k_ >= n_; }
  double next_time() const { return static_cast<double>(k_) / o_.output_rate; }

  bool record(const ChainState& x) {
    const double t = next_time();
    if (!integrate::all_finite(x)) return fail(t, EventKind::non_finite, "the state became non-finite");
    ChainSample s;
    loop_.evaluate(t, x, w_, s);
    if (!sample_finite(s)) return fail(t, EventKind::non_finite, "a torque, error or storage value became non-finite");
    monitor_.watch(t, s.manipulability, "sqrt det(J_y J_y^T)", s.in_contact, s.p_tool[0], s.in_image, s.f);
    r_.samples.push_back(std::move(s));
    last_ = x;
    ++k_;
    return true;
  }

  bool fail(double t, EventKind kind, std::string detail) {
    monitor_.fail(t, kind, std::move(detail));
    return false;
  }

 private:
  const ChainClosedLoop& loop_;
  ChainLoopWorkspace& w_;
  const SimulationOptions& o_;
  ChainSimulationResult& r_;
  AssumptionMonitor monitor_;
  std::size_t n_;
  std::size_t k_ = 0;
  ChainState last_;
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
  ChainRecorder rec(loop, w, o, r);
  const std::uint64_t evaluations_before = loop.rhs_evaluations();
  PlantParameters breaks;  // segment_ends() reads the target motion and the disturbance alone
  breaks.target = loop.plant().target;
  breaks.disturbance = loop.plant().disturbance;
  integrate::run(ChainSystem{loop, w}, x0, o, segment_ends(breaks, o.duration), rec, r);
  r.rhs_evaluations = loop.rhs_evaluations() - evaluations_before;
  return r;
}

}  // namespace visforce
