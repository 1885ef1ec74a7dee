// The eye-in-hand view rendered by MuJoCo's offscreen renderer from the scene's own model and data
// (the plant's are never touched), read back, flipped to rows from the top, and remapped through
// the lens when there is one.
#include "visforce/vision/scene_renderer.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cmath>
#include <cstring>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "visforce/mujoco/mujoco_handlers.hpp"
#include "visforce/mujoco/mujoco_plant.hpp"
#include "visforce/vision/lens.hpp"
#include "vision/offscreen_scene.hpp"

namespace visforce {
namespace {

// The background's colour (mjcf_text), for the pixels a lens brings in from outside the render.
constexpr std::array<std::uint8_t, 3> kBackground{140, 153, 166};

int id_of(const mjModel* m, int type, const char* name) {
  const int id = mj_name2id(m, type, name);
  if (id < 0) throw std::runtime_error(std::string("the rendered camera's scene has no element named ") + name);
  return id;
}


std::array<int, 2> image_size(const Scenario& sc) {
  const std::array<double, 2> s = sc.plant.camera.image_size.value_or(kDefaultRenderedImageSize);
  for (int i = 0; i < 2; ++i) {
    if (!(s[i] >= 16 && s[i] <= 4096 && s[i] == std::floor(s[i]))) {
      throw std::invalid_argument("camera.image_size[" + std::to_string(i) + "] = " + std::to_string(s[i]) +
                                  ": the rendered camera needs a whole number of pixels in [16, 4096]");
    }
  }
  return {static_cast<int>(s[0]), static_cast<int>(s[1])};
}

// The scene's MJCF: the plant's (its S is irrelevant, nothing is simulated: k_ex keeps the text
// valid); a URDF arm's is the chain plant's, whose refusals (a joint with damping) are the rendered
// camera's too, even on the analytic plant.
std::string scene_mjcf(const Scenario& sc) {
  if (!sc.urdf_arm) return mjcf_text(sc, sc.plant.wall.stiffness[0]);
  try {
    return export_mjcf(sc);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("camera.source = rendered: the scene is MuJoCo's model of arm.urdf, which "
                                            "cannot be built: ") + e.what());
  }
}

}  // namespace

struct SceneRenderer::Impl {
  int width, height;          // the camera's image
  int margin = 0;             // rendered on each side beyond it, for the lens to draw from
  int render_width, render_height;
  double focal_length, depth;
  vision_detail::OffscreenScene view;
  int mocap = -1;
  int dof = 0;     // qpos's entries: the arm's joints
  RgbImage ideal;                       // the pinhole view, rows from the top (render size)
  RgbImage out;                         // the camera's image
  // The lens as a bilinear resampling, out(u, v) = Σ w_i ideal(s + offset_i): for each output
  // pixel the index of its source's top-left neighbour (−1: outside the render) and the four
  // weights. cv::remap would do the same but allocates on every call (4 blocks single-threaded,
  // 20 through its thread pool, measured with OpenCV 4.6), which the per-frame path must not.
  std::vector<std::int64_t> source;
  std::vector<std::array<float, 4>> weights;
  bool distorted = false;

  // The ideal pixel each distorted one shows: (u_d − c)/λ undistorted by OpenCV's iteration, run
  // long enough that its residual is far below the bilinear interpolation's own error.
  void build_lens_map(const LensDistortion& lens) {
    const double cu = 0.5 * (width - 1.0), cv_ = 0.5 * (height - 1.0);
    std::vector<cv::Point2f> pixels;
    pixels.reserve(static_cast<std::size_t>(width) * height);
    for (int v = 0; v < height; ++v) {
      for (int u = 0; u < width; ++u) pixels.emplace_back(static_cast<float>(u), static_cast<float>(v));
    }
    const cv::Matx33d K(focal_length, 0, cu, 0, focal_length, cv_, 0, 0, 1);
    const cv::Mat coefficients(1, 5, CV_64F, const_cast<double*>(lens.data()));
    std::vector<cv::Point2f> ideal_points;
    cv::undistortPoints(pixels, ideal_points, K, coefficients, cv::noArray(), K,
                        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-12));
    double overflow = 0;
    for (const cv::Point2f& p : ideal_points) {
      const double x = p.x, y = p.y;
      overflow = std::max({overflow, -x, x - (width - 1.0), -y, y - (height - 1.0)});
    }
    // Enough to cover every source pixel, up to half the image more on each side.
    margin = std::clamp(static_cast<int>(std::ceil(overflow)) + 2, 0, std::max(width, height) / 2);
    const int rw = width + 2 * margin, rh = height + 2 * margin;
    source.assign(ideal_points.size(), -1);
    weights.assign(ideal_points.size(), {0, 0, 0, 0});
    for (std::size_t i = 0; i < ideal_points.size(); ++i) {
      const double x = ideal_points[i].x + margin, y = ideal_points[i].y + margin;
      const double x0 = std::floor(x), y0 = std::floor(y);
      if (!(x0 >= 0 && y0 >= 0 && x0 + 1 < rw && y0 + 1 < rh)) continue;
      const auto a = static_cast<float>(x - x0), b = static_cast<float>(y - y0);
      source[i] = static_cast<std::int64_t>(y0) * rw + static_cast<std::int64_t>(x0);
      weights[i] = {(1 - a) * (1 - b), a * (1 - b), (1 - a) * b, a * b};
    }
    distorted = true;
  }

};

