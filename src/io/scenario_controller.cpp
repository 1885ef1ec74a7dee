// The controller's gains and set points, and the initial state of the arm.
#include <cmath>
#include <string>

#include "io/scenario_sections.hpp"
#include "visforce/core/controller.hpp"

namespace visforce::scenario_io {

namespace {

// controller.observer: each number > 0; used by target_velocity: estimated alone.
void read_observer(Section& controller, ControllerParameters& c) {
  Section s(controller.get("observer"), "controller.observer", controller.problems(),
            {"model", "process_noise", "measurement_noise", "depth", "initial_velocity_std",
             "initial_acceleration_std", "rate"},
            false);
  // The section may stand with any loop (a sweep over target_velocity keeps one base); only the
  // estimated loop has an observer, and only its dump writes the section.
  const bool estimated = c.target_velocity == TargetVelocity::estimated;
  if (c.image == ImageSource::predicted && !estimated) {
    controller.problem("image", "predicted", "needs controller.target_velocity = estimated (the prediction is the observer's)");
  }
  ObserverParameters& o = c.observer;
  if (auto m = s.choice("model", o.model)) o.model = *m;
  const auto positive_number = [&](const char* key, double& target) {
    if (auto v = s.number(key)) {
      if (!(std::isfinite(*v) && *v > 0)) s.problem(key, format_shortest(*v), "must be > 0");
      target = *v;
    }
  };
  const auto positive_optional = [&](const char* key, std::optional<double>& target) {
    if (auto v = s.number(key)) {
      if (!(std::isfinite(*v) && *v > 0)) s.problem(key, format_shortest(*v), "must be > 0");
      target = *v;
    }
  };
  positive_number("process_noise", o.process_noise);
  positive_optional("measurement_noise", o.measurement_noise);
  positive_optional("depth", o.depth);
  positive_number("initial_velocity_std", o.initial_velocity_std);
  positive_number("initial_acceleration_std", o.initial_acceleration_std);
  positive_number("rate", o.rate);
  s.finish();
}

}  // namespace

void read_controller(Section& top, ControllerParameters& c) {
  const std::size_t before = top.problems().size();
  Section s(top.get("controller"), "controller", top.problems(),
            {"desired_force", "desired_image", "K_xi", "K_p", "K_Fc", "target_velocity", "image", "observer"});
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
  if (auto i = s.choice("image", c.image)) c.image = *i;
  read_observer(s, c);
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
