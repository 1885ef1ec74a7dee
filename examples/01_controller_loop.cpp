// The passivity-based controller (19), (26) in a hand-written control loop, the way it would run
// on a robot: every period, read the sensors (q, q̇, the contact force, the image of the target),
// update the controller, apply τ. Here the "robot" is the two-link arm (3) pushing on the wall (8)
// with the camera (4) looking at a static target, integrated by this file; the setting is the
// paper's Sec. IV-A (scenarios/paper_stability.yaml). Needs visforce::core alone, that is Eigen.
#include <cmath>
#include <cstdio>
#include <numbers>

#include "visforce/core/arm.hpp"
#include "visforce/core/camera.hpp"
#include "visforce/core/controller.hpp"
#include "visforce/core/target.hpp"
#include "visforce/core/wall.hpp"

namespace {

using visforce::Vec2;

// The simulated robot and its sensors.
struct Robot {
  visforce::TwoLinkArm arm;
  visforce::Wall wall;
  visforce::Camera camera;
  visforce::TargetMotion target;
  Vec2 q, dq;
  double t = 0;

  visforce::Measurement read_sensors() const {
    const Vec2 p_wc = arm.end_effector(q);
    const double theta = q[0] + q[1];
    return {t, q, dq, wall.force(p_wc), camera.image(theta, p_wc, target.position_at(t))};
  }

  // Holds τ for `period` (a zero-order hold, as a torque interface does) and integrates (3) with
  // semi-implicit Euler steps: q̇ first, then q with the new q̇. The wall pushes back at every step.
  void apply(const Vec2& tau, double period, int steps) {
    const double h = period / steps;
    for (int i = 0; i < steps; ++i) {
      const Vec2 F = wall.force(arm.end_effector(q));
      const Vec2 ddq = arm.forward_dynamics(q, dq, tau + arm.jacobian(q).transpose() * F);
      dq += h * ddq;
      q += h * dq;
      t += h;
    }
  }
};

// The image error c_y − c_dy: the virtual image (7) of the target, along the wall.
double image_error(const visforce::Measurement& m, double desired_image) {
  return visforce::Camera::virtual_image(m.q[0] + m.q[1], m.f)[1] - desired_image;
}

}  // namespace

int main() {
  visforce::ArmParameters arm;  // l = 0.3 m, m = 1 kg, horizontal plane
  visforce::WallParameters wall;
  wall.stiffness = {200.0, 0.0};  // k_ex [N/m]
  wall.rest_point = {0.3, 0.0};   // surface at x0 = 0.3 m
  visforce::CameraParameters camera;
  camera.focal_length = 1000.0;  // λ [px]
  camera.depth = 0.5;            // z_wo [m]
  visforce::TargetMotion target;
  target.position = {0.3, 0.145};

  // The controller's own model of the robot (here exact) and its gains.
  visforce::ControllerParameters p;
  p.arm = arm;
  p.k_ex = wall.stiffness[0];
  p.camera = camera;
  p.desired_force = 18.0;  // F_dx [N]
  p.desired_image = 0.0;   // c_dy [px]
  p.K_xi = {0.1, 0.1};
  p.K_p = {1.0, 0.1};
  p.K_Fc = {10.0, 0.1};
  // A robot does not measure the target's velocity (Remark 1); the target is static anyway.
  p.target_velocity = visforce::TargetVelocity::unknown;
  const visforce::PassivityController controller(p);

  // Touching the wall's surface with no force: end-effector at (0.3, 0.3) m.
  Robot robot{visforce::TwoLinkArm(arm), visforce::Wall(wall), visforce::Camera(camera), target,
              Vec2(std::numbers::pi / 2, -std::numbers::pi / 2), Vec2::Zero()};

  const double period = 1e-3;  // a 1 kHz control loop
  const int ticks = 10000;     // 10 s
  visforce::ControllerOutput out;
  const visforce::Measurement first = robot.read_sensors();
  std::printf("%6s %12s %12s %12s %12s\n", "t [s]", "Fx [N]", "c_y [px]", "tau1 [N m]", "tau2 [N m]");
  for (int k = 0; k <= ticks; ++k) {
    const visforce::Measurement m = robot.read_sensors();
    controller.update(m, out);
    if (k % 1000 == 0) {
      std::printf("%6.1f %12.6f %12.6f %12.6f %12.6f\n", m.t, m.F[0], image_error(m, p.desired_image),
                  out.tau[0], out.tau[1]);
    }
    if (k < ticks) robot.apply(out.tau, period, 10);
  }
  const visforce::Measurement last = robot.read_sensors();
  std::printf("desired_force %.17g\n", p.desired_force);
  std::printf("initial_force %.17g\n", first.F[0]);
  std::printf("final_force %.17g\n", last.F[0]);
  std::printf("initial_image_error %.17g\n", image_error(first, p.desired_image));
  std::printf("final_image_error %.17g\n", image_error(last, p.desired_image));
  return 0;
}
