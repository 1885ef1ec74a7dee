# The paper's L2-gain experiment (Sec. IV-B, Gain A) on the redundant planar arm from URDF
# (docs/planar-chain.md): x(0) = 0 and the target moving along Y_w at 0.05 m/s for 2 s.
# q(0) = (pi/2, -pi/2, 0), the paper's pose with link 3 along link 2, puts the tool and the camera at
# (0.4, 0.3) m: the wall surface 0.09 m beyond it gives F_x(0) = 18 N = F_dx, the target there
# c_ey(0) = 0, and q̇(0) = 0 gives xi(0) = 0.
# Gain A's task gains and output weights, with K_xi and K_p one entry per joint.
name: three_link_l2_gain
arm:
  urdf: ../models/three_link_planar.urdf
  base: base_link
  tip: link3
  tool: tool
  camera: camera_optical
  gravity: 9.81
wall:
  stiffness: [200.0, 0.0]
  rest_point: [0.49, 0.0]
target:
  motion: line
  position: [0.4, 0.3]
  velocity: [0.0, 0.05]
  interval: [0.0, 2.0]
controller:
  desired_force: 18.0
  K_xi: [5.0, 5.0, 5.0]
  K_p: [80.0, 40.0, 20.0]
  K_Fc: [0.5, 0.015]
initial:
  q: [1.5707963267948966, -1.5707963267948966, 0.0]
simulation:
  duration: 5.0
  output_rate: 1000
analysis:
  eps_xi: [2.0, 2.0, 2.0]
  eps_s: [0.25, 0.01]
  # Theorem 2's gamma: above the sample's gamma_min, 0.713 (visforce certify measures it).
  gamma: 0.75
  # Where certify checks Theorem 2: 4096 configurations drawn (seeded) from the run's path
  # (q1 in [1.53, 1.58], q2 in [-1.58, -1.29], q3 in [0, 0.06]) with a margin of about 0.1 rad.
  region:
    joints: [[1.43, 1.68], [-1.68, -1.19], [-0.1, 0.16]]
    samples: 4096
