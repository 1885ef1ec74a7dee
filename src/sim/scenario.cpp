#include "visforce/sim/scenario.hpp"

#include <stdexcept>
#include <string>
#include <vector>

#include "core/format.hpp"

namespace visforce {

void require_analytic_plant(const Scenario& sc, const char* what) {
  if (sc.plant_kind == SimulationPlant::analytic) return;
  throw std::invalid_argument(std::string("simulation.plant = ") + to_string(sc.plant_kind) + ": " + what +
                              " simulates the analytic plant, whose model Theorems 1 and 2 are about; use "
                              "simulation.plant = analytic (a MuJoCo run is compared with it by visforce run)");
}

void require_closed_form_arm(const Scenario& sc, const std::string& what) {
  if (!sc.urdf_arm) return;
  throw std::invalid_argument("arm.urdf = " + sc.urdf_arm->robot.urdf.string() + ": " + what +
                              " runs on the two-link arm of arm.lengths and arm.masses only, not yet on a URDF arm "
                              "(visforce run and validate take one; docs/planar-chain.md)");
}

Scenario estimated_certificate_run(const Scenario& base, std::vector<std::string>& not_covered) {
  Scenario sc = base;
  if (sc.sensing) not_covered.emplace_back("sensing: the certified run is the continuous loop");
  if (sc.controller.image == ImageSource::predicted) {
    not_covered.emplace_back("controller.image = predicted: the position error enters s; the certified run uses frame");
  }
  if (const auto& z = sc.controller.observer.depth; z && *z != sc.controller.camera.depth) {
    not_covered.emplace_back("controller.observer.depth = " + format_shortest(*z) + ": the certified run uses the true depth");
  }
  sc.sensing.reset();
  sc.controller.target_velocity = TargetVelocity::estimated;
  sc.controller.image = ImageSource::frame;
  sc.controller.observer.depth.reset();
  return sc;
}

ClosedLoop make_closed_loop(const Scenario& sc) {
  require_closed_form_arm(sc, "the closed-form loop");
  return ClosedLoop(Plant(sc.plant), PassivityController(sc.controller), sc.weights);
}

LoopState initial_state(const Scenario& sc) { return ClosedLoop::initial_state(sc.q0, sc.dq0); }

}  // namespace visforce
