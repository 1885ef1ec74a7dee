// The controller's gains and set points, its observer, and the initial state of the arm.
#include <cmath>
#include <optional>
#include <string>

#include "io/scenario_sections.hpp"
#include "visforce/core/controller.hpp"

namespace visforce::scenario_io {

namespace {

// controller.observer: used by target_velocity: estimated alone; each number finite and > 0;
// initial_acceleration_std only with the ca model, rate only without `sensing`: a key that would
// change nothing is refused, as a misspelt one is. `sampled` says whether the scenario has a
// `sensing` section, which is read after this one: the caller asks the tree.
void read_observer(Section& controller, ControllerParameters& c, bool target_velocity_read, bool sampled) {
  const YAML::Node node = controller.get("observer");
  Section s(node, "controller.observer", controller.problems(),
            {"model", "process_noise", "measurement_noise", "depth", "initial_velocity_std",
             "initial_acceleration_std", "rate"},
            false);
  // A misspelt target_velocity is its own problem: observer and image are judged only against one
  // that was read.
  // The section itself may stand with any loop (a sweep over target_velocity keeps one base): only
  // the estimated loop has an observer, and only its dump writes the section.
  if (target_velocity_read && c.target_velocity != TargetVelocity::estimated) {
    if (c.image == ImageSource::predicted) {
      controller.problem("image", "predicted",
                         "needs controller.target_velocity = estimated (the prediction is the observer's)");
    }
  }
  ObserverParameters& o = c.observer;
  const std::optional<MotionModel> model = s.choice("model", o.model);
  if (model) o.model = *model;
  // Section::number already refuses what is not a finite number.
  const auto positive_number = [&](const char* key) {
    const std::optional<double> v = s.number(key);
    if (v && !(*v > 0)) s.problem(key, format_shortest(*v), "must be > 0");
    return v;
  };
  if (const auto v = positive_number("process_noise")) o.process_noise = *v;
  if (const auto v = positive_number("measurement_noise")) o.measurement_noise = *v;
  if (const auto v = positive_number("depth")) o.depth = *v;
  if (const auto v = positive_number("initial_velocity_std")) o.initial_velocity_std = *v;
  if (const auto v = positive_number("initial_acceleration_std")) {
    o.initial_acceleration_std = *v;
    // Against the model given, or the default when none is: not against a misspelt one.
    if ((model || !s.has("model")) && o.model == MotionModel::cv) {
      s.problem("initial_acceleration_std", format_shortest(*v),
                "applies to model ca only (cv has no acceleration in its state)");
    }
  }
  if (const auto v = positive_number("rate")) {
    o.rate = *v;
    if (sampled) {
      s.problem("rate", format_shortest(*v),
                "applies only without sensing (with it the camera's rate is sensing.camera.rate)");
    }
  }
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
  const auto target_velocity = s.choice("target_velocity", c.target_velocity);
  if (target_velocity) c.target_velocity = *target_velocity;
  if (auto i = s.choice("image", c.image)) c.image = *i;
  read_observer(s, c, target_velocity.has_value(), top.has("sensing"));
  s.finish();
  // The controller's own checks of what this section holds. Its model is still the default one
  // here (the copy of the plant's is made later and checked with the plant's sections). It runs
  // only when the readers above found nothing, so it never repeats their messages (image:
  // predicted without estimated is one of both).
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
