<?xml version="1.0"?>
<!-- arm26: imported from arm26.osim by `sinew import`. Links are OpenSim's bodies (mass,
     mass centre, inertia about it) and ground; every joint is a URDF fixed joint at the
     OpenSim joint's parent frame, moving as the custom joint of the same name in arm26.yaml. -->
<robot name="arm26">
  <link name="ground">
    <inertial><origin xyz="0 0 0"/><mass value="0"/><inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="base">
    <inertial><origin xyz="0.0 0.0 0.0"/><mass value="1e-6"/>
      <inertia ixx="1e-10" iyy="1e-10" izz="1e-10" ixy="0.0" ixz="0.0" iyz="0.0"/></inertial>
  </link>
  <link name="r_humerus">
    <inertial><origin xyz="0.0 -0.180496 0.0"/><mass value="1.864572"/>
      <inertia ixx="0.01481" iyy="0.004551" izz="0.013193" ixy="0.0" ixz="0.0" iyz="0.0"/></inertial>
  </link>
  <link name="r_ulna_radius_hand">
    <inertial><origin xyz="0.0 -0.181479 0.0"/><mass value="1.534315"/>
      <inertia ixx="0.019281" iyy="0.001571" izz="0.020062" ixy="0.0" ixz="0.0" iyz="0.0"/></inertial>
  </link>
  <link name="r_humerus_proximal">
    <inertial><origin xyz="0 0 0"/><mass value="1e-6"/><inertia ixx="1e-9" iyy="1e-9" izz="1e-9" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="r_humerus_proximal" type="fixed">
    <parent link="r_humerus"/><child link="r_humerus_proximal"/>
    <origin xyz="0.0 -0.0 0.0" rpy="0 0 0"/>
  </joint>
  <link name="r_humerus_distal">
    <inertial><origin xyz="0 0 0"/><mass value="1e-6"/><inertia ixx="1e-9" iyy="1e-9" izz="1e-9" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="r_humerus_distal" type="fixed">
    <parent link="r_humerus"/><child link="r_humerus_distal"/>
    <origin xyz="0.0 -0.2904 0.0" rpy="0 0 0"/>
  </joint>
  <joint name="offset" type="fixed">
    <parent link="ground"/><child link="base"/>
    <origin xyz="0.0 0.8 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="r_shoulder" type="fixed">
    <parent link="base"/><child link="r_humerus"/>
    <origin xyz="-0.017545 -0.007 0.17" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="r_elbow" type="fixed">
    <parent link="r_humerus"/><child link="r_ulna_radius_hand"/>
    <origin xyz="0.0061 -0.2904 -0.0123" rpy="0.0 0.0 0.0"/>
  </joint>
</robot>
