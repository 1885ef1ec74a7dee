# The Franka Emika Panda (models/panda.urdf) pressing 10 N on a vertical wall in front of it while its
# flange camera keeps a target on the wall centred, the target moving along a line, then a circle, on the wall: the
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
# The target rests for 1 s, runs 8 cm along the line at 4 cm/s, and turns once around a circle of 3 cm
# radius that leaves the line tangentially at the same speed (its centre 3 cm up the wall from the
# line's end, turning clockwise as the camera sees it: omega = -0.04 / 0.03 rad/s), back to the line's
# end at 7.71 s.
target:
  motion: path
  position: [0.0, 0.0]
  start: 1.0
  segments:
    - {motion: line, velocity: [0.0, 0.04], duration: 2.0}
    - {motion: circle, centre: [0.03, 0.0], angular_velocity: -1.3333333333333333, turns: 1}
  # The disc the rendered camera sees (camera.source: rendered): 4 mm, some 107 px across at the
  # camera's 7.5 cm, so that it stays inside a 640 x 480 picture while the image error lasts.
  appearance: {radius: 0.004}
# Gains under which the tool keeps its contact and every torque stays below the Panda's limits (87 and
# 12 N m): its largest is 31 N m, on joint 3. The force's share of V is small at these gains
# ((k_F/2k_e) s_F^2), so its error decays slowly with the orientation's (docs/three-d.md, "Runs"); at
# k_F = 0.01 the circle lifts the tool off the wall at 3.5 s.
controller:
  K_xi: [5.0, 5.0, 5.0, 5.0, 5.0, 5.0, 5.0]
  K_p: [5.0, 5.0, 5.0, 5.0, 5.0, 5.0, 5.0]
  k_F: 0.1
  K_c: [0.01, 0.01]
  k_R: 1.0
initial:
  q: [0.0, -0.3, 0.0, -1.9, 0.0, 3.1, 0.1]
simulation:
  duration: 10.0
  output_rate: 200
# Theorem 2's weights: small on the force and the image, whose rows of K_Fc J_y K_p J_y^T K_Fc are
# small at these gains, so that Q - eps^T eps / 2 stays positive definite. The box certify searches is
# the known loop's joint ranges over the run, 0.05 rad wider on each side (the default box, around
# both loops' runs, takes in the unknown loop's excursion after it loses the wall). Along the run
# gamma_min is 3.66; over the box the search finds P(20) nowhere below 0.
analysis:
  eps_xi: [0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5]
  eps_s: [0.001, 0.001, 0.001, 0.1, 0.1, 0.1]
  gamma: 20.0
  region:
    joints: [[-0.06, 0.38], [-0.35, -0.17], [-0.43, 0.05], [-1.96, -1.63], [-0.13, 0.17], [2.97, 3.25], [-0.27, 0.15]]
