#include "visforce/sim/scenario.hpp"

namespace visforce {

ClosedLoop make_closed_loop(const Scenario& sc) {
  return ClosedLoop(Plant(sc.plant), PassivityController(sc.controller), sc.weights);
}

LoopState initial_state(const Scenario& sc) { return ClosedLoop::initial_state(sc.q0, sc.dq0); }

}  // namespace visforce