SceneRenderer::SceneRenderer(const Scenario& sc, GlBackend backend) : impl_(std::make_unique<Impl>()) {
  Impl& r = *impl_;
  const auto [w, h] = image_size(sc);
  r.width = w;
  r.height = h;
  r.focal_length = sc.plant.camera.focal_length;
  r.depth = sc.plant.camera.depth;
  if (!is_pinhole(sc.vision.distortion)) r.build_lens_map(sc.vision.distortion);
  r.render_width = w + 2 * r.margin;
  r.render_height = h + 2 * r.margin;

  const std::string xml = scene_mjcf(sc);  // before the lock: a URDF arm's takes three compiles

  vision_detail::OffscreenScene& v = r.view;
  const std::lock_guard<std::mutex> lock(vision_detail::gl_setup_mutex());
  v.gl = std::make_unique<GlContext>(backend, r.render_width, r.render_height);
  const mujoco_detail::HandlerScope handlers;
  v.m = compile_mjcf(xml);
  r.dof = v.m->nq;
  v.d = mj_makeData(v.m);
  if (!v.d) throw std::runtime_error("MuJoCo: cannot allocate the rendered camera's scene data");
  const int cam = id_of(v.m, mjOBJ_CAMERA, "eye_in_hand");
  r.mocap = v.m->body_mocapid[id_of(v.m, mjOBJ_BODY, "target")];
  // The render's own size, with the lens's margin, at the same λ: tan(fovy / 2) = (H' / 2) / λ.
  v.m->cam_fovy[cam] = 2.0 * std::atan(0.5 * r.render_height / r.focal_length) * 180.0 / std::numbers::pi;
  v.m->vis.global.offwidth = r.render_width;
  v.m->vis.global.offheight = r.render_height;
  // Clipping planes 5 mm and 50 m from the camera (MuJoCo scales them by the model's extent): the
  // arm's own geoms at the camera are hidden by their group anyway.
  v.m->vis.map.znear = static_cast<float>(0.005 / v.m->stat.extent);
  v.m->vis.map.zfar = static_cast<float>(50.0 / v.m->stat.extent);

  v.option.geomgroup[kArmGeomGroup] = 0;
  for (int i = 0; i < mjNGROUP; ++i) v.option.sitegroup[i] = 0;
  v.camera.type = mjCAMERA_FIXED;
  v.camera.fixedcamid = cam;
  v.make(r.render_width, r.render_height, 100, false, backend);
  r.ideal = RgbImage(r.render_width, r.render_height);
  r.out = RgbImage(w, h);
}

SceneRenderer::~SceneRenderer() = default;

int SceneRenderer::width() const { return impl_->width; }
int SceneRenderer::height() const { return impl_->height; }
const GlContext& SceneRenderer::context() const { return *impl_->view.gl; }
int SceneRenderer::dof() const { return impl_->dof; }

const RgbImage& SceneRenderer::render(const Eigen::Ref<const Eigen::VectorXd>& q, const Vec2& p_wo) noexcept {
  Impl& r = *impl_;
  vision_detail::OffscreenScene& view = r.view;
  view.gl->make_current();
  // Both MJCFs have exactly the arm's hinges, in the chain's order (MujocoChainModel checks it).
  for (int i = 0; i < r.dof; ++i) view.d->qpos[i] = q[i];
  view.d->mocap_pos[3 * r.mocap + 0] = p_wo[0];
  view.d->mocap_pos[3 * r.mocap + 1] = p_wo[1];
  view.d->mocap_pos[3 * r.mocap + 2] = -r.depth - kTargetDiscHalfHeight;
  mj_kinematics(view.m, view.d);
  mj_camlight(view.m, view.d);
  RgbImage& flipped = r.distorted ? r.ideal : r.out;
  view.render(r.render_width, r.render_height, flipped.data.data());
  if (r.distorted) {
    const std::uint8_t* in = r.ideal.data.data();
    std::uint8_t* out = r.out.data.data();
    const std::int64_t down = static_cast<std::int64_t>(r.render_width) * 3;
    for (std::size_t i = 0; i < r.source.size(); ++i, out += 3) {
      if (r.source[i] < 0) {
        for (int c = 0; c < 3; ++c) out[c] = kBackground[c];
        continue;
      }
      const std::uint8_t* s = in + r.source[i] * 3;
      const std::array<float, 4>& w = r.weights[i];
      for (int c = 0; c < 3; ++c) {
        const float v = w[0] * s[c] + w[1] * s[c + 3] + w[2] * s[c + down] + w[3] * s[c + down + 3];
        out[c] = static_cast<std::uint8_t>(std::lround(v));
      }
    }
  }
  return r.out;
}

}  // namespace visforce
