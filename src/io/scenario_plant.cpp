// The plant's model: arm, camera and wall.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <string>

#include "io/scenario_sections.hpp"
#include "visforce/core/arm.hpp"
#include "visforce/core/camera.hpp"
#include "visforce/core/wall.hpp"

namespace visforce::scenario_io {

void read_arm(Section& top, Scenario& sc, const std::optional<std::filesystem::path>& directory) {
  ArmParameters& a = sc.plant.arm;
  const std::size_t before = top.problems().size();
  Section s(top.get("arm"), "arm", top.problems(),
            {{"lengths", "m", "l_1, l_2: the links' lengths"},
             {"masses", "kg", "m_1, m_2: the links' masses"},
             {"com", "m", "each link's centre of mass, from its joint along the link"},
             {"inertia", "kg m^2", "each link's moment of inertia about its centre of mass"},
             {"gravity", "m/s^2", "g along -Y_w (0: a horizontal arm); with urdf also [g_x, g_y, g_z] in the base frame"},
             {"urdf", kNoUnit,
              "a planar arm from this URDF file in place of the two links (relative: to the scenario file's folder); "
              "controller.K_xi, K_p, initial.q, dq and analysis.eps_xi then have one entry per joint"},
             {"base", kNoUnit, "with urdf: the chain's first link, whose frame is the world frame"},
             {"tip", kNoUnit, "with urdf: the chain's last link"},
             {"tool", kNoUnit, "with urdf: the link of the tool frame, where the wall pushes"},
             {"camera", kNoUnit, "with urdf: the link of the camera's optical frame (z along the optical axis)"}},
            false);
  if (const auto urdf = s.string("urdf", Default::text("none: the closed-form two-link arm"))) {
    read_urdf_arm(s, sc, *urdf, directory);
    s.finish();
    return;
  }
  for (const char* key : {"base", "tip", "tool", "camera"}) {
    if (s.string(key, Default::text("required with urdf")) && s.has(key)) {
      s.problem(key, show(s.get(key)), "needs arm.urdf: it names a link of the URDF arm");
    }
  }
  if (auto v = s.pair("lengths", a.lengths, {kPositive})) a.lengths = *v;
  if (auto v = s.pair("masses", a.masses, {kPositive})) a.masses = *v;
  // Unless given, the links are uniform rods (conventions.md): these follow the lengths and masses.
  a.com = {0.5 * a.lengths[0], 0.5 * a.lengths[1]};
  const std::string com_rule = s.rule("com", "must lie in [0, lengths[i]]");
  if (auto v = s.pair("com", Default::text("half of each length (uniform rods)"))) {
    for (int i = 0; i < 2; ++i) {
      if (!((*v)[i] >= 0 && (*v)[i] <= a.lengths[i])) {
        // The rule with the length it was checked against: "must lie in [0, lengths[1] = 0.3]".
        s.problem("com[" + std::to_string(i) + "]", format_shortest((*v)[i]),
                  com_rule.substr(0, com_rule.size() - 3) + std::to_string(i) + "] = " +
                      format_shortest(a.lengths[i]) + "]");
      }
    }
    a.com = *v;
  }
  a.inertia = {a.masses[0] * a.lengths[0] * a.lengths[0] / 12.0, a.masses[1] * a.lengths[1] * a.lengths[1] / 12.0};
  if (auto v = s.pair("inertia", Default::text("m l^2 / 12 of each link (uniform rods)"), {kPositive})) a.inertia = *v;
  a.gravity = s.number("gravity", a.gravity, {{kNonNegative.ok, "must be >= 0 (it acts along -Y_w)"}});
  s.finish();
  library_check(s, before, [&] { TwoLinkArm{a}; });
}

void read_camera(Section& top, CameraParameters& c, VisionOptions& v) {
  const std::size_t before = top.problems().size();
  Section s(top.get("camera"), "camera", top.problems(),
            {{"focal_length", "px", "lambda: the focal length"},
             {"depth", "m", "z_wo: the distance from the camera to the target's plane"},
             {"image_size", "px", "the image's width and height; given, a target outside it is an event"},
             {"source", kNoUnit, "model: the paper's camera (4); rendered: frames rendered and detected (needs sensing)"},
             {"distortion", kNoUnit, "[k1, k2, p1, p2, k3]: the rendered lens, OpenCV's Brown-Conrady (0: a pinhole)"},
             {"assumed_distortion", kNoUnit, "the detector's belief of the lens"}},
            false);
  c.focal_length = s.number("focal_length", c.focal_length, {kPositive});
  c.depth = s.number("depth", c.depth, {kPositive});
  constexpr Rule whole_pixels{[](double x) { return x == std::floor(x); }, "must be a whole number of pixels"};
  if (auto size = s.pair("image_size", Default::text("none: no image bounds (source rendered: [640, 480])"),
                         {kPositive, whole_pixels})) {
    c.image_size = *size;
  }
  if (auto source = s.choice("source", v.source)) v.source = *source;
  // Brown-Conrady in OpenCV's order; any finite coefficients are a lens (lens.hpp).
  if (auto d = s.list("distortion", 5, v.distortion)) std::copy(d->begin(), d->end(), v.distortion.begin());
  if (auto d = s.list("assumed_distortion", 5, Default::text("the true distortion"))) {
    v.assumed_distortion.emplace();
    std::copy(d->begin(), d->end(), v.assumed_distortion->begin());
  }
  s.finish();
  library_check(s, before, [&] { Camera{c}; });
}

void read_rendered_camera(Section& top, Scenario& sc) {
  if (sc.vision.source != CameraSource::rendered) return;
  const std::string needs_sensing =
      top.rule("camera.source",
               "rendered: needs a `sensing` section: frames are rendered at sensing.camera.rate and reach the "
               "controller through the sampled loop (add e.g. sensing: {camera: {rate: 30}})");
  // The rule of one value: "camera.source = " and it is the message.
  if (!sc.sensing) top.problems().push_back("camera.source = " + needs_sensing);
  const std::string rendered_size = top.rule(
      "camera.image_size",
      "must be in [16, 4096] px with camera.source: rendered (the frame is MuJoCo's offscreen buffer of that size: "
      "below 16 px a target disc has no room, above 4096 px the buffer exceeds what a software GL context is sure "
      "to allocate)");
  auto& size = sc.plant.camera.image_size;
  if (!size) {
    size = kDefaultRenderedImageSize;
    return;
  }
  for (int i = 0; i < 2; ++i) {
    const double side = (*size)[i];
    // Sides that are not whole or not positive have been reported by read_camera.
    if (side != std::floor(side) || side <= 0) continue;
    if (side < kMinRenderedImageSide || side > kMaxRenderedImageSide) {
      top.problem("camera.image_size[" + std::to_string(i) + "]", format_shortest(side), rendered_size);
    }
  }
}

void read_wall(Section& top, WallParameters& w) {
  const std::size_t before = top.problems().size();
  Section s(top.get("wall"), "wall", top.problems(),
            {{"stiffness", "N/m", "k_ex, k_ey: the wall's normal and tangential stiffness (8)"},
             {"rest_point", "m", "p_wc0: a point of the undeformed surface; its x is the surface's x0"},
             {"contact", kNoUnit, "bilateral: the spring pulls too; unilateral: it only pushes"}});
  if (auto v = s.required_pair("stiffness", {at(0, {kPositive.ok, "must be > 0 (k_ex: the force control needs it)"}),
                                             at(1, kNonNegative)})) {
    w.stiffness = vec(*v);
  }
  if (auto v = s.required_pair("rest_point")) w.rest_point = vec(*v);
  if (auto c = s.choice("contact", w.contact)) w.contact = *c;
  s.finish();
  library_check(s, before, [&] { Wall{w}; });
}

}  // namespace visforce::scenario_io
