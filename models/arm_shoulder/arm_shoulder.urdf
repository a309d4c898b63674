<?xml version="1.0"?>
<!--
  sinew arm_shoulder: right arm on a fixed thorax. Companion: arm_shoulder.yaml
  (flexible humerus and forearm, passive elbow moment, 12 muscles). Sources and
  sureness of every number: README.md beside this file.

  World = `world` (root, fixed): z up, x forward (anterior), y left; the right
  arm is at y < 0. Gravity -z (in the YAML). The thorax hangs from the world by
  a vertical prismatic joint `trunk` (q = 0: thorax frame = world frame, + up):
  scenarios that keep the trunk still drive it at rest (drives: trunk); a fall
  onto the outstretched hand leaves it free, the thorax then carrying the
  effective body mass that loads the arm.
  OpenSim frames (arm26, Holzbaur 2005: x anterior, y up, z right) map to ours by
  a +90 deg rotation about x:  (x, y, z)_osim -> (x, -z, y)_sinew.
  Hence arm26 inertias (Ixx, Iyy, Izz) become (ixx, izz, iyy) here.
  The thorax frame IS arm26's `base` frame (= Holzbaur's thorax frame within 1.4 mm, see README).

  Coordinates (URDF order) and signs, all 0 in the anatomical rest posture
  (arm hanging, elbow straight, arm26 forearm posture):
    shoulder_flexion   axis -y : + swings the arm forward/up
    shoulder_abduction axis -x : + swings the arm out to the right side
    shoulder_rotation  axis +z (humerus long axis): + internal rotation
    elbow              arm26 axis : + flexion
    radioulnar         axis +z (forearm long axis): + pronation
  Rotating -z about -y by +q gives (sin q, 0, -cos q): forward. Check.
  Rotating -z about -x by +q gives (0, -sin q, -cos q): to the right side. Check.
