// The plant's model: arm, camera and wall.
#include <algorithm>
#include <cmath>
#include <string>

#include "io/scenario_sections.hpp"
#include "visforce/core/arm.hpp"
#include "visforce/core/camera.hpp"
#include "visforce/core/wall.hpp"

namespace visforce::scenario_io {

void read_arm(Section& top, ArmParameters& a) {
  const std::size_t before = top.problems().size();
  Section s(top.get("arm"), "arm", top.problems(), {"lengths", "masses", "com", "inertia", "gravity"}, false);
  if (auto v = s.pair("lengths")) { require_each(s, "lengths", *v, positive, "must be > 0"); a.lengths = *v; }
  if (auto v = s.pair("masses")) { require_each(s, "masses", *v, positive, "must be > 0"); a.masses = *v; }
  // Unless given, the links are uniform rods (conventions.md): these follow the lengths and masses.
  a.com = {0.5 * a.lengths[0], 0.5 * a.lengths[1]};
  if (auto v = s.pair("com")) {
    for (int i = 0; i < 2; ++i) {
      if (!((*v)[i] >= 0 && (*v)[i] <= a.lengths[i])) {
        s.problem("com[" + std::to_string(i) + "]", format_shortest((*v)[i]), "must lie in [0, lengths[" +
                  std::to_string(i) + "] = " + format_shortest(a.lengths[i]) + "]");
      }
    }
    a.com = *v;
  }
  a.inertia = {a.masses[0] * a.lengths[0] * a.lengths[0] / 12.0, a.masses[1] * a.lengths[1] * a.lengths[1] / 12.0};
  if (auto v = s.pair("inertia")) { require_each(s, "inertia", *v, positive, "must be > 0"); a.inertia = *v; }
  a.gravity = s.number("gravity", a.gravity);
  require(s, "gravity", a.gravity, a.gravity >= 0, "must be >= 0 (it acts along -Y_w)");
  s.finish();
  library_check(s, before, [&] { TwoLinkArm{a}; });
}

void read_camera(Section& top, CameraParameters& c, VisionOptions& v) {
  const std::size_t before = top.problems().size();
  Section s(top.get("camera"), "camera", top.problems(),
            {"focal_length", "depth", "image_size", "source", "distortion", "assumed_distortion"}, false);
  c.focal_length = s.number("focal_length", c.focal_length);
  require(s, "focal_length", c.focal_length, c.focal_length > 0, "must be > 0");
  c.depth = s.number("depth", c.depth);
  require(s, "depth", c.depth, c.depth > 0, "must be > 0");
  if (auto size = s.pair("image_size")) {
    require_each(s, "image_size", *size, positive, "must be > 0");
    require_each(s, "image_size", *size, [](double x) { return x == std::floor(x); }, "must be a whole number of pixels");
    c.image_size = *size;
  }
  if (auto source = s.choice("source", v.source)) v.source = *source;
  // Brown-Conrady in OpenCV's order; any finite coefficients are a lens (lens.hpp).
  if (auto d = s.list("distortion", 5)) std::copy(d->begin(), d->end(), v.distortion.begin());
  if (auto d = s.list("assumed_distortion", 5)) {
    v.assumed_distortion.emplace();
    std::copy(d->begin(), d->end(), v.assumed_distortion->begin());
  }
  s.finish();
  library_check(s, before, [&] { Camera{c}; });
}

void read_rendered_camera(Section& top, Scenario& sc) {
  if (sc.vision.source != CameraSource::rendered) return;
  if (!sc.sensing) {
    top.problems().push_back(
        "camera.source = rendered: needs a `sensing` section: frames are rendered at sensing.camera.rate "
        "and reach the controller through the sampled loop (add e.g. sensing: {camera: {rate: 30}})");
  }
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
      top.problems().push_back("camera.image_size[" + std::to_string(i) + "] = " + format_shortest(side) +
                               ": must be in [16, 4096] px with camera.source: rendered (the frame is MuJoCo's "
                               "offscreen buffer of that size: below 16 px a target disc has no room, above 4096 "
                               "px the buffer exceeds what a software GL context is sure to allocate)");
    }
  }
}

void read_wall(Section& top, WallParameters& w) {
  const std::size_t before = top.problems().size();
  Section s(top.get("wall"), "wall", top.problems(), {"stiffness", "rest_point", "contact"});
  if (auto v = s.required_pair("stiffness")) {
    require(s, "stiffness[0]", (*v)[0], (*v)[0] > 0, "must be > 0 (k_ex: the force control needs it)");
    require(s, "stiffness[1]", (*v)[1], (*v)[1] >= 0, "must be >= 0");
    w.stiffness = vec(*v);
  }
  if (auto v = s.required_pair("rest_point")) w.rest_point = vec(*v);
  if (auto c = s.choice("contact", w.contact)) w.contact = *c;
  s.finish();
  library_check(s, before, [&] { Wall{w}; });
}

}  // namespace visforce::scenario_io
