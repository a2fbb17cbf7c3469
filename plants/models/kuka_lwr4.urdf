<?xml version="1.0"?>
<!-- KUKA LWR 4+ (7 revolute joints), the "true" arm of idlearn's KUKA study.
     docs/kuka_lwr4_model.md lists every value and its source.
     Kinematics, limits and most inertials: kuka-isir/rtt_lwr lwr_description/urdf/lwr.urdf.xacro
     (axis spacings agree with CentroEPiaggio/kuka-lwr, jkaniuka/kuka_lwr4plus_urdf, kjyv/FloBaRoID).
     Limits: CentroEPiaggio/kuka-lwr lwr_description. No friction here: joint friction belongs to the
     simulated plant only (ChainPlant::Params), the rigid-body model must not know it. -->
<robot name="kuka_lwr4">
  <!-- Base (1.2103 kg in the ISIR URDF), fixed to the world: its inertia does not enter the joint
       dynamics, so no <inertial> is given (the reader ignores the root link's inertia). -->
  <link name="lwr_link_0"/>
  <joint name="lwr_joint_1" type="revolute">
    <parent link="lwr_link_0"/>
    <child link="lwr_link_1"/>
    <origin xyz="0 0 0.102" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- +-170 deg, 110 deg/s, 176 N m -->
    <limit lower="-2.967060" upper="2.967060" velocity="1.919862" effort="176"/>
  </joint>
  <link name="lwr_link_1">
    <!-- ixx, iyy, izz, iyz: ISIR value divided by 10 (the source has 10x its mirror twin link 3, a typo) -->
    <inertial>
      <origin xyz="0 0.02333 0.11815" rpy="0 0 0"/>
      <mass value="2.3034"/>
      <inertia ixx="0.015608" iyy="0.015347" izz="0.004407" ixy="0" ixz="0" iyz="0.003192"/>
    </inertial>
  </link>
  <joint name="lwr_joint_2" type="revolute">
    <parent link="lwr_link_1"/>
    <child link="lwr_link_2"/>
    <origin xyz="0 0 0.2085" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <!-- +-120 deg, 110 deg/s, 176 N m -->
    <limit lower="-2.094395" upper="2.094395" velocity="1.919862" effort="176"/>
  </joint>
  <link name="lwr_link_2">
    <inertial>
      <origin xyz="0 -0.03275 0.07366" rpy="0 0 0"/>
      <mass value="2.3034"/>
      <inertia ixx="0.014235" iyy="0.014132" izz="0.004248" ixy="0" ixz="0" iyz="0.002281"/>
    </inertial>
  </link>
  <joint name="lwr_joint_3" type="revolute">
    <parent link="lwr_link_2"/>
    <child link="lwr_link_3"/>
    <origin xyz="0 0 0.1915" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- +-170 deg, 128 deg/s, 100 N m -->
    <limit lower="-2.967060" upper="2.967060" velocity="2.234021" effort="100"/>
  </joint>
  <link name="lwr_link_3">
    <inertial>
      <origin xyz="0 -0.02333 0.11815" rpy="0 0 0"/>
      <mass value="2.3034"/>
      <inertia ixx="0.01561" iyy="0.015348" izz="0.004407" ixy="0" ixz="0" iyz="-0.003192"/>
    </inertial>
  </link>
  <joint name="lwr_joint_4" type="revolute">
    <parent link="lwr_link_3"/>
    <child link="lwr_link_4"/>
    <origin xyz="0 0 0.2085" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <!-- +-120 deg, 128 deg/s, 100 N m -->
    <limit lower="-2.094395" upper="2.094395" velocity="2.234021" effort="100"/>
  </joint>
  <link name="lwr_link_4">
    <inertial>
      <origin xyz="0 0.03274 0.07366" rpy="0 0 0"/>
      <mass value="2.3034"/>
      <inertia ixx="0.014234" iyy="0.014132" izz="0.004248" ixy="0" ixz="0" iyz="-0.002281"/>
    </inertial>
  </link>
  <joint name="lwr_joint_5" type="revolute">
    <parent link="lwr_link_4"/>
    <child link="lwr_link_5"/>
    <origin xyz="0 0 0.1915" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- +-170 deg, 204 deg/s, 100 N m -->
    <limit lower="-2.967060" upper="2.967060" velocity="3.560472" effort="100"/>
  </joint>
  <link name="lwr_link_5">
    <inertial>
      <origin xyz="0 0.02078 0.08621" rpy="0 0 0"/>
      <mass value="1.6006"/>
      <inertia ixx="0.008808" iyy="0.008135" izz="0.003597" ixy="0" ixz="0" iyz="0.002614"/>
    </inertial>
  </link>
  <joint name="lwr_joint_6" type="revolute">
    <parent link="lwr_link_5"/>
    <child link="lwr_link_6"/>
    <origin xyz="0 0 0.1985" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <!-- +-120 deg, 184 deg/s, 38 N m -->
    <limit lower="-2.094395" upper="2.094395" velocity="3.211406" effort="38"/>
  </joint>
  <link name="lwr_link_6">
    <!-- mass, COM, inertia: Drake iiwa14 link 6 (the ISIR values are implausible) -->
    <inertial>
      <origin xyz="0 0.0006 0.0004" rpy="0 0 0"/>
      <mass value="1.8"/>
      <inertia ixx="0.0049" iyy="0.0047" izz="0.0036" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="lwr_joint_7" type="revolute">
    <parent link="lwr_link_6"/>
    <child link="lwr_link_7"/>
    <origin xyz="0 0 0.078" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- +-170 deg, 184 deg/s, 38 N m -->
    <limit lower="-2.967060" upper="2.967060" velocity="3.211406" effort="38"/>
  </joint>
  <link name="lwr_link_7">
    <!-- mass 0.3 kg from robotics-toolbox mdl_LWR.m (the ISIR values are implausible) -->
    <inertial>
      <origin xyz="0 0 -0.01581" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
</robot>