-->
<robot name="arm_shoulder">
  <!-- Root, fixed to the world: no inertial needed (not used by the dynamics). -->
  <link name="world"/>

  <!-- Thorax: MODELLING CHOICE, the effective mass of the body that loads one arm in a
       fall onto the outstretched hand, 10 kg (uncertain, of the order of 15 % of body
       mass; only used when the trunk joint is free), as a 0.3 x 0.2 x 0.5 m box. -->
  <link name="thorax">
    <inertial>
      <origin xyz="0 0.17 -0.15" rpy="0 0 0"/>
      <mass value="10.0"/>
      <inertia ixx="0.241667" iyy="0.283333" izz="0.108333" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>

  <joint name="trunk" type="prismatic">
    <!-- m; vertical translation of the thorax, + up. Range: a fall of up to 1 m. -->
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="world"/>
    <child link="thorax"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.0" upper="0.5" effort="1000" velocity="10"/>
  </joint>

  <!-- MODELLING CHOICE: light intermediate links of the 3-DOF shoulder, 0.01 kg and
       1e-5 kg m^2, so the mass matrix stays positive definite (also at the Euler
       singularity, abduction = 90 deg, which the limit below keeps out of range). -->
  <link name="shoulder_flexion_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <link name="shoulder_abduction_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>

  <!-- Humerus (flexible in the YAML; URDF mass/inertia kept so the URDF is usable rigidly). -->
  <link name="humerus">
    <inertial>
      <!-- arm26 r_humerus mass centre y = -0.180496 -> z -->
      <origin xyz="0 0 -0.180496" rpy="0 0 0"/>
      <!-- kg, arm26 r_humerus (sure) -->
      <mass value="1.864572"/>
      <!-- kg m^2 about the COM, arm26 (0.01481, 0.004551, 0.013193) remapped (sure) -->
      <inertia ixx="0.01481" iyy="0.013193" izz="0.004551" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision>
      <!-- MODELLING CHOICE: soft-tissue envelope, capsule r 0.045 m (upper-arm girth ~0.28 m),
           overall length 0.2904 m (cylindrical part 0.2004 m), along z, centred mid-humerus -->
      <origin xyz="0 0 -0.1452" rpy="0 0 0"/>
      <geometry><capsule radius="0.045" length="0.2004"/></geometry>
    </collision>
  </link>

  <!-- MODELLING CHOICE: light link between elbow and radioulnar joints = the ulna's kinematics;
       carries the ulnar insertions (brachialis, triceps), which do not pronate. -->
  <link name="ulna">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>

  <!-- Forearm (radius + ulna, hand split off). Frame origin at the radial head,
       (0.0004, -0.02, -0.0115) m in the ulna frame (MODELLING CHOICE, approx.). -->
  <link name="forearm">
    <inertial>
      <!-- arm26 r_ulna_radius_hand minus the de Leva hand (README): COM 0.135458 m below the
           elbow on arm26's forearm axis, i.e. (-0.0004, 0.02, -0.123958) from the radial head -->
      <origin xyz="-0.0004 0.02 -0.123958" rpy="0 0 0"/>
      <!-- kg = 1.534315 (arm26) - 0.419701 (hand) -->
      <mass value="1.114614"/>
      <!-- kg m^2 about the COM: arm26 minus hand, parallel-axis theorem (README); ixx raised
           from the subtraction's 0.0094212 to iyy - izz, the least any body allows (triangle
           inequality). Unused by the dynamics: the forearm is a flexible link. -->
      <inertia ixx="0.0095419" iyy="0.0106114" izz="0.0010695" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision>
      <!-- MODELLING CHOICE: soft-tissue envelope, capsule r 0.035 m over the 0.2241 m radius length -->
      <origin xyz="0 0.01 -0.11205" rpy="0 0 0"/>
      <geometry><capsule radius="0.035" length="0.1541"/></geometry>
    </collision>
  </link>

  <link name="hand">
    <inertial>
      <!-- de Leva 1996 hand: COM 79.0 % of 0.0862 m (wrist -> 3rd metacarpal head) -->
      <origin xyz="0 0 -0.0681" rpy="0 0 0"/>
      <!-- kg = 0.61 % of 68.803 kg (the body mass for which arm26's masses are de Leva's) -->
      <mass value="0.419701"/>
      <!-- kg m^2, de Leva radii of gyration 62.8 / 51.3 / 40.1 % of 0.0862 m (uncertain) -->
      <inertia ixx="0.0012299" iyy="0.0008207" izz="0.0005015" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision>
      <!-- MODELLING CHOICE: palm + fingers as a capsule of radius 0.025 m (half the palm
           thickness plus soft tissue), 0.18 m overall from the wrist to the fingertips (cylindrical
           part 0.13 m), hanging below the wrist. A capsule: a rounded palm; its contact is measured
           at its two ends and along its axis (docs/contact.md). -->
      <origin xyz="0 0 -0.09" rpy="0 0 0"/>
      <geometry><capsule radius="0.025" length="0.13"/></geometry>
    </collision>
  </link>

  <joint name="shoulder_flexion" type="revolute">
    <!-- m: glenohumeral centre, arm26 base->r_humerus (-0.017545, -0.007, 0.17) remapped (sure) -->
    <origin xyz="-0.017545 -0.17 -0.007" rpy="0 0 0"/>
    <parent link="thorax"/>
    <child link="shoulder_flexion_link"/>
    <axis xyz="0 -1 0"/>
    <!-- rad: -60 .. 180 deg, AAOS normal shoulder extension 60 / flexion 180 (uncertain: recalled norm) -->
    <limit lower="-1.047198" upper="3.141593" effort="200" velocity="30"/>
  </joint>

  <joint name="shoulder_abduction" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="shoulder_flexion_link"/>
    <child link="shoulder_abduction_link"/>
    <axis xyz="-1 0 0"/>
    <!-- rad: -30 .. 80 deg. Lower: AAOS adduction 30 deg (uncertain). Upper: MODELLING CHOICE,
         80 deg instead of the physiological 180, to stay clear of this Euler sequence's
         singularity at 90 deg (flexion and rotation axes coincide) -->
    <limit lower="-0.523599" upper="1.396263" effort="200" velocity="30"/>
  </joint>

  <joint name="shoulder_rotation" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="shoulder_abduction_link"/>
    <child link="humerus"/>
    <axis xyz="0 0 1"/>
    <!-- rad: -90 (external) .. 70 deg (internal), AAOS norms (uncertain: recalled) -->
    <limit lower="-1.570796" upper="1.221730" effort="200" velocity="30"/>
  </joint>

  <joint name="elbow" type="revolute">
    <!-- m: arm26 elbow (0.0061, -0.2904, -0.0123) in r_humerus remapped; station 0.2904 (sure) -->
    <origin xyz="0.0061 0.0123 -0.2904" rpy="0 0 0"/>
    <parent link="humerus"/>
    <child link="ulna"/>
    <!-- arm26 r_elbow_flex axis (0.04940001, 0.03660001, 0.99810825) remapped (sure) -->
    <axis xyz="0.04940001 -0.99810825 0.03660001"/>
    <!-- rad: arm26 range 0 .. 2.26893 (130 deg) (sure) -->
    <limit lower="0" upper="2.26893" effort="200" velocity="30"/>
  </joint>

  <joint name="radioulnar" type="revolute">
    <!-- m: radial head, MODELLING CHOICE (approx. Holzbaur radius origin, 2 cm lateral) -->
    <origin xyz="0.0004 -0.02 -0.0115" rpy="0 0 0"/>
    <parent link="ulna"/>
    <child link="forearm"/>
    <!-- +z: + pronation of the right forearm (thumb turns forward then medially) -->
    <axis xyz="0 0 1"/>
    <!-- rad: -90 .. 90 deg, Holzbaur 2005 pro_sup range (uncertain: not read from the file;
         zero = arm26's forearm posture, assumed Holzbaur pro_sup = 0) -->
    <limit lower="-1.570796" upper="1.570796" effort="100" velocity="30"/>
  </joint>

  <joint name="wrist" type="fixed">
    <!-- m: wrist at the arm26 radial-styloid level, 0.23559 below the elbow = 0.2241 below the
         radial head; station 0.2241 = forearm beam length. Fixed: wrist not sourced well enough -->
    <origin xyz="0 0 -0.2241" rpy="0 0 0"/>
    <parent link="forearm"/>
    <child link="hand"/>
  </joint>
</robot>
