<?xml version="1.0"?>
<!-- The KUKA study's baseline rigid-body model: the KUKA LWR 4+ of kuka_lwr4.urdf with link inertials fitted
     by `idlearn fit-rbd kuka_fit` (30 s sum-of-sines excitation of the true arm with friction, torque bias and
     noise; Ceres fit from the masses and inertias x 1.3, prior weight 100; held-out torque RMSE 0.7186 N m
     against 3.4061 N m for the start). Regenerate with scripts/refit_kuka_model.sh; do not edit by hand. -->
<robot name="kuka_lwr4">
  <link name="base_link"/>
  <joint name="lwr_joint_1" type="revolute">
    <parent link="base_link"/>
    <child link="lwr_link_1"/>
    <origin xyz="0 0 0.102" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.96706" upper="2.96706" velocity="1.919862" effort="176"/>
  </joint>
  <link name="lwr_link_1">
    <inertial>
      <origin xyz="0 0.0008707777283892631 0.11814999999999999" rpy="0 0 0"/>
      <mass value="2.769156141897543"/>
      <inertia ixx="0.017779843757898692" iyy="0.018342203894639454" izz="0.004205942219223942" ixy="0" ixz="0" iyz="0.0001432339387032424"/>
    </inertial>
  </link>
  <joint name="lwr_joint_2" type="revolute">
    <parent link="lwr_link_1"/>
    <child link="lwr_link_2"/>
    <origin xyz="0 0 0.2085" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.094395" upper="2.094395" velocity="1.919862" effort="176"/>
  </joint>
  <link name="lwr_link_2">
    <inertial>
      <origin xyz="0.003375594362354082 -0.005687721163465229 -0.007968737053278593" rpy="0 0 0"/>
      <mass value="2.684442935806569"/>
      <inertia ixx="0.022184394533090464" iyy="0.01903454143351824" izz="0.013039332383966743" ixy="-0.004199760666947719" ixz="-0.0061508266072876575" iyz="-0.009296714397123105"/>
    </inertial>
  </link>
  <joint name="lwr_joint_3" type="revolute">
    <parent link="lwr_link_2"/>
    <child link="lwr_link_3"/>
    <origin xyz="0 0 0.1915" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.96706" upper="2.96706" velocity="2.234021" effort="100"/>
  </joint>
  <link name="lwr_link_3">
    <inertial>
      <origin xyz="-0.007362777916396927 -0.01790222179685027 0.018487633737316662" rpy="0 0 0"/>
      <mass value="2.7802128618397477"/>
      <inertia ixx="0.016483788969448965" iyy="0.01991425335123471" izz="0.0070968323782342625" ixy="0.0005975264839484019" ixz="-0.006406174868189041" iyz="0.00012704599417527696"/>
    </inertial>
  </link>
  <joint name="lwr_joint_4" type="revolute">
    <parent link="lwr_link_3"/>
    <child link="lwr_link_4"/>
    <origin xyz="0 0 0.2085" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.094395" upper="2.094395" velocity="2.234021" effort="100"/>
  </joint>
  <link name="lwr_link_4">
    <inertial>
      <origin xyz="0.0012751841605409102 0.048246389609467484 0.022879770681483516" rpy="0 0 0"/>
      <mass value="2.590930031579625"/>
      <inertia ixx="0.017759544647681383" iyy="0.02425119794844648" izz="0.017594439521379297" ixy="-0.006547814455562717" ixz="-0.010875027255129992" iyz="-0.006677935695278148"/>
    </inertial>
  </link>
  <joint name="lwr_joint_5" type="revolute">
    <parent link="lwr_link_4"/>
    <child link="lwr_link_5"/>
    <origin xyz="0 0 0.1915" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.96706" upper="2.96706" velocity="3.560472" effort="100"/>
  </joint>
  <link name="lwr_link_5">
    <inertial>
      <origin xyz="0.009975983698716554 0.004580416405147415 0.04602821373073181" rpy="0 0 0"/>
      <mass value="1.8138314070380843"/>
      <inertia ixx="0.008946618692406438" iyy="0.009412643196255819" izz="0.004674165573572802" ixy="-0.0007931952603572555" ixz="-0.0026706118887630985" iyz="-0.0024708908121245697"/>
    </inertial>
  </link>
  <joint name="lwr_joint_6" type="revolute">
    <parent link="lwr_link_5"/>
    <child link="lwr_link_6"/>
    <origin xyz="0 0 0.1985" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.094395" upper="2.094395" velocity="3.211406" effort="38"/>
  </joint>
  <link name="lwr_link_6">
    <inertial>
      <origin xyz="-0.002639633865940963 0.00963181962398118 -0.000999951822439981" rpy="0 0 0"/>
      <mass value="1.9644448270502284"/>
      <inertia ixx="0.010527284559656139" iyy="0.011285605097000688" izz="0.016490239377927526" ixy="0.006933460739158813" ixz="0.0026911393512877363" iyz="-0.0038927066478482006"/>
    </inertial>
  </link>
  <joint name="lwr_joint_7" type="revolute">
    <parent link="lwr_link_6"/>
    <child link="lwr_link_7"/>
    <origin xyz="0 0 0.078" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.96706" upper="2.96706" velocity="3.211406" effort="38"/>
  </joint>
  <link name="lwr_link_7">
    <inertial>
      <origin xyz="0.026611357272625973 0.0010673587494650692 -0.01896933131695717" rpy="0 0 0"/>
      <mass value="0.37618560041008964"/>
      <inertia ixx="0.002282243904717241" iyy="0.001345290706134204" izz="0.0023737551081717953" ixy="0.0005021680068397471" ixz="0.00028870717959292194" iyz="-0.0008071225186616278"/>
    </inertial>
  </link>
</robot>
