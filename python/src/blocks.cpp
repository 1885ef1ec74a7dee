// The building blocks of a loop of one's own: TwoLinkArm, Camera and Wall (this file) and
// PassivityController (blocks_controller.cpp), each the library's class itself. Vector arguments
// go through blocks_args.hpp's converter; every result is a new float64 numpy array.
#include <pybind11/stl.h>

#include "blocks_args.hpp"
#include "visforce/core/arm.hpp"
#include "visforce/core/camera.hpp"
#include "visforce/core/wall.hpp"

namespace visforce::python {
namespace {

std::array<double, 2> pair(const Vec2& v) { return {v[0], v[1]}; }
py::list list_of(const std::array<double, 2>& a) {
  py::list l;
  l.append(a[0]);
  l.append(a[1]);
  return l;
}
py::list list_of(const Vec2& v) { return list_of(pair(v)); }
std::string number(double x) { return py::repr(py::float_(x)).cast<std::string>(); }
std::string pair_text(const std::array<double, 2>& a) { return "(" + number(a[0]) + ", " + number(a[1]) + ")"; }

void bind_arm(py::module_& m) {
  py::class_<TwoLinkArm>(m, "TwoLinkArm", R"doc(
The two-link planar arm of the paper: its dynamics (1), (3) and its Jacobian (5).

    arm = visforce.TwoLinkArm(lengths=(0.3, 0.3), masses=(1.0, 1.0))
    arm.mass_matrix(q), arm.coriolis(q, dq), arm.gravity(q), arm.jacobian(q)
    arm.forward_dynamics(q, dq, tau_total)

q1 is measured from X_w, q2 relative to link 1, θ = q1 + q2; the end-effector (where the camera sits
and the wall is touched) is at the tip of link 2. Gravity, when not 0, acts along −Y_w.

Every vector argument (q, dq, tau_total) is a Vector2: a numpy array of shape (2,) of a real dtype
or a list/tuple of 2 numbers (TypeError for another dtype, ValueError for another shape or a NaN).
Every result is a new float64 numpy array. The object is immutable.
)doc")
      .def(py::init([](Vec2Arg<"lengths"> lengths, Vec2Arg<"masses"> masses, Vec2Arg<"com"> com,
                       Vec2Arg<"inertia"> inertia, RealArg<"gravity"> gravity) {
             return TwoLinkArm(ArmParameters{pair(lengths.v), pair(masses.v), pair(com.v), pair(inertia.v), gravity.v});
           }),
           py::kw_only(), py::arg("lengths") = Vec2Arg<"lengths">{Vec2(0.3, 0.3)},
           py::arg("masses") = Vec2Arg<"masses">{Vec2(1.0, 1.0)}, py::arg("com") = Vec2Arg<"com">{Vec2(0.15, 0.15)},
           py::arg("inertia") = Vec2Arg<"inertia">{Vec2(0.0075, 0.0075)}, py::arg("gravity") = RealArg<"gravity">{0.0},
           R"doc(An arm with link lengths l_i [m], masses m_i [kg], centre-of-mass distances lc_i from joint i [m],
inertias I_i about the centre of mass [kg m²] and gravity [m/s²] (0: a horizontal plane).
The defaults are the paper's arm (scenario keys arm.*). ValueError naming the parameter when a
length, mass or inertia is not positive, or a centre of mass lies outside [0, l_i].)doc")
      .def_static(
          "from_scenario", [](ScenarioArg<"scenario"> sc) { return TwoLinkArm(sc.v.plant.arm); }, py::arg("scenario"),
          "The plant's arm of `scenario` (a Scenario or a scenario file's path). The controller's own model of the "
          "arm is PassivityController.arm.")
      .def_property_readonly(
          "parameters",
          [](const TwoLinkArm& a) {
            const ArmParameters& p = a.parameters();
            py::dict d;
            d["lengths"] = list_of(p.lengths);
            d["masses"] = list_of(p.masses);
            d["com"] = list_of(p.com);
            d["inertia"] = list_of(p.inertia);
            d["gravity"] = p.gravity;
            return d;
          },
          "{'lengths', 'masses', 'com', 'inertia', 'gravity'}, as the scenario's arm.* keys.")
      .def(
          "mass_matrix", [](const TwoLinkArm& a, Vec2Arg<"q"> q) { return to_array(a.mass_matrix(q.v)); }, py::arg("q"),
          "Inertia matrix M(q) of (1) [kg m²], shape (2, 2); symmetric positive definite (Property 1).")
      .def(
          "coriolis", [](const TwoLinkArm& a, Vec2Arg<"q"> q, Vec2Arg<"dq"> dq) { return to_array(a.coriolis(q.v, dq.v)); },
          py::arg("q"), py::arg("dq"),
          "Coriolis and centrifugal matrix C(q, q̇) of (1) in the Christoffel form [kg m²/s], shape (2, 2): "
          "Ṁ − 2C is skew-symmetric (Property 2).")
      .def(
          "gravity", [](const TwoLinkArm& a, Vec2Arg<"q"> q) { return to_array(a.gravity(q.v)); }, py::arg("q"),
          "Gravity vector g(q) of (1) [N m], shape (2,).")
      .def(
          "jacobian", [](const TwoLinkArm& a, Vec2Arg<"q"> q) { return to_array(a.jacobian(q.v)); }, py::arg("q"),
          "Manipulator Jacobian J_p(q) = ∂p_wc/∂q [m/rad], shape (2, 2): ṗ_wc = J_p q̇ (5), and J_pᵀ F is the "
          "joint torque of a force F on the end-effector (2).")
      .def(
          "jacobian_derivative",
          [](const TwoLinkArm& a, Vec2Arg<"q"> q, Vec2Arg<"dq"> dq) {
            return to_array(a.jacobian_derivative(q.v, dq.v));
          },
          py::arg("q"), py::arg("dq"), "The time derivative J̇_p(q, q̇) of J_p along q̇ [m/(rad s)], shape (2, 2).")
      .def(
          "end_effector", [](const TwoLinkArm& a, Vec2Arg<"q"> q) { return to_array(a.end_effector(q.v)); },
          py::arg("q"), "End-effector position p_wc(q) in Σ_w [m], shape (2,): the forward kinematics.")
      .def(
          "jacobian_determinant", [](const TwoLinkArm& a, Vec2Arg<"q"> q) { return a.jacobian_determinant(q.v); },
          py::arg("q"),
          "det J_p(q) = l1 l2 sin q2 [m²]: zero at the singular configurations Assumption 1 excludes.")
      .def(
          "kinetic_energy",
          [](const TwoLinkArm& a, Vec2Arg<"q"> q, Vec2Arg<"dq"> dq) { return a.kinetic_energy(q.v, dq.v); },
          py::arg("q"), py::arg("dq"), "½ q̇ᵀ M(q) q̇ [J].")
      .def(
          "potential_energy", [](const TwoLinkArm& a, Vec2Arg<"q"> q) { return a.potential_energy(q.v); },
          py::arg("q"),
          "The gravity potential [J], zero with each centre of mass at y = 0 (0 without gravity); g = ∂/∂q of it.")
      .def(
          "forward_dynamics",
          [](const TwoLinkArm& a, Vec2Arg<"q"> q, Vec2Arg<"dq"> dq, Vec2Arg<"tau_total"> tau) {
            return to_array(a.forward_dynamics(q.v, dq.v, tau.v));
          },
          py::arg("q"), py::arg("dq"), py::arg("tau_total"),
          R"doc(Joint accelerations q̈ of (3): q̈ = M⁻¹(τ_total − C(q, q̇) q̇ − g(q)) [rad/s²], shape (2,).

tau_total is every generalised force on the joints: τ + J_pᵀ(F + d) for joint torques τ, the wall's
force F on the end-effector and a disturbance force d there ((2), (3)).)doc")
      .def("__repr__", [](const TwoLinkArm& a) {
        const ArmParameters& p = a.parameters();
        return "visforce.TwoLinkArm(lengths=" + pair_text(p.lengths) + ", masses=" + pair_text(p.masses) +
               ", com=" + pair_text(p.com) + ", inertia=" + pair_text(p.inertia) + ", gravity=" + number(p.gravity) +
               ")";
      });
}

void bind_camera(py::module_& m) {
  py::class_<Camera>(m, "Camera", R"doc(
The eye-in-hand pinhole camera of the paper: image (4), its rate (6) and the virtual image (7).

    cam = visforce.Camera(focal_length=1000.0, depth=0.5)
    f = cam.image(theta, p_wc, p_wo)        # (4) [px]
    c = cam.virtual_image(theta, f)         # (7): c_y is what the controller regulates

The camera sits at the end-effector p_wc, rotated by θ = q1 + q2, and looks along the depth axis at
the target's plane a constant z_wo away. Vector arguments are Vector2 (see TwoLinkArm); results are
new float64 numpy arrays. Immutable.
)doc")
      .def(py::init([](RealArg<"focal_length"> focal_length, RealArg<"depth"> depth,
                       std::optional<Vec2Arg<"image_size">> image_size) {
             CameraParameters p{focal_length.v, depth.v, std::nullopt};
             if (image_size) p.image_size = pair(image_size->v);
             return Camera(p);
           }),
           py::kw_only(), py::arg("focal_length") = RealArg<"focal_length">{1000.0},
           py::arg("depth") = RealArg<"depth">{0.5}, py::arg("image_size") = py::none(),
           R"doc(A camera of focal length λ [px] at depth z_wo [m] from the target's plane; image_size (W, H) [px]
bounds the image (principal point at its centre), None for an unbounded one. The defaults are the
paper's (scenario keys camera.*). ValueError naming the parameter when one is not positive.)doc")
      .def_static(
          "from_scenario", [](ScenarioArg<"scenario"> sc) { return Camera(sc.v.plant.camera); }, py::arg("scenario"),
          "The plant's camera of `scenario` (a Scenario or a scenario file's path).")
      .def_property_readonly(
          "parameters",
          [](const Camera& c) {
            const CameraParameters& p = c.parameters();
            py::dict d;
            d["focal_length"] = p.focal_length;
            d["depth"] = p.depth;
            d["image_size"] = p.image_size ? py::object(list_of(*p.image_size)) : py::object(py::none());
            return d;
          },
          "{'focal_length', 'depth', 'image_size'}, as the scenario's camera.* keys.")
      .def_property_readonly("scale", &Camera::scale, "λ / z_wo [px/m]: the image's scale in the target's plane.")
      .def(
          "image",
          [](const Camera& c, RealArg<"theta"> theta, Vec2Arg<"p_wc"> p_wc, Vec2Arg<"p_wo"> p_wo) {
            return to_array(c.image(theta.v, p_wc.v, p_wo.v));
          },
          py::arg("theta"), py::arg("p_wc"), py::arg("p_wo"),
          "Image of the target (4): f = (λ/z_wo) Rᵀ(θ)(p_wo − p_wc) [px], shape (2,), for the camera at p_wc "
          "rotated by θ [rad] and the target at p_wo [m].")
      .def(
          "image_rate",
          [](const Camera& c, RealArg<"theta"> theta, RealArg<"dtheta"> dtheta, Vec2Arg<"f"> f, Vec2Arg<"dp_wc"> dp_wc,
             Vec2Arg<"dp_wo"> dp_wo) { return to_array(c.image_rate(theta.v, dtheta.v, f.v, dp_wc.v, dp_wo.v)); },
          py::arg("theta"), py::arg("dtheta"), py::arg("f"), py::arg("dp_wc"), py::arg("dp_wo"),
          "Image rate ḟ of (6): −(λ/z_wo) Rᵀ ṗ_wc − RᵀṘ f + (λ/z_wo) Rᵀ ṗ_wo [px/s], shape (2,), where "
          "ṗ_wc = J_p q̇ and θ̇ = q̇1 + q̇2.")
      .def_static(
          "virtual_image",
          [](RealArg<"theta"> theta, Vec2Arg<"f"> f) { return to_array(Camera::virtual_image(theta.v, f.v)); },
          py::arg("theta"), py::arg("f"),
          "Virtual image c = R(θ) f of (7) [px], shape (2,): the image in axes parallel to Σ_w; s (13) uses c_y.")
      .def(
          "in_image", [](const Camera& c, Vec2Arg<"f"> f) { return c.in_image(f.v); }, py::arg("f"),
          "Whether the image point f lies inside the image (always True without an image_size).")
      .def(
          "pixel",
          [](const Camera& c, Vec2Arg<"f"> f) {
            if (!c.parameters().image_size) throw py::value_error("pixel(): the camera has no image_size");
            return to_array(c.pixel(f.v));
          },
          py::arg("f"),
          "The pixel (u, v) of image point f: u = c_u + f_x, v = c_v − f_y, with (0, 0) the centre of the "
          "top-left pixel and (c_u, c_v) = ((W − 1)/2, (H − 1)/2). ValueError without an image_size.")
      .def(
          "image_of_pixel",
          [](const Camera& c, Vec2Arg<"uv"> uv) {
            if (!c.parameters().image_size) throw py::value_error("image_of_pixel(): the camera has no image_size");
            return to_array(c.image_of_pixel(uv.v));
          },
          py::arg("uv"), "The inverse of pixel(): f = (u − c_u, c_v − v) [px]. ValueError without an image_size.")
      .def("__repr__", [](const Camera& c) {
        const CameraParameters& p = c.parameters();
        return "visforce.Camera(focal_length=" + number(p.focal_length) + ", depth=" + number(p.depth) +
               ", image_size=" + (p.image_size ? pair_text(*p.image_size) : std::string("None")) + ")";
      });
}

void bind_wall(py::module_& m) {
  py::class_<Wall>(m, "Wall", R"doc(
The frictionless, elastically compliant wall of the paper: the contact force (8).

    wall = visforce.Wall(stiffness=(200.0, 0.0), rest_point=(0.3, 0.0))
    F = wall.force(p_wc)          # K_e (p_wc0 − p_wc): F_x > 0 while the arm pushes into the wall

The wall occupies the half-space x < x0, x0 = rest_point[0]; F is the force the wall exerts on the
end-effector. Vector arguments are Vector2 (see TwoLinkArm). Immutable.
)doc")
      .def(py::init([](Vec2Arg<"stiffness"> stiffness, Vec2Arg<"rest_point"> rest_point, const std::string& contact) {
             const auto model = parse_enum<ContactModel>(contact);
             if (!model) {
               throw py::value_error("contact = '" + contact + "': must be " + enum_choices<ContactModel>());
             }
             return Wall(WallParameters{stiffness.v, rest_point.v, *model});
           }),
           py::kw_only(), py::arg("stiffness") = Vec2Arg<"stiffness">{Vec2(200.0, 0.0)},
           py::arg("rest_point") = Vec2Arg<"rest_point">{Vec2(0.3, 0.0)}, py::arg("contact") = "bilateral",
           R"doc(A wall of stiffness K_e = diag(k_ex, k_ey) [N/m] with rest point p_wc0 [m]. contact "bilateral" is the
paper's assumption (contact never lost, the spring also pulls); "unilateral" gives F = 0 once the
end-effector leaves the surface. The defaults are the paper's (scenario keys wall.*). ValueError
when k_ex is not positive or k_ey negative.)doc")
      .def_static(
          "from_scenario", [](ScenarioArg<"scenario"> sc) { return Wall(sc.v.plant.wall); }, py::arg("scenario"),
          "The plant's wall of `scenario` (a Scenario or a scenario file's path).")
      .def_property_readonly(
          "parameters",
          [](const Wall& w) {
            const WallParameters& p = w.parameters();
            py::dict d;
            d["stiffness"] = list_of(p.stiffness);
            d["rest_point"] = list_of(p.rest_point);
            d["contact"] = to_string(p.contact);
            return d;
          },
          "{'stiffness', 'rest_point', 'contact'}, as the scenario's wall.* keys.")
      .def(
          "force", [](const Wall& w, Vec2Arg<"p_wc"> p) { return to_array(w.force(p.v)); }, py::arg("p_wc"),
          "Contact force (8) on the end-effector at p_wc: F = K_e (p_wc0 − p_wc) [N], shape (2,); zero for a "
          "unilateral wall out of contact.")
      .def(
          "penetration", [](const Wall& w, Vec2Arg<"p_wc"> p) { return w.penetration(p.v); }, py::arg("p_wc"),
          "x0 − x [m]: how far the end-effector at p_wc is inside the wall (negative in front of it).")
      .def(
          "in_contact", [](const Wall& w, Vec2Arg<"p_wc"> p) { return w.in_contact(p.v); }, py::arg("p_wc"),
          "Whether the wall touches the end-effector at p_wc (always True for the bilateral wall).")
      .def("__repr__", [](const Wall& w) {
        const WallParameters& p = w.parameters();
        return "visforce.Wall(stiffness=" + pair_text(pair(p.stiffness)) +
               ", rest_point=" + pair_text(pair(p.rest_point)) + ", contact='" + to_string(p.contact) + "')";
      });
}

}  // namespace

void bind_blocks(py::module_& m) {
  bind_arm(m);
  bind_camera(m);
  bind_wall(m);
  bind_controller(m);
}

}  // namespace visforce::python
