# arm26: imported from arm26.osim (OpenSim model file format 40000) by `sinew import`.
# Generated: re-import rather than edit (an overlay.yaml beside it is kept).
# What was translated, approximated and left out: README.md and `import:` below.
#
# Credits (from the .osim file):
# The OpenSim Development Team (Reinbolt, J; Seth, A; Habib, A; Hamner, S) adapted from a model originally created by Kate Holzbaur (11/22/04) License: Creative Commons (CCBY 3.0). You are free to distribute, remix, tweak, and build upon this work, even commercially, as long as you credit us for the original creation. http://creativecommons.org/licenses/by/3.0/
# Publications (from the .osim file):
# Holzbaur, K.R.S., Murray, W.M., Delp, S.L. A Model of the Upper Extremity for Simulating Musculoskeletal Surgery and Analyzing Neuromuscular Control. Annals of Biomedical Engineering, vol 33, pp 829–840, 2005
name: arm26
urdf: arm26.urdf
gravity: [0.0, -9.8066, 0.0]    # m/s^2, OpenSim's ground frame (the URDF root link)
joint_limits: { enforce: false }    # OpenSim joints have no stops; the custom joints have no URDF <limit>s

# OpenSim's joints: X_PB = X_PF X_FM(q) X_BM^-1 (F = the URDF joint origin, M = child_frame).
custom_joints:
  - joint: r_shoulder    # CustomJoint
    coordinates:
      - { name: r_shoulder_elev, default: 0.0, range: [-1.57079633, 3.14159265] }
    rotation1: { axis: [-0.05889802, 0.0023, 0.99826136], coordinate: r_shoulder_elev, function: { linear: { slope: 1.0, intercept: 0.0 } } }
    rotation2: { axis: [0.0, 1.0, 0.0], function: { constant: 0.0 } }
    rotation3: { axis: [0.99826136, -0.0, 0.05889802], function: { constant: 0.0 } }
    translation1: { axis: [1.0, 0.0, 0.0], function: { constant: 0.0 } }
    translation2: { axis: [0.0, 1.0, 0.0], function: { constant: 0.0 } }
    translation3: { axis: [0.0, 0.0, 1.0], function: { constant: 0.0 } }
  - joint: r_elbow    # CustomJoint
    coordinates:
      - { name: r_elbow_flex, default: 0.0, range: [0.0, 2.26892803] }
    rotation1: { axis: [0.04940001, 0.03660001, 0.99810825], coordinate: r_elbow_flex, function: { linear: { slope: 1.0, intercept: 0.0 } } }
    rotation2: { axis: [0.0, 1.0, 0.0], function: { constant: 0.0 } }
    rotation3: { axis: [0.99810825, 0.0, -0.04940001], function: { constant: 0.0 } }
    translation1: { axis: [1.0, 0.0, 0.0], function: { constant: 0.0 } }
    translation2: { axis: [0.0, 1.0, 0.0], function: { constant: 0.0 } }
    translation3: { axis: [0.0, 0.0, 1.0], function: { constant: 0.0 } }

# OpenSim's wrap objects (translation [m] and body-fixed XYZ orientation [rad] in the link frame).
wrap_surfaces:
  - { name: TRIlongglen, body: base, shape: cylinder, radius: 0.003, length: 0.03, translation: [-0.043905, -0.0039, 0.1478], orientation: [1.37532, -0.294612, 2.43596], quadrant: "x" }
  - { name: TRIlonghh, body: r_humerus, shape: ellipsoid, semi_axes: [0.035, 0.02, 0.02], translation: [-0.0078, -0.0041, -0.0014], orientation: [3.00162, -0.853466, 2.57419], quadrant: "z" }
  - { name: BIClonghh, body: r_humerus_proximal, shape: ellipsoid, semi_axes: [0.025, 0.02, 0.02], translation: [0.0033, 0.0073, 0.0003], orientation: [-2.00434, -1.00164, 0.975465], quadrant: "-y" }
  - { name: TRI, body: r_humerus_distal, shape: cylinder, radius: 0.016, length: 0.05, translation: [0.0028, -0.0015000000000000013, -0.0069], orientation: [-0.14015, -0.00628319, 0.154985] }

# Flexible bones from the overlay (kept beside this file as overlay.yaml; its comments give the sources).
flexible_links:
  - link: r_humerus
    length: 0.2904
    axis:
    - 0
    - -1
    - 0
    bending_direction:
    - 1
    - 0
    - 0
    youngs_modulus: 17000000000.0
    second_moment_of_area: 7.31e-9
    second_moment_of_area_2: 9.33e-9
    bending_planes: 2
    torsion:
      shear_modulus: 3300000000.0
      torsion_constant: 1.664e-8
      rotary_inertia_per_length: 0.015671
      damping: 0.00031
    axial:
      area: 0.0001979
      damping: 0.0000255
    surface_distance: 0.01
    surface_distance_2: 0.0115
    elements: 4
    damping: 118.0
    stiffness_damping: 0.0002
    yield_strain: 0.008

