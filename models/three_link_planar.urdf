<?xml version="1.0"?>
<!-- A redundant planar arm: three revolute joints about Z_w, in the X_w-Y_w plane, with the two-link
     arm's conventions (models/two_link.urdf, docs/robot-model.md): base_link is Σ_w, each link lies
     along the X axis of its frame, gravity (not part of a URDF) goes to RobotDescription::gravity.
     Its numbers are a design of this file, not a real robot's: three uniform rods of lengths 0.3,
     0.25 and 0.15 m (0.7 m reach, near the two-link arm's 0.6 m), of aluminium-like linear density
     about 3.3 kg/m (masses 1.0, 0.8, 0.5 kg), each with its centre of mass at mid-length and
     I = m l^2 / 12 about it. The limits are plausible for a small arm of this size: +-170 deg at the
     shoulder, +-150 deg at the elbow and wrist (so that the links cannot fold onto each other),
     3 rad/s at every joint, and efforts 30, 15, 5 N m, above what holding the arm stretched out
     against gravity at 9.81 m/s^2 takes (about 7.9, 2.6 and 0.37 N m). Loaded as base base_link, tip link3, tool
     tool, camera camera_optical. -->
<robot name="three_link_planar">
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

  <joint name="q1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- +-170 deg = +-2.9671 rad -->
    <limit lower="-2.9671" upper="2.9671" velocity="3.0" effort="30.0"/>
  </joint>
  <link name="link1">
    <!-- l1 = 0.3 m, m1 = 1.0 kg, lc1 = 0.15 m, I1 = 1.0 * 0.3^2 / 12 = 0.0075 kg m^2 -->
    <inertial>
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.0075" ixy="0" ixz="0" iyy="0.0075" iyz="0" izz="0.0075"/>
    </inertial>
  </link>

  <joint name="q2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- +-150 deg = +-2.6180 rad -->
    <limit lower="-2.6180" upper="2.6180" velocity="3.0" effort="15.0"/>
  </joint>
  <link name="link2">
    <!-- l2 = 0.25 m, m2 = 0.8 kg, lc2 = 0.125 m, I2 = 0.8 * 0.25^2 / 12 = 0.0041667 kg m^2 (written to 16 digits) -->
    <inertial>
      <origin xyz="0.125 0 0" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.004166666666666667" ixy="0" ixz="0" iyy="0.004166666666666667" iyz="0" izz="0.004166666666666667"/>
    </inertial>
  </link>

  <joint name="q3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.25 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.6180" upper="2.6180" velocity="3.0" effort="5.0"/>
  </joint>
  <link name="link3">
    <!-- l3 = 0.15 m, m3 = 0.5 kg, lc3 = 0.075 m, I3 = 0.5 * 0.15^2 / 12 = 0.0009375 kg m^2 -->
    <inertial>
      <origin xyz="0.075 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0009375" ixy="0" ixz="0" iyy="0.0009375" iyz="0" izz="0.0009375"/>
    </inertial>
  </link>

  <!-- The end-effector at l3 = 0.15 m along link 3: contact point and camera, as on the two-link arm. -->
  <joint name="tool_joint" type="fixed">
    <parent link="link3"/>
    <child link="tool"/>
    <origin xyz="0.15 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tool"/>

  <!-- The optical frame: a turn of pi about the tool's x, as in models/two_link.urdf (which says why). -->
  <joint name="camera_joint" type="fixed">
    <parent link="tool"/>
    <child link="camera_optical"/>
    <origin xyz="0 0 0" rpy="3.141592653589793 0 0"/>
  </joint>
  <link name="camera_optical"/>
</robot>
