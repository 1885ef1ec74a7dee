// Eye-in-hand pinhole camera: the image (4), its rate (6) and the virtual image (7).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include "finite_difference.hpp"
#include "visforce/core/arm.hpp"
#include "visforce/core/camera.hpp"
#include "visforce/core/target.hpp"

namespace visforce {
namespace {

void expect_invalid(const CameraParameters& p, const std::string& name) {
  try {
    Camera camera(p);
    ADD_FAILURE() << "no exception for " << name;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
  }
}

TEST(CameraImage, HandComputedCaseWithRotatedCamera) {
  const Camera camera(CameraParameters{});  // λ = 1000 px, z_wo = 0.5 m: λ / z_wo = 2000 px/m
  EXPECT_EQ(camera.scale(), 2000.0);
  // θ = π/2: Rᵀ maps (a, b) to (b, −a). p_wo − p_wc = (0.2, −0.1) m, so f = 2000 (−0.1, −0.2).
  const Vec2 f = camera.image(std::numbers::pi / 2, Vec2(0.1, 0.2), Vec2(0.3, 0.1));
  // cos(π/2) ≈ 6e-17 enters multiplied by 2000 · 0.2: an error ~1e-13 px, so 1e-9 px.
  EXPECT_NEAR(f[0], -200.0, 1e-9);
  EXPECT_NEAR(f[1], -400.0, 1e-9);
}

TEST(CameraImage, HandComputedCaseAtPaperInitialPose) {
  // Sec. IV-A: camera at (0.3, 0.3) with θ = 0, target at (0.3, 0.145): f = (0, −310) px.
  const Camera camera(CameraParameters{});
  const Vec2 f = camera.image(0.0, Vec2(0.3, 0.3), Vec2(0.3, 0.145));
  // 0.145 − 0.3 is not exact in binary: a few ulps of 0.155 times 2000, ~1e-13 px.
  EXPECT_NEAR(f[0], 0.0, 1e-9);
  EXPECT_NEAR(f[1], -310.0, 1e-9);
}

TEST(CameraImage, VirtualImageIsScaledWorldOffset) {
  // conventions.md: c = R(θ) f = (λ / z_wo)(p_wo − p_wc), whatever θ.
  const Camera camera(CameraParameters{800.0, 0.7, std::nullopt});
  std::mt19937 gen(41);
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi), pos(-1.0, 1.0);
  for (int i = 0; i < 100; ++i) {
    const double theta = angle(gen);
    const Vec2 p_wc(pos(gen), pos(gen)), p_wo(pos(gen), pos(gen));
    const Vec2 c = Camera::virtual_image(theta, camera.image(theta, p_wc, p_wo));
    // |c| <= 800 / 0.7 · 2.9 ≈ 3300 px; two rotations add a few ulps: 1e-10 px.
    EXPECT_LT((c - camera.scale() * (p_wo - p_wc)).cwiseAbs().maxCoeff(), 1e-10);
  }
}

TEST(CameraImage, ImageRateMatchesFiniteDifferenceAlongMovingArmAndTarget) {
  const TwoLinkArm arm(ArmParameters{});
  const Camera camera(CameraParameters{});
  TargetMotion target;
  target.kind = TargetMotionKind::sine;
  target.position = Vec2(0.3, 0.145);
  target.amplitude = Vec2(0.04, 0.08);  // moves along both axes
  target.frequency = 0.7;

  std::mt19937 gen(42);
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi), rate(-2.0, 2.0),
      time(0.0, 3.0);
  for (int i = 0; i < 100; ++i) {
    const Vec2 q0(angle(gen), angle(gen)), dq0(rate(gen), rate(gen)), ddq(rate(gen), rate(gen));
    const double t0 = time(gen);
    // Joint trajectory q(t) = q0 + (t − t0) dq0 + ½ (t − t0)² ddq: θ̇ varies along it.
    auto q_at = [&](double t) { return Vec2(q0 + (t - t0) * dq0 + 0.5 * (t - t0) * (t - t0) * ddq); };
    auto image_at = [&](double t) {
      const Vec2 q = q_at(t);
      return camera.image(q[0] + q[1], arm.end_effector(q), target.position_at(t));
    };
    const Vec2 f = image_at(t0);
    const Vec2 df = camera.image_rate(q0[0] + q0[1], dq0[0] + dq0[1], f, arm.jacobian(q0) * dq0,
                                      target.velocity_at(t0));
    // |f| <= 2000 px/m · 1 m: FD rounding ~2e-16 · 2000 / 1e-6 ≈ 5e-7 px/s; 1e-5 px/s against
    // rates of O(1e3) px/s.
    EXPECT_LT((df - fd::derivative(image_at, t0)).cwiseAbs().maxCoeff(), 1e-5);
  }
}

TEST(CameraImage, InImageWithoutImageSizeIsAlwaysTrue) {
  const Camera camera(CameraParameters{});
  EXPECT_TRUE(camera.in_image(Vec2(0.0, 0.0)));
  EXPECT_TRUE(camera.in_image(Vec2(1e9, -1e9)));
}

TEST(CameraImage, InImageWithImageSizeChecksBothHalfSides) {
  CameraParameters p;
  p.image_size = std::array<double, 2>{640.0, 480.0};  // principal point at the centre
  const Camera camera(p);
  EXPECT_TRUE(camera.in_image(Vec2(0.0, 0.0)));
  EXPECT_TRUE(camera.in_image(Vec2(320.0, -240.0)));  // on the border counts as inside
  EXPECT_TRUE(camera.in_image(Vec2(-319.9, 239.9)));
  EXPECT_FALSE(camera.in_image(Vec2(320.1, 0.0)));
  EXPECT_FALSE(camera.in_image(Vec2(-320.1, 0.0)));
  EXPECT_FALSE(camera.in_image(Vec2(0.0, 240.1)));
  EXPECT_FALSE(camera.in_image(Vec2(0.0, -240.1)));
  EXPECT_FALSE(camera.in_image(Vec2(300.0, 300.0)));  // inside in x, outside in y
}

TEST(CameraValidation, ConstructorRejectsBadFocalLengthDepthAndImageSize) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (double v : {0.0, -1.0, nan, inf}) {
    CameraParameters p;
    p.focal_length = v;
    expect_invalid(p, "camera.focal_length");
    p = CameraParameters{};
    p.depth = v;
    expect_invalid(p, "camera.depth");
    p = CameraParameters{};
    p.image_size = std::array<double, 2>{v, 480.0};
    expect_invalid(p, "camera.image_size[0]");
    p.image_size = std::array<double, 2>{640.0, v};
    expect_invalid(p, "camera.image_size[1]");
  }
  EXPECT_NO_THROW(Camera(CameraParameters{}));
}

}  // namespace
}  // namespace visforce
