// The three-dimensional scene rendered from its own model and data: the eye-in-hand camera or a free
// camera outside, read back and flipped to rows from the top.
#include "visforce/vision/spatial_scene_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <string>

#include <mujoco/mujoco.h>

#include "visforce/mujoco/mujoco_handlers.hpp"
#include "visforce/mujoco/mujoco_plant.hpp"
#include "visforce/mujoco/mujoco_spatial_plant.hpp"
#include "vision/offscreen_scene.hpp"

namespace visforce {
namespace {

constexpr double kDegree = 180.0 / std::numbers::pi;

int scene_id(const mjModel* m, int type, const char* name) {
  const int id = mj_name2id(m, type, name);
  if (id < 0) throw std::runtime_error(std::string("the three-dimensional scene has no element named ") + name);
  return id;
}

// The free camera of the outside view: at the wall's free side and beside the arm, so that the arm
// (based at Σ_w's origin), the wall and the target are all in the picture.
void look_from_outside(const SpatialScenario& sc, mjvCamera& c) {
  const Eigen::Vector3d& n = sc.task.wall.normal;
  const Eigen::Vector3d& w = sc.task.wall.point;
  Eigen::Vector3d n_h(n[0], n[1], 0.0);
  if (n_h.norm() < 1e-6) n_h = Eigen::Vector3d::UnitX();  // a horizontal wall: any side will do
  n_h.normalize();
  const Eigen::Vector3d side = Eigen::Vector3d::UnitZ().cross(n_h);
  // 35° from the wall's side towards its free side, where the arm is.
  const Eigen::Vector3d from = std::cos(0.61) * side + std::sin(0.61) * n_h;
  c.type = mjCAMERA_FREE;
  for (int i = 0; i < 3; ++i) c.lookat[i] = 0.5 * w[i];
  c.lookat[2] = std::max(c.lookat[2], 0.3);
  c.distance = 1.2 * std::max(w.norm(), 0.5) + 0.5;
  c.azimuth = std::atan2(-from[1], -from[0]) * kDegree;
  c.elevation = -20.0;
}

}  // namespace

struct SpatialSceneRenderer::Impl {
  int width = 0, height = 0, dof = 0;
  Eigen::Vector3d normal;
  vision_detail::OffscreenScene view;
  int mocap = -1;
  RgbImage out;
};

SpatialSceneRenderer::SpatialSceneRenderer(const SpatialScenario& sc, SpatialView view, int width, int height,
                                           GlBackend backend)
    : impl_(std::make_unique<Impl>()) {
  for (const int side : {width, height}) {
    if (side < 16 || side > 4096) {
      throw std::invalid_argument("a picture of the scene needs a whole number of pixels in [16, 4096] a side, not " +
                                  std::to_string(side));
    }
  }
  Impl& r = *impl_;
  r.width = width;
  r.height = height;
  r.normal = sc.task.wall.normal;
  const std::string xml = spatial_scene_mjcf(sc);  // before the lock: it compiles the URDF three times

  vision_detail::OffscreenScene& v = r.view;
  const std::lock_guard<std::mutex> lock(vision_detail::gl_setup_mutex());
  v.gl = std::make_unique<GlContext>(backend, width, height);
  const mujoco_detail::HandlerScope handlers;
  v.m = compile_mjcf(xml);
  r.dof = v.m->nq;
  v.d = mj_makeData(v.m);
  if (!v.d) throw std::runtime_error("MuJoCo: cannot allocate the scene's data");
  r.mocap = v.m->body_mocapid[scene_id(v.m, mjOBJ_BODY, "target")];
  v.m->vis.global.offwidth = width;
  v.m->vis.global.offheight = height;
  for (int i = 0; i < mjNGROUP; ++i) v.option.sitegroup[i] = 0;
  if (view == SpatialView::eye_in_hand) {
    const int cam = scene_id(v.m, mjOBJ_CAMERA, "eye_in_hand");
    v.m->cam_fovy[cam] = 2.0 * std::atan(0.5 * height / sc.task.focal_length) * kDegree;
    v.camera.type = mjCAMERA_FIXED;
    v.camera.fixedcamid = cam;
    v.option.geomgroup[kArmGeomGroup] = 0;  // the arm's own links and tip at the lens, and the floor
    // Clipping planes 5 mm and 50 m from the camera (MuJoCo scales them by the model's extent).
    v.m->vis.map.znear = static_cast<float>(0.005 / v.m->stat.extent);
    v.m->vis.map.zfar = static_cast<float>(50.0 / v.m->stat.extent);
  } else {
    look_from_outside(sc, v.camera);
    // The outside view's own light: MuJoCo's headlight, which the plant's MJCF switches off.
    v.m->vis.headlight.active = 1;
    for (int i = 0; i < 3; ++i) {
      v.m->vis.headlight.ambient[i] = 0.45f;
      v.m->vis.headlight.diffuse[i] = 0.55f;
    }
  }
  v.make(width, height, 200, view == SpatialView::outside, backend);
  r.out = RgbImage(width, height);
}

SpatialSceneRenderer::~SpatialSceneRenderer() = default;

int SpatialSceneRenderer::width() const { return impl_->width; }
int SpatialSceneRenderer::height() const { return impl_->height; }
int SpatialSceneRenderer::dof() const { return impl_->dof; }
const GlContext& SpatialSceneRenderer::context() const { return *impl_->view.gl; }

const RgbImage& SpatialSceneRenderer::render(const Eigen::Ref<const Eigen::VectorXd>& q,
                                             const Eigen::Vector3d& p_o) noexcept {
  Impl& r = *impl_;
  vision_detail::OffscreenScene& view = r.view;
  view.gl->make_current();
  for (int i = 0; i < r.dof; ++i) view.d->qpos[i] = q[i];
  // The disc's face on the surface: its centre half its thickness behind it, as the MJCF places it.
  const Eigen::Vector3d centre = p_o - kTargetDiscHalfHeight * r.normal;
  for (int i = 0; i < 3; ++i) view.d->mocap_pos[3 * r.mocap + i] = centre[i];
  mj_kinematics(view.m, view.d);
  mj_camlight(view.m, view.d);
  view.render(r.width, r.height, r.out.data.data());
  return r.out;
}

}  // namespace visforce
