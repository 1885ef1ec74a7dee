# Sec. IV-B of the paper, Gain A: L2-gain performance with a target moving parallel to Y_w.
# x(0) = 0: the wall surface at x0 = 0.3 + 18/200 = 0.39 m makes F_x(0) = 18 N = F_dx, the target
# at the end-effector's (0.3, 0.3) m makes c_ey(0) = 0, and q̇(0) = 0 makes ξ(0) = 0.
name: paper_l2_gain_a
wall:
  stiffness: [200.0, 0.0]
  rest_point: [0.39, 0.0]
target:
  motion: line
  position: [0.3, 0.3]
  velocity: [0.0, 0.05]
  interval: [0.0, 2.0]
controller:
  desired_force: 18.0
  K_xi: [5.0, 5.0]
  K_p: [80.0, 40.0]
  K_Fc: [0.5, 0.015]
  target_velocity: known
initial:
  q: [1.5707963267948966, -1.5707963267948966]
simulation:
  duration: 5.0
  output_rate: 1000
analysis:
  eps_xi: [2.0, 2.0]
  eps_s: [0.25, 0.01]
  gamma: 5.54
  # Where certify checks Theorem 2: the run's path (q1 in [1.51, 1.57], q2 in [-1.57, -1.17])
  # with a margin of about 0.1 rad, on a 0.005 rad grid.
  region:
    q1: [1.4, 1.7]
    q2: [-1.7, -1.05]
    n: [61, 131]
