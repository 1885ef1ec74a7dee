#pragma once
// What the eye-in-hand camera sees, rendered by MuJoCo's offscreen renderer: the scene of the
// scenario's MJCF (mjcf_text: the arm, the wall, the target disc on its plane, a plain background,
// lights; for a URDF arm, arm.urdf, the chain's MJCF with its camera on the URDF's camera frame)
// posed from a joint vector and the target's position, so that rendering never changes the plant's
// dynamics (its own mjModel and mjData). With camera.distortion the ideal frame is remapped through
// the lens. docs/vision.md.
#include <memory>

#include <Eigen/Core>

#include "visforce/core/types.hpp"
#include "visforce/sim/scenario.hpp"
#include "visforce/vision/gl_context.hpp"
#include "visforce/vision/image.hpp"

namespace visforce {

class SceneRenderer {
 public:
  /// The scene of `scenario` at camera.image_size (kDefaultRenderedImageSize when absent), λ and
  /// the principal point at the image centre. Throws RenderingUnavailable when no GL context can
  /// be made, std::invalid_argument for a scenario it cannot render.
  explicit SceneRenderer(const Scenario& scenario, GlBackend backend = gl_backend_from_environment());
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  int width() const;
  int height() const;
  const GlContext& context() const;

  /// The arm's joints: the entries render() takes in q (2, or arm.urdf's n).
  int dof() const;

  /// Poses the scene (q → qpos, p_wo → the target's mocap body at depth z_wo, mj_kinematics),
  /// renders the eye-in-hand view, reads it back and applies the lens. The image stays valid until
  /// the next call. Allocates nothing after the first call; never throws. q has dof() entries.
  const RgbImage& render(const Eigen::Ref<const Eigen::VectorXd>& q, const Vec2& p_wo) noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace visforce
