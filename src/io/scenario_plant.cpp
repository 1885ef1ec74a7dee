// The plant's model: arm, camera and wall.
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

void read_camera(Section& top, CameraParameters& c) {
  const std::size_t before = top.problems().size();
  Section s(top.get("camera"), "camera", top.problems(), {"focal_length", "depth", "image_size"}, false);
  c.focal_length = s.number("focal_length", c.focal_length);
  require(s, "focal_length", c.focal_length, c.focal_length > 0, "must be > 0");
  c.depth = s.number("depth", c.depth);
  require(s, "depth", c.depth, c.depth > 0, "must be > 0");
  if (auto v = s.pair("image_size")) {
    require_each(s, "image_size", *v, positive, "must be > 0");
    require_each(s, "image_size", *v, [](double x) { return x == std::floor(x); }, "must be a whole number of pixels");
    c.image_size = *v;
  }
  s.finish();
  library_check(s, before, [&] { Camera{c}; });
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
