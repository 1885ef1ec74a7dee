#pragma once
// Pictures of the three-dimensional scene (docs/three-d.md, "Pictures"), rendered by MuJoCo's
// offscreen renderer from the scenario's scene (spatial_scene_mjcf: the plant's MJCF with the arm's
// links drawn as capsules) in a model and data of its own, posed from a joint vector and the target's
// point: from the flange camera (the eye-in-hand view, at λ), or from outside, where the arm, the
// wall and the target are all in the picture.
#include <memory>

#include <Eigen/Core>

#include "visforce/spatial/spatial_scenario.hpp"
#include "visforce/vision/gl_context.hpp"
#include "visforce/vision/image.hpp"

namespace visforce {

enum class SpatialView {
  eye_in_hand,  ///< the MJCF's camera on the optical frame, its vertical field of view from λ
  outside,      ///< a free camera beside the arm, on the wall's free side, looking down 20°
};

class SpatialSceneRenderer {
 public:
  /// A width × height picture (16 … 4096 px each). Throws RenderingUnavailable when no GL context
  /// can be made, std::invalid_argument for a size out of range or a URDF MuJoCo cannot model.
  SpatialSceneRenderer(const SpatialScenario& scenario, SpatialView view, int width, int height,
                       GlBackend backend = gl_backend_from_environment());
  ~SpatialSceneRenderer();
  SpatialSceneRenderer(const SpatialSceneRenderer&) = delete;
  SpatialSceneRenderer& operator=(const SpatialSceneRenderer&) = delete;

  int width() const;
  int height() const;
  int dof() const;
  const GlContext& context() const;

  /// Poses the scene (q → qpos, the target disc's face at p_o in Σ_w, mj_kinematics), renders it and
  /// reads it back, rows from the top. The image stays valid until the next call. Allocates nothing
  /// after the first call; never throws. q has dof() entries.
  const RgbImage& render(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Vector3d& p_o) noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace visforce
