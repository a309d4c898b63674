<?xml version="1.0"?>
<!-- A flexible beam cantilevered from a hub that turns about the vertical z
     axis (Kane, Ryan & Banerjee 1987). The beam's mass and stiffness are in
     hub_beam.yaml; its URDF inertial is not used by the dynamics. -->
<robot name="hub_beam">
  <link name="ground"/>
  <link name="beam">
    <inertial><mass value="12.0"/><inertia ixx="1e-3" iyy="400.0" izz="400.0" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="hub" type="continuous">
    <parent link="ground"/><child link="beam"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
  </joint>
</robot>
