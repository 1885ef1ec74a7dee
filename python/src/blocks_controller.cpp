// visforce.PassivityController: the library's controller, (19) with the inputs (26), from a
// scenario or from explicit models and gains; update() is the call a user's loop makes each tick.
#include <chrono>
#include <optional>
#include <string>

#include <pybind11/stl.h>

#include "blocks_args.hpp"
#include "visforce/core/controller.hpp"
#include "visforce/core/visual_force_error.hpp"

namespace visforce::python {
namespace {

const char* const kEstimatedRefused =
    "target_velocity = 'estimated' needs the target observer, which runs on the camera's frames and is not part "
    "of PassivityController; use 'known' (the scenario's target motion) or 'unknown' (ṗ_wo = 0), and pass an "
    "estimate of your own to update(..., dp_wo=...)";

TargetVelocity parse_target_velocity(const std::string& name) {
  const auto v = parse_enum<TargetVelocity>(name);
  if (!v) throw py::value_error("target_velocity = '" + name + "': must be known | unknown");
  if (*v == TargetVelocity::estimated) throw py::value_error(kEstimatedRefused);
  return *v;
}

PassivityController from_scenario(const Scenario& sc, const std::optional<Vec2Arg<"K_xi">>& K_xi,
                                  const std::optional<Vec2Arg<"K_p">>& K_p, const std::optional<Vec2Arg<"K_Fc">>& K_Fc,
                                  const std::optional<RealArg<"desired_force">>& desired_force,
                                  const std::optional<RealArg<"desired_image">>& desired_image,
                                  const std::optional<std::string>& target_velocity) {
  ControllerParameters p = sc.controller;
  if (K_xi) p.K_xi = K_xi->v;
  if (K_p) p.K_p = K_p->v;
  if (K_Fc) p.K_Fc = K_Fc->v;
  if (desired_force) p.desired_force = desired_force->v;
  if (desired_image) p.desired_image = desired_image->v;
  if (target_velocity) {
    p.target_velocity = parse_target_velocity(*target_velocity);
  } else if (p.target_velocity == TargetVelocity::estimated) {
    throw py::value_error("the scenario's controller." + std::string(kEstimatedRefused));
  }
  p.image = ImageSource::frame;  // `predicted` is the observer's
  return PassivityController(p);
}

PassivityController explicit_controller(const TwoLinkArm& arm, const Camera& camera, double k_ex, double desired_force,
                                        double desired_image, const Vec2& K_xi, const Vec2& K_p, const Vec2& K_Fc) {
  ControllerParameters p;
  p.arm = arm.parameters();
  p.camera = camera.parameters();
  p.k_ex = k_ex;
  p.desired_force = desired_force;
  p.desired_image = desired_image;
  p.K_xi = K_xi;
  p.K_p = K_p;
  p.K_Fc = K_Fc;
  p.target_velocity = TargetVelocity::unknown;  // no target motion is given
  return PassivityController(p);
}

// One update; with dp_wo, that ṗ_wo in ṡ (18) in place of the controller's own (the scenario's
// motion at t, or zero): the library's update with a target estimate, whose velocity is all it
// uses when the image is the frame's.
void evaluate(const PassivityController& c, const Measurement& m, const std::optional<Vec2Arg<"dp_wo">>& dp_wo,
              ControllerOutput& out) {
  if (!dp_wo) {
    c.update(m, out);
    return;
  }
  const ControllerParameters& p = c.parameters();
  const Vec2 s = visual_force_error(m.F, p.desired_force, m.q[0] + m.q[1], m.f, p.desired_image);
  TargetEstimate estimate;
  estimate.velocity = dp_wo->v;
  c.update_estimated(m, TwoLinkArm::trig(m.q), s, estimate, out);
}

py::dict parameters_of(const PassivityController& c) {
  const ControllerParameters& p = c.parameters();
  py::dict d;
  auto pair = [](const Vec2& v) {
    py::list l;
    l.append(v[0]);
    l.append(v[1]);
    return l;
  };
  d["k_ex"] = p.k_ex;
  d["camera_scale"] = c.camera_scale();
  d["desired_force"] = p.desired_force;
  d["desired_image"] = p.desired_image;
  d["K_xi"] = pair(p.K_xi);
  d["K_p"] = pair(p.K_p);
  d["K_Fc"] = pair(p.K_Fc);
  d["target_velocity"] = to_string(p.target_velocity);
  return d;
}

}  // namespace

void bind_controller(py::module_& m) {
  py::class_<PassivityController>(m, "PassivityController", R"doc(
The paper's passivity-based visual force feedback controller: the control law (19) with the inputs
(26), the library's own code, for a loop of one's own (a simulator, a robot, a notebook).

    ctrl = visforce.PassivityController(sc)                  # a scenario's controller and gains
    ctrl = visforce.PassivityController(sc, K_p=(5, 2.5))    # ... with some overridden
    ctrl = visforce.PassivityController(arm=visforce.TwoLinkArm(), k_ex=200.0, desired_force=18.0)
    tau = ctrl.update(q, dq, force=F, image=f, t=t)          # each tick: torques [N m], shape (2,)

One update computes, from what Remark 1 calls measurable (q, q̇, the contact force F, the image f):

    s    = [F_x − F_dx; c_y − c_dy]                        (13), c = R(θ) f (7)
    ṡ    = [−k_ex ẋ_wc; (λ/z_wo)(ẏ_wo − ẏ_wc)]              (18), ṗ_wc = J_p q̇
    u_d  = K_p J_pᵀ K_Fc s,   u̇_d its time derivative       (26)
    ξ    = q̇ − u_d,           u_ξ = −K_ξ ξ                  (20), (26)
    τ    = u_ξ + J_pᵀ K_Fc s + M u̇_d + C u_d + g − J_pᵀ F   (19)

with M, C, g, J_p of the controller's own arm model (`arm`: its mass_matrix, coriolis, gravity and
jacobian), which may differ from the plant's.

The target's velocity ṗ_wo in ṡ: target_velocity 'known' takes the scenario's target motion at t
(the loop the paper analyses), 'unknown' takes ṗ_wo = 0 (the law implementable with Remark 1's
measurements alone). 'estimated', the scenario loop's target observer, is refused with ValueError:
the observer runs on the camera's frames, which only the caller has; pass your own estimate as
update(..., dp_wo=...) instead. For the same reason the image in s is always the frame's
(controller.image: predicted is the observer's). A scenario with a `sensing` section gives the
continuous law with its gains, not its sampled controller.

Vector arguments are Vector2: a numpy array of shape (2,) of a real dtype (float64 is read in place),
or a list/tuple of 2 numbers; TypeError for another dtype, ValueError for another shape or a
non-finite value. A gain that is not positive and finite raises ValueError naming it. Immutable.
)doc")
      .def(py::init([](ScenarioArg<"scenario"> sc, std::optional<Vec2Arg<"K_xi">> K_xi,
                       std::optional<Vec2Arg<"K_p">> K_p, std::optional<Vec2Arg<"K_Fc">> K_Fc, std::optional<RealArg<"desired_force">> desired_force,
                       std::optional<RealArg<"desired_image">> desired_image,
                       std::optional<std::string> target_velocity) {
             return from_scenario(sc.v, K_xi, K_p, K_Fc, desired_force, desired_image, target_velocity);
           }),
           py::arg("scenario"), py::kw_only(), py::arg("K_xi") = py::none(), py::arg("K_p") = py::none(),
           py::arg("K_Fc") = py::none(), py::arg("desired_force") = py::none(), py::arg("desired_image") = py::none(),
           py::arg("target_velocity") = py::none(),
           R"doc(The controller of `scenario` (a Scenario or a scenario file's path): its model of the arm, k_ex, λ and
z_wo, its gains and its target motion, each keyword given (not None) overriding the scenario's:
K_xi (diagonal of K_ξ), K_p (diagonal of K_p), K_Fc ((k_F, k_c) of K_Fc), desired_force F_dx [N],
desired_image c_dy [px], target_velocity 'known' or 'unknown'.)doc")
      .def(py::init([](const TwoLinkArm& arm, const Camera& camera, RealArg<"k_ex"> k_ex,
                       RealArg<"desired_force"> desired_force, RealArg<"desired_image"> desired_image,
                       Vec2Arg<"K_xi"> K_xi, Vec2Arg<"K_p"> K_p, Vec2Arg<"K_Fc"> K_Fc) {
             return explicit_controller(arm, camera, k_ex.v, desired_force.v, desired_image.v, K_xi.v, K_p.v, K_Fc.v);
           }),
           py::kw_only(), py::arg_v("arm", TwoLinkArm(ArmParameters{}), "TwoLinkArm()"),
           py::arg_v("camera", Camera(CameraParameters{}), "Camera()"), py::arg("k_ex") = RealArg<"k_ex">{200.0},
           py::arg("desired_force") = RealArg<"desired_force">{18.0},
           py::arg("desired_image") = RealArg<"desired_image">{0.0}, py::arg("K_xi") = Vec2Arg<"K_xi">{Vec2(0.1, 0.1)},
           py::arg("K_p") = Vec2Arg<"K_p">{Vec2(1.0, 0.1)}, py::arg("K_Fc") = Vec2Arg<"K_Fc">{Vec2(10.0, 0.1)},
           R"doc(A controller from explicit models and gains (keywords only; the defaults are the paper's Sec. IV-A):
its model of the arm, of the camera (λ, z_wo) and of the wall's stiffness k_ex [N/m], the desired
force F_dx [N] and image c_dy [px], and the gains K_xi, K_p, K_Fc. No target motion is given, so
target_velocity is 'unknown': ṗ_wo = 0 unless update(..., dp_wo=...) passes one.)doc")
      .def(
          "update",
          [](const PassivityController& c, Vec2Arg<"q"> q, Vec2Arg<"dq"> dq, Vec2Arg<"force"> force,
             Vec2Arg<"image"> image, RealArg<"t"> t, std::optional<Vec2Arg<"dp_wo">> dp_wo) {
            const Measurement m{t.v, q.v, dq.v, force.v, image.v};
            if (!dp_wo) return to_array(c.update(m));
            ControllerOutput out;
            evaluate(c, m, dp_wo, out);
            return to_array(out.tau);
          },
          py::arg("q"), py::arg("dq"), py::arg("force"), py::arg("image"), py::arg("t"),
          py::arg("dp_wo") = py::none(),
          R"doc(The joint torques τ of (19) [N m], shape (2,), from one measurement (the fields of the C++
Measurement, F and f there):

q: joint angles [rad]; dq: joint rates q̇ [rad/s];
force: the wall's contact force F on the end-effector (8) [N];
image: the target's image f (4) [px];
t: time [s], which matters only for target_velocity 'known' (ṗ_wo(t) of the scenario's motion);
dp_wo: when given, the target's velocity ṗ_wo [m/s] that ṡ (18) uses in place of the controller's
own (only its y enters).

Calls the library's PassivityController::update; output() returns every intermediate. The old
keywords F and f raise TypeError naming force and image.)doc")
      .def(
          "output",
          [](const PassivityController& c, Vec2Arg<"q"> q, Vec2Arg<"dq"> dq, Vec2Arg<"force"> force,
             Vec2Arg<"image"> image, RealArg<"t"> t, std::optional<Vec2Arg<"dp_wo">> dp_wo) {
            ControllerOutput out;
            evaluate(c, Measurement{t.v, q.v, dq.v, force.v, image.v}, dp_wo, out);
            py::dict d;
            d["tau"] = to_array(out.tau);
            d["s"] = to_array(out.s);
            d["ds"] = to_array(out.ds);
            d["xi"] = to_array(out.xi);
            d["u_xi"] = to_array(out.u_xi);
            d["u_d"] = to_array(out.u_d);
            d["du_d"] = to_array(out.du_d);
            return d;
          },
          py::arg("q"), py::arg("dq"), py::arg("force"), py::arg("image"), py::arg("t"),
          py::arg("dp_wo") = py::none(),
          R"doc(The update of update() (same arguments and units) with everything it computes: the fields of the
C++ ControllerOutput as a dict of shape-(2,) float64 arrays: tau (19) [N m], s (13) [N, px],
ds (the controller's ṡ (18)) [N/s, px/s], xi (20) [rad/s], u_xi (26) [N m], u_d (26) [rad/s],
du_d (u̇_d) [rad/s²].)doc")
      .def_property_readonly(
          "arm", [](const PassivityController& c) { return c.arm(); },
          "The controller's own model of the arm (a TwoLinkArm, a copy): M, C, g and J_p of (19) are its "
          "mass_matrix, coriolis, gravity and jacobian.")
      .def_property_readonly("camera_scale", &PassivityController::camera_scale,
                             "λ / z_wo [px/m] of the controller's camera model, the gain of c_y in ṡ (18).")
      .def_property_readonly(
          "target_velocity",
          [](const PassivityController& c) { return std::string(to_string(c.parameters().target_velocity)); },
          "'known' (the scenario's target motion in ṡ) or 'unknown' (ṗ_wo = 0).")
      .def_property_readonly("parameters", &parameters_of,
                             "{'k_ex', 'camera_scale', 'desired_force', 'desired_image', 'K_xi', 'K_p', 'K_Fc', "
                             "'target_velocity'}; the arm model is `arm`.")
      .def(
          "_time_update",
          [](const PassivityController& c, Vec2Arg<"q"> q, Vec2Arg<"dq"> dq, Vec2Arg<"force"> force,
             Vec2Arg<"image"> image, RealArg<"t"> t, std::size_t n) {
            // The C++ update alone, for bench/python/bench_update.py: mean ns per call over n calls.
            Measurement meas{t.v, q.v, dq.v, force.v, image.v};
            double sink = 0;
            const auto start = std::chrono::steady_clock::now();
            for (std::size_t i = 0; i < n; ++i) {
              meas.t = t.v + 1e-9 * static_cast<double>(i);  // a new measurement each call
              sink += c.update(meas)[0];
            }
            const auto end = std::chrono::steady_clock::now();
            volatile double keep = sink;
            (void)keep;
            return std::chrono::duration<double, std::nano>(end - start).count() / static_cast<double>(n ? n : 1);
          },
          py::arg("q"), py::arg("dq"), py::arg("force"), py::arg("image"), py::arg("t"), py::arg("n"),
          "Mean nanoseconds of one C++ update over n calls in C++ (for the benchmark).")
      .def("__repr__", [](const PassivityController& c) {
        const ControllerParameters& p = c.parameters();
        auto v = [](const Vec2& x) {
          return "(" + py::repr(py::float_(x[0])).cast<std::string>() + ", " +
                 py::repr(py::float_(x[1])).cast<std::string>() + ")";
        };
        return "<visforce.PassivityController K_xi=" + v(p.K_xi) + " K_p=" + v(p.K_p) + " K_Fc=" + v(p.K_Fc) +
               " F_dx=" + py::repr(py::float_(p.desired_force)).cast<std::string>() +
               " target_velocity=" + to_string(p.target_velocity) + ">";
      });

  m.def(
      "_noop", [](py::handle, py::handle, py::handle, py::handle, py::handle) {}, py::arg("q"), py::arg("dq"),
      py::arg("force"), py::arg("image"), py::arg("t"),
      "Does nothing: the floor of a pybind11 call with update()'s five arguments (for the benchmark).");
}

}  // namespace visforce::python
