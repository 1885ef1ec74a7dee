<?xml version="1.0"?>
<!-- The paper's two-link planar arm (Sec. II, eqs. (1)-(5)) with visforce's parameters: those of
     ArmParameters' defaults (include/visforce/core/arm.hpp). The paper gives no link lengths, masses
     or inertias (docs/paper-notes.md, item 9); visforce's are two uniform rods of 0.3 m and 1 kg.
     Conventions (docs/conventions.md, docs/robot-model.md): base_link is the world frame Σ_w; both
     joint axes are Z_w, each link lies along the X axis of its frame, the arm moves in the X_w-Y_w
     plane; q1 is measured from X_w, q2 relative to link 1. Gravity is not part of a URDF: give it to
     RobotDescription::gravity in Σ_w, (0, -9.81, 0) for the paper's vertical plane.
     Loaded as base base_link, tip link2, tool tool, camera camera_optical. -->
<robot name="two_link">
  <!-- MuJoCo (2.2.2) compiles this file too; the <mujoco> element is its URDF extension (urdfdom
       ignores it), as in models/panda.urdf (docs/models.md): fusestatic="false" keeps the fixed links
       (tool, camera_optical) as bodies of their own, so that their frames can be read;
       inertiafromgeom="false" takes the inertials below; balanceinertia="false" refuses a tensor that
       breaks A + B >= C rather than change it. The MuJoCo plant of a URDF arm sets the same itself
       (docs/mujoco-plant.md, "URDF arms"). -->
  <mujoco>
    <compiler fusestatic="false" inertiafromgeom="false" balanceinertia="false"/>
  </mujoco>

  <link name="base_link"/>

  <!-- q1: about Z_w at the origin (TwoLinkArm: p_wc = l1 (c1, s1) + l2 (c12, s12)). Continuous: the
       paper's arm has no joint limits. -->
  <joint name="q1" type="continuous">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link1">
    <!-- m1 = 1 kg (ArmParameters::masses); the centre of mass at lc1 = l1/2 = 0.15 m along the link
         (ArmParameters::com: a uniform rod); I1 = m1 l1^2 / 12 = 0.0075 kg m^2 about it
         (ArmParameters::inertia). Only izz acts in the plane; ixx = iyy = izz as in the MJCF export's
         diaginertia (src/mujoco/mjcf.cpp), so that MuJoCo's model of this file is the same body. -->
    <inertial>
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.0075" ixy="0" ixz="0" iyy="0.0075" iyz="0" izz="0.0075"/>
    </inertial>
  </link>

  <!-- q2: about Z at the end of link 1, l1 = 0.3 m (ArmParameters::lengths). -->
  <joint name="q2" type="continuous">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link2">
    <!-- m2 = 1 kg, lc2 = l2/2 = 0.15 m, I2 = m2 l2^2 / 12 = 0.0075 kg m^2: as link 1. -->
    <inertial>
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.0075" ixy="0" ixz="0" iyy="0.0075" iyz="0" izz="0.0075"/>
    </inertial>
  </link>

  <!-- The end-effector at l2 = 0.3 m along link 2: the contact point, the force sensor and the camera
       (docs/conventions.md). The tool frame keeps link 2's axes: x along the link. -->
  <joint name="tool_joint" type="fixed">
    <parent link="link2"/>
    <child link="tool"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tool"/>

  <!-- The camera's optical frame (z along the optical axis, x right and y down in the image): the
       camera looks along -Z_w at the target plane z_wo below it (src/mujoco/mjcf.cpp), and the paper's
       image f = (lambda/z_wo) R^T(theta) (p_wo - p_wc) of (4) has f_x along the link and f_y along
       the link's normal in the plane, with f_y up in the image (Camera::pixel: v = c_v - f_y). So the
       optical x is the tool's x, the optical y the tool's -y and the optical z the tool's -z: a turn
       of pi about x, rpy = (pi, 0, 0); then f = (x_c, -y_c) (lambda / z_c) of the target's optical
       coordinates (tests/robot/test_robot_model.cpp checks it). -->
  <joint name="camera_joint" type="fixed">
    <parent link="tool"/>
    <child link="camera_optical"/>
    <origin xyz="0 0 0" rpy="3.141592653589793 0 0"/>
  </joint>
  <link name="camera_optical"/>
</robot>
