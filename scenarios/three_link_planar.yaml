# The paper's loop on a redundant planar arm from URDF (docs/planar-chain.md): models/three_link_planar.urdf
# in the paper's vertical plane, pushing 18 N on the wall while it centres a static target. Its three
# joints see a two-dimensional task (force along X_w, image along Y_w), so one self-motion is left,
# which xi -> 0 stops wherever the start sends it.
# q(0) = (0.2, 1.0, -1.1) puts the tool at (0.534, 0.308) m, 6 mm into the wall (whose surface is at
# x0 = 0.54 m; 1.2 N), and the target 2 cm above the camera: F_ex(0) = -16.8 N and c_ey(0) = 40.8 px. The gains are the paper's
# stability gains for the task (K_Fc) with one K_p per joint; their first 0.2 s are as violent as on the
# two-link arm (docs/paper-notes.md, item 10).
name: three_link_planar
arm:
  urdf: ../models/three_link_planar.urdf
  base: base_link
  tip: link3
  tool: tool
  camera: camera_optical
  gravity: 9.81
camera:
  focal_length: 1000.0
  depth: 0.5
wall:
  stiffness: [200.0, 0.0]
  rest_point: [0.54, 0.0]
  contact: bilateral
target:
  motion: static
  position: [0.534, 0.328]
controller:
  desired_force: 18.0
  K_xi: [0.1, 0.1, 0.1]
  K_p: [1.0, 0.5, 0.2]
  K_Fc: [10.0, 0.1]
initial:
  q: [0.2, 1.0, -1.1]
  dq: [0.0, 0.0, 0.0]
simulation:
  duration: 10.0
  output_rate: 1000
