// The controller's gains and set points, its observer, and the initial state of the arm.
#include <cmath>
#include <optional>
#include <string>

#include "io/scenario_sections.hpp"
#include "visforce/core/controller.hpp"

namespace visforce::scenario_io {

void read_observer(Section& controller, ObserverLoop c, bool target_velocity_read, bool sampled, bool spatial) {
  const YAML::Node node = controller.get("observer");
  Section s(node, "controller.observer", controller.problems(),
            {{"model", kNoUnit, "cv: constant velocity, ca: constant acceleration, per axis"},
             {"process_noise", "m^2/s^3 (cv), m^2/s^5 (ca)", "q: the white acceleration (cv) or jerk (ca)"},
             {"measurement_noise", "m", "sigma_m: the standard deviation of a frame's position"},
             {"depth", "m", "z_hat_wo: the controller's belief of the depth"},
             {"initial_velocity_std", "m/s", "the prior's velocity standard deviation"},
             {"initial_acceleration_std", "m/s^2", "the prior's acceleration standard deviation (ca)"},
             {"rate", "Hz", "the continuous loop's frames (without sensing)"}},
            false);
  // A misspelt target_velocity is its own problem: observer and image are judged only against one
  // that was read.
  // The section itself may stand with any loop (a sweep over target_velocity keeps one base): only
  // the estimated loop has an observer, and only its dump writes the section.
  // The rule of one value: "controller.image = " and it is the message.
  const std::string needs_estimated = controller.rule(
      "image", "predicted: needs controller.target_velocity = estimated (the prediction is the observer's)");
  if (target_velocity_read && c.target_velocity != TargetVelocity::estimated) {
    if (c.image == ImageSource::predicted) {
      controller.problems().push_back(controller.key_path("image") + " = " + needs_estimated);
    }
  }
  ObserverParameters& o = c.observer;
  // In three dimensions the plane is known and the observer takes the sampled loop's frames: depth and
  // rate would change nothing. Their rules are recorded only there (the schema is the planar format's).
  if (spatial) {
    const std::string known_plane = s.rule("depth", "not in three dimensions: the target plane is known (task.target_plane)");
    const std::string frames = s.rule("rate", "not in three dimensions: the observer takes the camera's frames (sensing.camera.rate)");
    if (s.has("depth")) s.problem("depth", show(s.get("depth")), known_plane);
    if (s.has("rate")) s.problem("rate", show(s.get("rate")), frames);
  }
  const std::optional<MotionModel> model = s.choice("model", o.model);
  if (model) o.model = *model;
  // Section::number already refuses what is not a finite number.
  const auto positive_number = [&](const char* key, Default d) { return s.number(key, d, {kPositive}); };
  if (const auto v = positive_number("process_noise", Default::text("1e-3 with model cv, 1e-2 with ca"))) {
    o.process_noise = *v;
  }
  if (const auto v = positive_number("measurement_noise",
                                     Default::text("the camera's: sqrt(noise^2 + quantization^2/12 + (0.1 px)^2) "
                                                   "z_hat_wo / lambda"))) {
    o.measurement_noise = *v;
  }
  if (const auto v = positive_number("depth", Default::text("camera.depth")); v && !spatial) o.depth = *v;
  if (const auto v = positive_number("initial_velocity_std", o.initial_velocity_std)) o.initial_velocity_std = *v;
  const std::string ca_only =
      s.rule("initial_acceleration_std", "applies to model ca only (cv has no acceleration in its state)");
  if (const auto v = positive_number("initial_acceleration_std", o.initial_acceleration_std)) {
    o.initial_acceleration_std = *v;
    // Against the model given, or the default when none is: not against a misspelt one.
    if ((model || !s.has("model")) && o.model == MotionModel::cv) {
      s.problem("initial_acceleration_std", format_shortest(*v), ca_only);
    }
  }
  const std::string without_sensing =
      s.rule("rate", "applies only without sensing (with it the camera's rate is sensing.camera.rate)");
  if (const auto v = positive_number("rate", o.rate); v && !spatial) {
    o.rate = *v;
    if (sampled) s.problem("rate", format_shortest(*v), without_sensing);
  }
  s.finish();
}

void read_controller(Section& top, ControllerParameters& c, UrdfArm* urdf) {
  const std::size_t before = top.problems().size();
  Section s(top.get("controller"), "controller", top.problems(),
            {{"desired_force", "N", "F_dx: the desired normal force on the wall"},
             {"desired_image", "px", "c_dy: the desired image coordinate of the target"},
             {"K_xi", kNoUnit, "the diagonal of K_xi (19)"},
             {"K_p", kNoUnit, "the diagonal of K_p (19)"},
             {"K_Fc", kNoUnit, "k_F, k_c: the force and image gains of s"},
             {"target_velocity", kNoUnit,
              "the target's velocity the controller feeds forward: known (21), unknown (zero), estimated "
              "(the observer's)"},
             {"image", kNoUnit, "the c_y of s: frame, the camera's; predicted, the observer's"},
             {"observer", kNoUnit, "the target observer of target_velocity: estimated"}});
  if (auto v = s.required_number("desired_force")) c.desired_force = *v;
  c.desired_image = s.number("desired_image", c.desired_image);
  const char* gains[] = {"K_xi", "K_p", "K_Fc"};
  Vec2* targets[] = {&c.K_xi, &c.K_p, &c.K_Fc};
  for (int i = 0; i < 3; ++i) {
    // A URDF arm's joint gains have one entry per joint; K_Fc is the task's, two.
    if (urdf && i < 2) {
      if (auto v = joint_list(s, gains[i], *urdf, true, {kPositive})) (i == 0 ? urdf->K_xi : urdf->K_p) = *v;
    } else if (auto v = s.required_pair(gains[i], {kPositive})) {
      *targets[i] = vec(*v);
    }
  }
  const auto target_velocity = s.choice("target_velocity", c.target_velocity);
  if (target_velocity) c.target_velocity = *target_velocity;
  if (auto i = s.choice("image", c.image)) c.image = *i;
  read_observer(s, {c.target_velocity, c.image, c.observer}, target_velocity.has_value(), top.has("sensing"), false);
  s.finish();
  // The controller's own checks of what this section holds. Its model is still the default one
  // here (the copy of the plant's is made later and checked with the plant's sections). It runs
  // only when the readers above found nothing, so it never repeats their messages (image:
  // predicted without estimated is one of both).
  library_check(s, before, [&] { PassivityController{c}; });
}

void read_initial(Section& top, Scenario& sc) {
  Section s(top.get("initial"), "initial", top.problems(),
            {{"q", "rad", "q(0): the joint angles at t = 0, where |det J_p| = l1 l2 |sin q2| >= analysis.singular_det"}, {"dq", "rad/s", "the joint rates at t = 0"}});
  // The message gives |det J_p| and the bound it broke before this text.
  const std::string nonsingular =
      s.rule("q", "Assumption 1 needs q2 away from 0 and pi, the arm must not start stretched or folded");
  if (sc.urdf_arm) {
    read_urdf_initial(s, sc);
  } else {
    if (auto v = s.required_pair("q")) {
      sc.q0 = vec(*v);
      const ArmParameters& a = sc.plant.arm;
      const double det = a.lengths[0] * a.lengths[1] * std::sin(sc.q0[1]);
      if (std::abs(det) < sc.simulation.singular_det) {
        s.problem("q", show_pair(*v),
                  "J_p is singular there (|det J_p| = l1 l2 |sin q2| = " + format_shortest(std::abs(det)) + " m^2 < " +
                      format_shortest(sc.simulation.singular_det) + "): " + nonsingular);
      }
    }
    if (auto v = s.pair("dq", sc.dq0)) sc.dq0 = vec(*v);
  }
  s.finish();
}

}  // namespace visforce::scenario_io