# OpenSim's muscles: every property under its OpenSim name (absent ones take the class's OpenSim default).
muscles:
  - name: TRIlong
    model: opensim_thelen2003
    max_isometric_force: 798.52
    optimal_fiber_length: 0.134
    tendon_slack_length: 0.143
    pennation_angle_at_optimal: 0.20943951
    max_contraction_velocity: 10.0
    activation_time_constant: 0.01
    deactivation_time_constant: 0.04
    FmaxTendonStrain: 0.033
    FmaxMuscleStrain: 0.6
    KshapeActive: 0.5
    KshapePassive: 4.0
    Af: 0.3
    Flen: 1.8
    path:
      points:
        - { body: base, position: [-0.05365, -0.01373, 0.14723] }    # TRIlong-P1
        - { body: r_humerus, position: [-0.02714, -0.11441, -0.00664] }    # TRIlong-P2
        - { body: r_humerus, position: [-0.03184, -0.22637, -0.01217] }    # TRIlong-P3
        - { body: r_humerus, position: [-0.01743, -0.26757, -0.01208] }    # TRIlong-P4
        - { body: r_ulna_radius_hand, position: [-0.0219, 0.01046, -0.00078] }    # TRIlong-P5
      wraps:
        - { surface: TRI }
        - { surface: TRIlonghh }
        - { surface: TRIlongglen }
  - name: TRIlat
    model: opensim_thelen2003
    max_isometric_force: 624.3
    optimal_fiber_length: 0.1138
    tendon_slack_length: 0.098
    pennation_angle_at_optimal: 0.15707963
    max_contraction_velocity: 10.0
    activation_time_constant: 0.01
    deactivation_time_constant: 0.04
    FmaxTendonStrain: 0.033
    FmaxMuscleStrain: 0.6
    KshapeActive: 0.5
    KshapePassive: 4.0
    Af: 0.3
    Flen: 1.8
    path:
      points:
        - { body: r_humerus, position: [-0.00599, -0.12646, 0.00428] }    # TRIlat-P1
        - { body: r_humerus, position: [-0.02344, -0.14528, 0.00928] }    # TRIlat-P2
        - { body: r_humerus, position: [-0.03184, -0.22637, -0.01217] }    # TRIlat-P3
        - { body: r_humerus, position: [-0.01743, -0.26757, -0.01208] }    # TRIlat-P4
        - { body: r_ulna_radius_hand, position: [-0.0219, 0.01046, -0.00078] }    # TRIlat-P5
      wraps:
        - { surface: TRI }
  - name: TRImed
    model: opensim_thelen2003
    max_isometric_force: 624.3
    optimal_fiber_length: 0.1138
    tendon_slack_length: 0.0908
    pennation_angle_at_optimal: 0.15707963
    max_contraction_velocity: 10.0
    activation_time_constant: 0.01
    deactivation_time_constant: 0.04
    FmaxTendonStrain: 0.033
    FmaxMuscleStrain: 0.6
    KshapeActive: 0.5
    KshapePassive: 4.0
    Af: 0.3
    Flen: 1.8
    path:
      points:
        - { body: r_humerus, position: [-0.00838, -0.13695, -0.00906] }    # TRImed-P1
        - { body: r_humerus, position: [-0.02601, -0.15139, -0.0108] }    # TRImed-P2
        - { body: r_humerus, position: [-0.03184, -0.22637, -0.01217] }    # TRImed-P3
        - { body: r_humerus, position: [-0.01743, -0.26757, -0.01208] }    # TRImed-P4
        - { body: r_ulna_radius_hand, position: [-0.0219, 0.01046, -0.00078] }    # TRImed-P5
      wraps:
        - { surface: TRI }
  - name: BIClong
    model: opensim_thelen2003
    max_isometric_force: 624.3
    optimal_fiber_length: 0.1157
    tendon_slack_length: 0.2723
    pennation_angle_at_optimal: 0.0
    max_contraction_velocity: 10.0
    activation_time_constant: 0.01
    deactivation_time_constant: 0.04
    FmaxTendonStrain: 0.033
    FmaxMuscleStrain: 0.6
    KshapeActive: 0.5
    KshapePassive: 4.0
    Af: 0.3
    Flen: 1.8
    path:
      points:
        - { body: base, position: [-0.039235, 0.00347, 0.14795] }    # BIClong-P1
        - { body: base, position: [-0.028945, 0.01391, 0.15639] }    # BIClong-P2
        - { body: r_humerus_proximal, position: [0.02131, 0.01793, 0.01028] }    # BIClong-P3
        - { body: r_humerus, position: [0.02378, -0.00511, 0.01201] }    # BIClong-P4
        - { body: r_humerus, position: [0.01345, -0.02827, 0.00136] }    # BIClong-P5
        - { body: r_humerus, position: [0.01068, -0.07736, -0.00165] }    # BIClong-P6
        - { body: r_humerus, position: [0.01703, -0.12125, 0.00024] }    # BIClong-P7
        - { body: r_humerus, position: [0.0228, -0.1754, -0.0063] }    # BIClong-P8
        - { body: r_ulna_radius_hand, position: [0.00751, -0.04839, 0.02179] }    # BIClong-P9
      wraps:
        - { surface: BIClonghh, range: [2, 3] }
  - name: BICshort
    model: opensim_thelen2003
    max_isometric_force: 435.56
    optimal_fiber_length: 0.1321
    tendon_slack_length: 0.1923
    pennation_angle_at_optimal: 0.0
    max_contraction_velocity: 10.0
    activation_time_constant: 0.01
    deactivation_time_constant: 0.04
    FmaxTendonStrain: 0.033
    FmaxMuscleStrain: 0.6
    KshapeActive: 0.5
    KshapePassive: 4.0
    Af: 0.3
    Flen: 1.8
    path:
      points:
        - { body: base, position: [0.004675, -0.01231, 0.13475] }    # BICshort-P1
        - { body: base, position: [-0.007075, -0.04004, 0.14507] }    # BICshort-P2
        - { body: r_humerus, position: [0.01117, -0.07576, -0.01101] }    # BICshort-P3
        - { body: r_humerus, position: [0.01703, -0.12125, -0.01079] }    # BICshort-P4
        - { body: r_humerus, position: [0.0228, -0.1754, -0.0063] }    # BICshort-P5
        - { body: r_ulna_radius_hand, position: [0.00751, -0.04839, 0.02179] }    # BICshort-P6
  - name: BRA
    model: opensim_thelen2003
    max_isometric_force: 987.26
    optimal_fiber_length: 0.0858
    tendon_slack_length: 0.0535
    pennation_angle_at_optimal: 0.0
    max_contraction_velocity: 10.0
    activation_time_constant: 0.01
    deactivation_time_constant: 0.04
    FmaxTendonStrain: 0.033
    FmaxMuscleStrain: 0.6
    KshapeActive: 0.5
    KshapePassive: 4.0
    Af: 0.3
    Flen: 1.8
    path:
      points:
        - { body: r_humerus, position: [0.0068, -0.1739, -0.0036] }    # BRA-P1
        - { body: r_ulna_radius_hand, position: [-0.0032, -0.0239, 0.0009] }    # BRA-P2
      wraps:
        - { surface: TRI }
