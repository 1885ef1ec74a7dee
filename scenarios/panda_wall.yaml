# The Franka Emika Panda (models/panda.urdf) pressing 10 N on a vertical wall in front of it while its
# flange camera keeps a target on the wall centred, the target moving along a line on the wall: the
# three-dimensional task of docs/three-d.md.
# q(0) puts the flange's optical axis 0.07 rad below the wall's normal and rolled 0.1 rad about it
# (tests/spatial/ and docs/three-d.md give the numbers): every orientation error starts away from
# zero. The tool is then at x = 0.584382 m: the wall's surface at x = 0.583382 m puts it 1 mm into
# the wall, F(0) = 5 N of the desired 10 N.
name: panda_wall
arm:
  urdf: ../models/panda.urdf
  base: panda_link0
  tip: panda_link8
  tool: panda_tool
  camera: panda_camera
  gravity: 9.81
task:
  space: spatial
  wall:
    normal: [-1.0, 0.0, 0.0]
    point: [0.583382, 0.0, 0.87]
    stiffness: 5000.0
    contact: unilateral
  # The virtual image's x axis up the wall (Z_w), its y axis along -Y_w.
  image_x: [0.0, 0.0, 1.0]
  focal_length: 1000.0
  desired_force: 10.0
target:
  motion: line
  position: [0.0, 0.0]
  velocity: [0.0, 0.04]
  interval: [1.0, 3.0]
# Gains under which the tool keeps its contact and every torque stays below the Panda's limits (87 and
# 12 N m): its largest is 33 N m, on joint 3. The force's share of V is small at these gains
# ((k_F/2k_e) s_F^2), so its error decays slowly with the orientation's (docs/three-d.md, "Runs").
controller:
  K_xi: [5.0, 5.0, 5.0, 5.0, 5.0, 5.0, 5.0]
  K_p: [5.0, 5.0, 5.0, 5.0, 5.0, 5.0, 5.0]
  k_F: 0.01
  K_c: [0.01, 0.01]
  k_R: 1.0
initial:
  q: [0.0, -0.3, 0.0, -1.9, 0.0, 3.1, 0.1]
simulation:
  duration: 10.0
  output_rate: 200
# Theorem 2's weights: small on the force and the image, whose rows of K_Fc J_y K_p J_y^T K_Fc are
# small at these gains, so that Q - eps^T eps / 2 stays positive definite. Along the run gamma_min is
# 3.59; over the joint box around the runs (visforce certify) the search finds P(10) below 0 and
# P(20) nowhere.
analysis:
  eps_xi: [0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5]
  eps_s: [0.001, 0.001, 0.001, 0.1, 0.1, 0.1]
  gamma: 20.0
