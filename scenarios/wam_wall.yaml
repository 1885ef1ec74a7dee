# A Barrett WAM nobody here wrote (Debian's dart-doc ships its URDF) pressing 10 N on a vertical wall
# in front of it while a camera on its flange keeps a target on the wall centred, the target moving
# along a line on the wall: the three-dimensional task of docs/three-d.md on a second 7-DOF arm.
# The URDF has no tool or camera frame: a 12 cm probe along the flange's z (tool_offset) and a
# camera 6 cm off its axis and 8 cm behind its tip, looking along it (camera_offset).
# q(0) puts the optical axis 0.08 rad below the wall's normal; image_x along -Y_w makes the image
# start rolled 0.42 rad from the virtual image's axes. The tool is then at x = 0.700577 m: the wall's
# surface at x = 0.699577 m puts it 1 mm into the wall, F(0) = 5 N of the desired 10 N.
# The URDF's effort limits (1.8 N m for the shoulder, 0.174 N m for the wrist) are not the WAM's:
# the report's torque-limit verdict against them says nothing of the real arm.
name: wam_wall
arm:
  urdf: /usr/share/doc/dart/data/urdf/wam/wam.urdf
  base: /wam_base
  tip: /wam7
  tool: /wam7
  camera: /wam7
  gravity: 9.81
  tool_offset: {xyz: [0.0, 0.0, 0.12]}
  camera_offset: {xyz: [0.06, 0.0, 0.04]}
task:
  space: spatial
  wall:
    normal: [-1.0, 0.0, 0.0]
    point: [0.699577, 0.085, 0.597]
    stiffness: 5000.0
    contact: unilateral
  image_x: [0.0, -1.0, 0.0]
  focal_length: 1000.0
  desired_force: 10.0
target:
  motion: line
  position: [0.0, 0.0]
  velocity: [0.0, 0.04]
  interval: [1.0, 3.0]
# The panda's gains, but K_xi small on the wrist: its links are light (M's wrist entries are small),
# and K_xi / M there made the loop stiff (200000 dopri5 steps for 10 s against 11000).
controller:
  K_xi: [5.0, 5.0, 5.0, 5.0, 0.5, 0.5, 0.1]
  K_p: [5.0, 5.0, 5.0, 5.0, 5.0, 5.0, 5.0]
  k_F: 0.01
  K_c: [0.01, 0.01]
  k_R: 1.0
initial:
  q: [0.0, 0.25, 0.0, 2.4, 0.0, -1.0, -1.15]
simulation:
  duration: 10.0
  output_rate: 200
# eps_xi below sqrt(2 K_xi) on every joint, so that Q - eps^T eps / 2 can be positive definite.
analysis:
  eps_xi: [0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.2]
  eps_s: [0.001, 0.001, 0.001, 0.1, 0.1, 0.1]
  # Along the run gamma_min is 1.57; over the box around the runs the search finds P(2) below 0 and
  # P(4) nowhere (visforce certify).
  gamma: 4.0
