// The controller's gains and set points, and the initial state of the arm.
#include <cmath>
#include <string>

#include "io/scenario_sections.hpp"
#include "visforce/core/controller.hpp"

namespace visforce::scenario_io {

void read_controller(Section& top, ControllerParameters& c) {
  const std::size_t before = top.problems().size();
  Section s(top.get("controller"), "controller", top.problems(),
            {"desired_force", "desired_image", "K_xi", "K_p", "K_Fc", "target_velocity"});
  if (auto v = s.required_number("desired_force")) c.desired_force = *v;
  c.desired_image = s.number("desired_image", c.desired_image);
  const char* gains[] = {"K_xi", "K_p", "K_Fc"};
  Vec2* targets[] = {&c.K_xi, &c.K_p, &c.K_Fc};
  for (int i = 0; i < 3; ++i) {
    if (auto v = s.required_pair(gains[i])) {
      require_each(s, gains[i], *v, positive, "must be > 0");
      *targets[i] = vec(*v);
    }
  }
  if (auto t = s.choice("target_velocity", c.target_velocity)) c.target_velocity = *t;
  s.finish();
  // The controller's own checks of what this section holds. Its model is still the default one
  // here (the copy of the plant's is made later and checked with the plant's sections).
  library_check(s, before, [&] { PassivityController{c}; });
}

void read_initial(Section& top, Scenario& sc) {
  Section s(top.get("initial"), "initial", top.problems(), {"q", "dq"});
  if (auto v = s.required_pair("q")) {
    sc.q0 = vec(*v);
    const ArmParameters& a = sc.plant.arm;
    const double det = a.lengths[0] * a.lengths[1] * std::sin(sc.q0[1]);
    if (std::abs(det) < sc.simulation.singular_det) {
      s.problem("q", show_pair(*v),
                "J_p is singular there (|det J_p| = l1 l2 |sin q2| = " + format_shortest(std::abs(det)) + " m^2 < " +
                    format_shortest(sc.simulation.singular_det) +
                    "): Assumption 1 needs q2 away from 0 and pi, the arm must not start stretched or folded");
    }
  }
  if (auto v = s.pair("dq")) sc.dq0 = vec(*v);
  s.finish();
}

}  // namespace visforce::scenario_io
