// The rendered scene: what the eye-in-hand camera sees, in the pixel convention (Camera::pixel),
// rendered the same way every time and without allocating per frame.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "allocation_counter.hpp"
#include "vision/vision_fixture.hpp"
#include "visforce/config.hpp"
#include "visforce/core/camera.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/vision/scene_renderer.hpp"

namespace {

using namespace visforce;
using vision_test::pose;
using vision_test::Pose;
using vision_test::scenario;

// The centroid of the pixels redder than the background by half the disc's contrast, by plain
// summation: an independent check of where the disc lands, not the detector.
Vec2 red_centroid(const RgbImage& im, double* count = nullptr) {
  double n = 0, su = 0, sv = 0;
  for (int v = 0; v < im.height; ++v) {
    for (int u = 0; u < im.width; ++u) {
      const std::uint8_t* p = im.pixel(u, v);
      if (p[0] > 200 && p[1] < 110) {
        n += 1;
        su += u;
        sv += v;
      }
    }
  }
  if (count) *count = n;
  return {su / n, sv / n};
}

TEST(SceneRenderer, TheDiscLandsWhereThePixelConventionPutsIt) {
  const Scenario sc = scenario();
  SceneRenderer renderer(sc);
  const Camera camera(sc.plant.camera);
  ASSERT_EQ(renderer.width(), 640);
  ASSERT_EQ(renderer.height(), 480);
  // +f_x is +u and +f_y is −v, at θ = 0 and rotated; the binary centroid of a 20 px disc is
  // within 0.1 px of its centre by symmetry, pixelisation aside: 0.3 px leaves room for that.
  for (const Vec2& f : {Vec2(0, 0), Vec2(-150, 0), Vec2(0, 100), Vec2(-120, -90)}) {
    for (const Vec2& q : {sc.q0, Vec2(1.5, -1.2)}) {
      const Pose p = pose(sc, q, f);
      double n = 0;
      const Vec2 c = red_centroid(renderer.render(p.q, p.p_wo), &n);
      const Vec2 expected = camera.pixel(p.f);
      EXPECT_NEAR(c[0], expected[0], 0.3) << "f = " << f.transpose() << ", q = " << q.transpose();
      EXPECT_NEAR(c[1], expected[1], 0.3) << "f = " << f.transpose() << ", q = " << q.transpose();
      // The disc's area π (λ r / z_wo)² = π 20² px², to its rim's pixelisation (2π · 20 px · 0.5).
      EXPECT_NEAR(n, M_PI * 400.0, 2 * M_PI * 20 * 0.5);
    }
  }
}

TEST(SceneRenderer, TheSamePoseGivesTheSameBytes) {
  const Scenario sc = scenario();
  SceneRenderer renderer(sc);
  const Pose a = pose(sc, sc.q0, Vec2(-40, 25)), b = pose(sc, Vec2(1.45, -1.3), Vec2(60, -80));
  const RgbImage first = renderer.render(a.q, a.p_wo);
  renderer.render(b.q, b.p_wo);
  EXPECT_EQ(renderer.render(a.q, a.p_wo).data, first.data);
  SceneRenderer other(sc);
  EXPECT_EQ(other.render(a.q, a.p_wo).data, first.data);
}

TEST(SceneRenderer, TheImageSizeAndFocalLengthAreTheScenarios) {
  Scenario sc = scenario();
  sc.plant.camera.image_size = std::array<double, 2>{320, 240};
  sc.plant.camera.focal_length = 500;
  SceneRenderer renderer(sc);
  const Camera camera(sc.plant.camera);
  EXPECT_EQ(renderer.width(), 320);
  EXPECT_EQ(renderer.height(), 240);
  const Pose p = pose(sc, sc.q0, Vec2(-60, 40));
  double n = 0;
  const Vec2 c = red_centroid(renderer.render(p.q, p.p_wo), &n);
  const Vec2 expected = camera.pixel(p.f);
  EXPECT_NEAR(c[0], expected[0], 0.3);
  EXPECT_NEAR(c[1], expected[1], 0.3);
  EXPECT_NEAR(n, M_PI * 100.0, 2 * M_PI * 10 * 0.5);  // radius λ r / z = 10 px
}

TEST(SceneRenderer, RenderingAllocatesNothingAfterTheFirstFrame) {
  for (const LensDistortion& lens : {LensDistortion{}, LensDistortion{-0.2, 0.05, 0.001, -0.001, 0}}) {
    Scenario sc = scenario();
    sc.vision.distortion = lens;
    SceneRenderer renderer(sc);
    const Pose a = pose(sc, sc.q0, Vec2(10, 20));
    renderer.render(a.q, a.p_wo);
    long n = 0;
    {
      AllocationCounter counter;
      for (int i = 0; i < 5; ++i) {
        const Pose p = pose(sc, Vec2(1.5 + 0.01 * i, -1.4), Vec2(-30.0 * i, 12.0 * i));
        renderer.render(p.q, p.p_wo);
      }
      n = counter.count();
    }
    EXPECT_EQ(n, 0) << (lens[0] != 0 ? "with" : "without") << " distortion";
  }
}

#if VISFORCE_HAS_URDF
// A URDF arm's scene (the chain's MJCF) is posed from its n joints and renders without allocating
// either.
TEST(SceneRenderer, AUrdfArmsSceneAllocatesNothingAfterTheFirstFrame) {
  Scenario sc = load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/three_link_planar.yaml");
  sc.plant.camera.image_size = kDefaultRenderedImageSize;
  SceneRenderer renderer(sc);
  ASSERT_EQ(renderer.dof(), 3);
  Eigen::VectorXd q = sc.urdf_arm->q0;
  renderer.render(q, sc.plant.target.position);
  long n = 0;
  {
    AllocationCounter counter;
    for (int i = 0; i < 5; ++i) {
      q[2] += 0.01;
      renderer.render(q, sc.plant.target.position + Vec2(0, 0.002 * i));
    }
    n = counter.count();
  }
  EXPECT_EQ(n, 0);
}
#endif

TEST(SceneRenderer, AnUnknownBackendIsRefusedByName) {
  ::setenv("VISFORCE_GL", "vulkan", 1);
  try {
    gl_backend_from_environment();
    ADD_FAILURE() << "VISFORCE_GL = vulkan was accepted";
  } catch (const RenderingUnavailable& e) {
    EXPECT_NE(std::string(e.what()).find("VISFORCE_GL = vulkan: must be egl or osmesa"), std::string::npos) << e.what();
  }
  ::unsetenv("VISFORCE_GL");
  EXPECT_EQ(gl_backend_from_environment(), GlBackend::egl);
}

TEST(SceneRenderer, OneProcessRendersWithOneBackend) {
  const Scenario sc = scenario();
  SceneRenderer first(sc, GlBackend::egl);
  try {
    SceneRenderer other(sc, GlBackend::osmesa);
    ADD_FAILURE() << "an OSMesa context was made after an EGL one";
  } catch (const RenderingUnavailable& e) {
    EXPECT_NE(std::string(e.what()).find("already renders with egl, not osmesa"), std::string::npos) << e.what();
  }
  SceneRenderer second(sc, GlBackend::egl);  // the same backend again is fine
  EXPECT_EQ(second.context().backend(), GlBackend::egl);
}

}  // namespace