import:
  source: arm26.osim
  left_out: []
  approximated:
    - { element: WrapCylinder, name: "TRIlongglen", line: 131, reason: "wrapped by sinew's own algorithm (shortest path over the surface, continuous in q), not OpenSim's hybrid/midpoint/axial methods, which jump where OpenSim's wrap switches on or off" }
    - { element: WrapEllipsoid, name: "TRIlonghh", line: 184, reason: "wrapped by sinew's own algorithm (shortest path over the surface, continuous in q), not OpenSim's hybrid/midpoint/axial methods, which jump where OpenSim's wrap switches on or off" }
    - { element: WrapEllipsoid, name: "BIClonghh", line: 196, reason: "wrapped by sinew's own algorithm (shortest path over the surface, continuous in q), not OpenSim's hybrid/midpoint/axial methods, which jump where OpenSim's wrap switches on or off" }
    - { element: WrapCylinder, name: "TRI", line: 208, reason: "wrapped by sinew's own algorithm (shortest path over the surface, continuous in q), not OpenSim's hybrid/midpoint/axial methods, which jump where OpenSim's wrap switches on or off" }
    - { element: Body, name: "base", line: 27, reason: "mass 0.0 kg raised to 1e-6 kg (sinew needs mass > 0 on a moving link); principal moments [0.0, 0.0, 0.0] kg m^2 raised to at least 1e-10 (mass x 1e-4 m^2, for a zero inertia; sinew needs a positive definite inertia obeying the triangle inequality)" }
    - { element: "flexible body end", name: "r_humerus_proximal", line: 155, reason: "what the .osim fixes in this body before the flexible beam's origin, and its MovingPathPoints, are on a rigid end link at the clamp (the clamped section neither deflects nor turns)" }
    - { element: "flexible body end", name: "r_humerus_distal", line: 155, reason: "what the .osim fixes in this body beyond the flexible beam's tip is on a rigid end link fixed to the tip (it moves with the tip's deflection and slope)" }
