<?xml version="1.0"?>
<!-- gait10dof18musc.osim: imported from gait10dof18musc.osim by `sinew import`. Links are OpenSim's bodies (mass,
     mass centre, inertia about it) and ground; every joint is a URDF fixed joint at the
     OpenSim joint's parent frame, moving as the custom joint of the same name in gait10dof18musc.yaml. -->
<robot name="gait10dof18musc.osim">
  <link name="ground">
    <inertial><origin xyz="0 0 0"/><mass value="0"/><inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="pelvis">
    <inertial><origin xyz="-0.0707 0.0 0.0"/><mass value="11.777"/>
      <inertia ixx="0.1028" iyy="0.0871" izz="0.0579" ixy="0.0" ixz="0.0" iyz="0.0"/></inertial>
  </link>
  <link name="femur_r">
    <inertial><origin xyz="0.0 -0.17 0.0"/><mass value="9.3014"/>
      <inertia ixx="0.1339" iyy="0.0351" izz="0.1412" ixy="0.0" ixz="0.0" iyz="0.0"/></inertial>
  </link>
  <link name="tibia_r">
    <inertial><origin xyz="0.0 -0.1867 0.0"/><mass value="3.7075"/>
      <inertia ixx="0.0504" iyy="0.0051" izz="0.0511" ixy="0.0" ixz="0.0" iyz="0.0"/></inertial>
  </link>
  <link name="talus_r">
    <inertial><origin xyz="0.0 0.0 0.0"/><mass value="0.1"/>
      <inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0.0" ixz="0.0" iyz="0.0"/></inertial>
  </link>
  <link name="calcn_r">
    <inertial><origin xyz="0.1 0.03 0.0"/><mass value="1.25"/>
      <inertia ixx="0.0014" iyy="0.0039" izz="0.0041" ixy="0.0" ixz="0.0" iyz="0.0"/></inertial>
  </link>
  <link name="toes_r">
    <inertial><origin xyz="0.0346 0.006 -0.0175"/><mass value="0.2166"/>
      <inertia ixx="0.0001" iyy="0.0002" izz="0.0001" ixy="0.0" ixz="0.0" iyz="0.0"/></inertial>
  </link>
  <link name="femur_l">
    <inertial><origin xyz="0.0 -0.17 0.0"/><mass value="9.3014"/>
      <inertia ixx="0.1339" iyy="0.0351" izz="0.1412" ixy="0.0" ixz="0.0" iyz="0.0"/></inertial>
  </link>
  <link name="tibia_l">
    <inertial><origin xyz="0.0 -0.1867 0.0"/><mass value="3.7075"/>
      <inertia ixx="0.0504" iyy="0.0051" izz="0.0511" ixy="0.0" ixz="0.0" iyz="0.0"/></inertial>
  </link>
  <link name="talus_l">
    <inertial><origin xyz="0.0 0.0 0.0"/><mass value="0.1"/>
      <inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0.0" ixz="0.0" iyz="0.0"/></inertial>
  </link>
  <link name="calcn_l">
    <inertial><origin xyz="0.1 0.03 0.0"/><mass value="1.25"/>
      <inertia ixx="0.0014" iyy="0.0039" izz="0.0041" ixy="0.0" ixz="0.0" iyz="0.0"/></inertial>
  </link>
  <link name="toes_l">
    <inertial><origin xyz="0.0346 0.006 0.0175"/><mass value="0.2166"/>
      <inertia ixx="0.0001" iyy="0.0002" izz="0.0001" ixy="0.0" ixz="0.0" iyz="0.0"/></inertial>
  </link>
  <link name="torso">
    <inertial><origin xyz="-0.03 0.32 0.0"/><mass value="34.2366"/>
      <inertia ixx="1.4745" iyy="0.7555" izz="1.4314" ixy="0.0" ixz="0.0" iyz="0.0"/></inertial>
  </link>
  <link name="femur_r_distal">
    <inertial><origin xyz="0 0 0"/><mass value="1e-6"/><inertia ixx="1e-9" iyy="1e-9" izz="1e-9" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="femur_r_distal" type="fixed">
    <parent link="femur_r"/><child link="femur_r_distal"/>
    <origin xyz="0.0 -0.4 0.0" rpy="0 0 0"/>
  </joint>
  <link name="tibia_r_proximal">
    <inertial><origin xyz="0 0 0"/><mass value="1e-6"/><inertia ixx="1e-9" iyy="1e-9" izz="1e-9" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="tibia_r_proximal" type="fixed">
    <parent link="tibia_r"/><child link="tibia_r_proximal"/>
    <origin xyz="0.0 -0.0 0.0" rpy="0 0 0"/>
  </joint>
  <joint name="ground_pelvis" type="fixed">
    <parent link="ground"/><child link="pelvis"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="hip_r" type="fixed">
    <parent link="pelvis"/><child link="femur_r"/>
    <origin xyz="-0.0707 -0.0661 0.0835" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="knee_r" type="fixed">
    <parent link="femur_r"/><child link="tibia_r"/>
    <origin xyz="0.0 -0.39582069644835033 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="ankle_r" type="fixed">
    <parent link="tibia_r"/><child link="talus_r"/>
    <origin xyz="0.0 -0.43 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="subtalar_r" type="fixed">
    <parent link="talus_r"/><child link="calcn_r"/>
    <origin xyz="-0.04877 -0.04195 0.00792" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="mtp_r" type="fixed">
    <parent link="calcn_r"/><child link="toes_r"/>
    <origin xyz="0.1788 -0.002 0.00108" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="hip_l" type="fixed">
    <parent link="pelvis"/><child link="femur_l"/>
    <origin xyz="-0.0707 -0.0661 -0.0835" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="knee_l" type="fixed">
    <parent link="femur_l"/><child link="tibia_l"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="ankle_l" type="fixed">
    <parent link="tibia_l"/><child link="talus_l"/>
    <origin xyz="0.0 -0.43 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="subtalar_l" type="fixed">
    <parent link="talus_l"/><child link="calcn_l"/>
    <origin xyz="-0.04877 -0.04195 -0.00792" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="mtp_l" type="fixed">
    <parent link="calcn_l"/><child link="toes_l"/>
    <origin xyz="0.1788 -0.002 -0.00108" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="back" type="fixed">
    <parent link="pelvis"/><child link="torso"/>
    <origin xyz="-0.1007 0.0815 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
</robot>
