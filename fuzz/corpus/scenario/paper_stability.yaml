# Sec. IV-A of the paper: stability with a static target.
# Wall surface at x0 = 0.3 m and target at y = 0.145 m give F_ex(0) = -18 N and c_ey(0) = -310 px
# with q(0) = (pi/2, -pi/2), which puts the end-effector at (0.3, 0.3) m.
name: paper_stability
arm:
  lengths: [0.3, 0.3]
  masses: [1.0, 1.0]
camera:
  focal_length: 1000.0
  depth: 0.5
wall:
  stiffness: [200.0, 0.0]
  rest_point: [0.3, 0.0]
  contact: bilateral
target:
  motion: static
  position: [0.3, 0.145]
controller:
  desired_force: 18.0
  desired_image: 0.0
  K_xi: [0.1, 0.1]
  K_p: [1.0, 0.1]
  K_Fc: [10.0, 0.1]
  target_velocity: known
initial:
  q: [1.5707963267948966, -1.5707963267948966]
  dq: [0.0, 0.0]
simulation:
  duration: 10.0
  output_rate: 1000
  integrator: dopri5
  rtol: 1.0e-9
  atol: 1.0e-12
