# gait10dof18musc.osim: imported from gait10dof18musc.osim (OpenSim model file format 40000) by `sinew import`.
# Generated: re-import rather than edit (an overlay.yaml beside it is kept).
# What was translated, approximated and left out: README.md and `import:` below.
#
# Credits (from the .osim file):
# A planar reduced gait model with 10 degrees of freedom and 18 muscles by Ajay Seth. Closely based on Delp S.L., Loan J.P., Hoy M.G., Zajac F.E., Topp E.L., Rosen J.M., Thelen D.G., Anderson F.C., Seth A. Notes: 3D, 23 DOF gait model created by D.G. Thelen, Univ. of Wisconsin-Madison, and Ajay Seth, Frank C. Anderson, and Scott L. Delp, Stanford University. Lower extremity joint defintions based on Delp et al. (1990). Low back joint and anthropometry based on Anderson and Pandy (1999, 2001). Planar knee model of Yamaguchi and Zajac (1989). Seth replaced tibia translation constraints with a CustomJoint for the knee and removed the patella to eliminate all kinematic constraints; insertions of the quadrucepts are handled with moving points in the tibia frame as defined by Delp 1990. Number of muscles was reduced by Anderson to improve simulation speed for demonstrations and is not intended to be used in research. License: Creative Commons (CCBY 3.0). You are free to distribute, remix, tweak, and build upon this work, even commercially, as long as you credit us for the original creation. http://creativecommons.org/licenses/by/3.0/ More Information: http://simtk-confluence.stanford.edu:8080/display/OpenSim/Gait+2392+and+2354+Models
# Publications (from the .osim file):
# Delp, S.L., Loan, J.P., Hoy, M.G., Zajac, F.E., Topp E.L., Rosen, J.M.: An interactive graphics-based model of the lower extremity to study orthopaedic surgical procedures, IEEE Transactions on Biomedical Engineering, vol. 37, pp. 757-767, 1990. Yamaguchi G.T., Zajac F.E.: A planar model of the knee joint to characterize the knee extensor mechanism." J . Biomech. vol. 22. pp. 1-10. 1989. Anderson F.C., Pandy M.G.: A dynamic optimization solution for vertical jumping in three dimensions. Computer Methods in Biomechanics and Biomedical Engineering 2:201-231, 1999. Anderson F.C., Pandy M.G.: Dynamic optimization of human walking. Journal of Biomechanical Engineering 123:381-390, 2001.
name: gait10dof18musc.osim
urdf: gait10dof18musc.urdf
gravity: [0.0, -9.80665, 0.0]    # m/s^2, OpenSim's ground frame (the URDF root link)
joint_limits: { enforce: false }    # OpenSim joints have no stops; the custom joints have no URDF <limit>s

# OpenSim's joints: X_PB = X_PF X_FM(q) X_BM^-1 (F = the URDF joint origin, M = child_frame).
custom_joints:
  - joint: ground_pelvis    # CustomJoint
    coordinates:
      - { name: pelvis_tilt, default: 0.0, range: [-1.57079633, 1.57079633] }
      - { name: pelvis_tx, default: 0.0, range: [-5.0, 5.0] }
      - { name: pelvis_ty, default: 0.95, range: [-1.0, 2.0] }
    rotation1: { axis: [0.0, 0.0, 1.0], coordinate: pelvis_tilt, function: { linear: { slope: 1.0, intercept: 0.0 } } }
    rotation2: { axis: [1.0, 0.0, 0.0], function: { constant: 0.0 } }
    rotation3: { axis: [0.0, 1.0, 0.0], function: { constant: 0.0 } }
    translation1: { axis: [1.0, 0.0, 0.0], coordinate: pelvis_tx, function: { linear: { slope: 1.0, intercept: 0.0 } } }
    translation2: { axis: [0.0, 1.0, 0.0], coordinate: pelvis_ty, function: { linear: { slope: 1.0, intercept: 0.0 } } }
    translation3: { axis: [0.0, 0.0, 1.0], function: { constant: 0.0 } }
  - joint: hip_r    # PinJoint
    type: pin
    coordinates:
      - { name: hip_flexion_r, default: 0.0, range: [-2.0943951, 2.0943951] }
  - joint: knee_r    # CustomJoint
    coordinates:
      - { name: knee_angle_r, default: 0.0, range: [-2.0943951, 0.17453293] }
    rotation1: { axis: [0.0, 0.0, 1.0], coordinate: knee_angle_r, function: { linear: { slope: 1.0, intercept: 0.0 } } }
    rotation2: { axis: [0.0, 1.0, 0.0], function: { constant: 0.0 } }
    rotation3: { axis: [1.0, 0.0, 0.0], function: { constant: 0.0 } }
    translation1: { axis: [1.0, 0.0, 0.0], coordinate: knee_angle_r, function: { simm_spline: { x: [-2.0944, -1.74533, -1.39626, -1.0472, -0.698132, -0.349066, -0.174533, 0.197344, 0.337395, 0.490178, 1.52146, 2.0944], y: [-0.0032, 0.00179, 0.00411, 0.0041, 0.00212, -0.001, -0.0031, -0.005227, -0.005435, -0.005574, -0.005435, -0.00525] } } }
    translation2: { axis: [0.0, 1.0, 0.0], coordinate: knee_angle_r, function: { simm_spline: { x: [-2.0944, -1.22173, -0.523599, -0.349066, -0.174533, 0.159149, 2.0944], y: [-0.026779303551649647, -0.012379303551649679, -0.0031793035516496926, -0.0017793035516496802, -0.0007793035516496793, 0.0005566964483503245, -0.00017930355164968992] } } }
    translation3: { axis: [0.0, 0.0, 1.0], function: { constant: 0.0 } }
  - joint: ankle_r    # PinJoint
    type: pin
    coordinates:
      - { name: ankle_angle_r, default: 0.0, range: [-1.57079633, 1.57079633] }
  - joint: hip_l    # PinJoint
    type: pin
    coordinates:
      - { name: hip_flexion_l, default: 0.0, range: [-2.0943951, 2.0943951] }
  - joint: knee_l    # CustomJoint
    coordinates:
      - { name: knee_angle_l, default: 0.0, range: [-2.0943951, 0.17453293] }
    rotation1: { axis: [0.0, 0.0, 1.0], coordinate: knee_angle_l, function: { linear: { slope: 1.0, intercept: 0.0 } } }
    rotation2: { axis: [0.0, 1.0, 0.0], function: { constant: 0.0 } }
    rotation3: { axis: [1.0, 0.0, 0.0], function: { constant: 0.0 } }
    translation1: { axis: [1.0, 0.0, 0.0], coordinate: knee_angle_l, function: { simm_spline: { x: [-2.0944, -1.74533, -1.39626, -1.0472, -0.698132, -0.349066, -0.174533, 0.197344, 0.337395, 0.490178, 1.52146, 2.0944], y: [-0.0032, 0.00179, 0.00411, 0.0041, 0.00212, -0.001, -0.0031, -0.005227, -0.005435, -0.005574, -0.005435, -0.00525] } } }
    translation2: { axis: [0.0, 1.0, 0.0], coordinate: knee_angle_l, function: { simm_spline: { x: [-2.0944, -1.22173, -0.523599, -0.349066, -0.174533, 0.159149, 2.0944], y: [-0.4226, -0.4082, -0.399, -0.3976, -0.3966, -0.395264, -0.396] } } }
    translation3: { axis: [0.0, 0.0, 1.0], function: { constant: 0.0 } }
  - joint: ankle_l    # PinJoint
    type: pin
    coordinates:
      - { name: ankle_angle_l, default: 0.0, range: [-1.57079633, 1.57079633] }
  - joint: back    # PinJoint
    type: pin
    coordinates:
      - { name: lumbar_extension, default: 0.0, range: [-1.57079633, 1.57079633] }

# Flexible bones from the overlay (kept beside this file as overlay.yaml; its comments give the sources).
flexible_links:
  - link: femur_r
    length: 0.4
    axis:
    - 0
    - -1
    - 0
    bending_direction:
    - 1
    - 0
    - 0
    youngs_modulus: 17000000000.0
    second_moment_of_area: 2.87e-8
    second_moment_of_area_2: 2.52e-8
    bending_planes: 2
    surface_distance: 0.0145
    surface_distance_2: 0.0135
    axial:
      area: 0.000415
    elements: 4
    damping: 234.0
    stiffness_damping: 0.0002
    yield_strain: 0.008
  - link: tibia_r
    length: 0.43
    axis:
    - 0
    - -1
    - 0
    bending_direction:
    - 1
    - 0
    - 0
    youngs_modulus: 17000000000.0
    second_moment_of_area: 2.44e-8
    second_moment_of_area_2: 1.4e-8
    bending_planes: 2
    surface_distance: 0.015
    surface_distance_2: 0.011
    axial:
      area: 0.00033
    elements: 4
    damping: 114.0
    stiffness_damping: 0.0002
    yield_strain: 0.008

# OpenSim's muscles: every property under its OpenSim name (absent ones take the class's OpenSim default).
muscles:
  - name: hamstrings_r
    model: opensim_millard2012
    max_isometric_force: 2700.0
    optimal_fiber_length: 0.109
    tendon_slack_length: 0.326
    pennation_angle_at_optimal: 0.0
    max_contraction_velocity: 10.0
    activation_time_constant: 0.01
    deactivation_time_constant: 0.04
    minimum_activation: 0.01
    active_force_length_curve: { minimum_value: 0.0 }
    force_velocity_curve: { concentric_slope_at_vmax: 0.0, concentric_slope_near_vmax: 0.25, isometric_slope: 5.0, eccentric_slope_at_vmax: 0.0, eccentric_slope_near_vmax: 0.15, max_eccentric_velocity_force_multiplier: 1.4 }
    path:
      points:
        - { body: pelvis, position: [-0.12596, -0.10257, 0.06944] }    # bifemlh_r-P1
        - { body: tibia_r, position: [-0.0301, -0.036, 0.02943] }    # bifemlh_r-P2
        - { body: tibia_r, position: [-0.0234, -0.0563, 0.0343] }    # bifemlh_r-P3
  - name: bifemsh_r
    model: opensim_millard2012
    max_isometric_force: 804.0
    optimal_fiber_length: 0.173
    tendon_slack_length: 0.089
    pennation_angle_at_optimal: 0.40142573
    max_contraction_velocity: 10.0
    activation_time_constant: 0.01
    deactivation_time_constant: 0.04
    minimum_activation: 0.01
    active_force_length_curve: { minimum_value: 0.0 }
    force_velocity_curve: { concentric_slope_at_vmax: 0.0, concentric_slope_near_vmax: 0.25, isometric_slope: 5.0, eccentric_slope_at_vmax: 0.0, eccentric_slope_near_vmax: 0.15, max_eccentric_velocity_force_multiplier: 1.4 }
    path:
      points:
        - { body: femur_r, position: [0.005, -0.2111, 0.0234] }    # bifemsh_r-P1
        - { body: tibia_r, position: [-0.0301, -0.036, 0.02943] }    # bifemsh_r-P2
        - { body: tibia_r, position: [-0.0234, -0.0563, 0.0343] }    # bifemsh_r-P3
  - name: glut_max_r
    model: opensim_millard2012
    max_isometric_force: 1944.0
    optimal_fiber_length: 0.147
    tendon_slack_length: 0.127
    pennation_angle_at_optimal: 0.0
    max_contraction_velocity: 10.0
    activation_time_constant: 0.01
    deactivation_time_constant: 0.04
    minimum_activation: 0.01
    active_force_length_curve: { minimum_value: 0.0 }
    force_velocity_curve: { concentric_slope_at_vmax: 0.0, concentric_slope_near_vmax: 0.25, isometric_slope: 5.0, eccentric_slope_at_vmax: 0.0, eccentric_slope_near_vmax: 0.15, max_eccentric_velocity_force_multiplier: 1.4 }
    path:
      points:
        - { body: pelvis, position: [-0.1349, 0.0176, 0.0563] }    # glut_max_r-P1
        - { body: pelvis, position: [-0.1376, -0.052, 0.0914] }    # glut_max_r-P2
        - { body: femur_r, position: [-0.0426, -0.053, 0.0293] }    # glut_max_r-P3
        - { body: femur_r, position: [-0.0156, -0.1016, 0.0419] }    # glut_max_r-P4
  - name: iliopsoas_r
    model: opensim_millard2012
    max_isometric_force: 2342.0
    optimal_fiber_length: 0.1
    tendon_slack_length: 0.16
    pennation_angle_at_optimal: 0.13962634
    max_contraction_velocity: 10.0
    activation_time_constant: 0.01
    deactivation_time_constant: 0.04
    minimum_activation: 0.01
    active_force_length_curve: { minimum_value: 0.0 }
    force_velocity_curve: { concentric_slope_at_vmax: 0.0, concentric_slope_near_vmax: 0.25, isometric_slope: 5.0, eccentric_slope_at_vmax: 0.0, eccentric_slope_near_vmax: 0.15, max_eccentric_velocity_force_multiplier: 1.4 }
    path:
      points:
        - { body: pelvis, position: [-0.0647, 0.0887, 0.0289] }    # psoas_r-P1
        - { body: pelvis, position: [-0.0238, -0.057, 0.0759] }    # psoas_r-P2
        - { body: pelvis, position: [-0.0288, -0.0805, 0.0816], active_when: { coordinate: hip_flexion_r, range: [-1.5708, 0.785398] } }    # psoas_r-P3
        - { body: femur_r, position: [0.0016, -0.0507, 0.0038] }    # psoas_r-P4
        - { body: femur_r, position: [-0.0188, -0.0597, 0.0104] }    # psoas_r-P5
  - name: rect_fem_r
    model: opensim_millard2012
    max_isometric_force: 1169.0
    optimal_fiber_length: 0.114
    tendon_slack_length: 0.31
    pennation_angle_at_optimal: 0.08726646
    max_contraction_velocity: 10.0
    activation_time_constant: 0.01
    deactivation_time_constant: 0.04
    minimum_activation: 0.01
    active_force_length_curve: { minimum_value: 0.0 }
    force_velocity_curve: { concentric_slope_at_vmax: 0.0, concentric_slope_near_vmax: 0.25, isometric_slope: 5.0, eccentric_slope_at_vmax: 0.0, eccentric_slope_near_vmax: 0.15, max_eccentric_velocity_force_multiplier: 1.4 }
    path:
      points:
        - { body: pelvis, position: [-0.0295, -0.0311, 0.0968] }    # rect_fem_r-P1
        - { body: femur_r_distal, position: [0.0334, -0.0030000000000000027, 0.0019], active_when: { coordinate: knee_angle_r, range: [-2.61799, -1.45997] } }    # rect_fem_r-P2
        - body: tibia_r_proximal    # rect_fem_r-P3
          moving:
            x: { coordinate: knee_angle_r, function: { simm_spline: { x: [-2.0944, -1.99997, -1.5708, -1.45752, -1.39626, -1.0472, -0.698132, -0.526391, -0.349066, -0.174533, 0.0, 0.00017453, 0.00034907, 0.0279253, 0.0872665, 0.174533, 2.0944], y: [0.0155805, 0.0179938, 0.0275081, 0.0296564, 0.0307615, 0.0365695, 0.0422074, 0.0450902, 0.048391, 0.0534299, 0.0617576, 0.0617669, 0.0617762, 0.0633083, 0.066994, 0.0733035, 0.0573481] } } }
            y: { coordinate: knee_angle_r, function: { simm_spline: { x: [-2.0944, -1.99997, -1.5708, -1.45752, -1.39626, -1.0472, -0.698132, -0.526391, -0.349066, -0.174533, 0.0, 0.00017453, 0.00034907, 0.0279253, 0.0872665, 0.174533, 2.0944], y: [0.0234116, 0.0237613, 0.0251141, 0.0252795, 0.0253146, 0.0249184, 0.0242373, 0.0238447, 0.0234197, 0.0227644, 0.020984, 0.0209814, 0.0209788, 0.0205225, 0.0191754, 0.0159554, -0.0673774] } } }
            z: { coordinate: knee_angle_r, function: { simm_spline: { x: [-2.0944, 0.1745], y: [0.0014, 0.0014] } } }
  - name: vasti_r
    model: opensim_millard2012
    max_isometric_force: 5000.0
    optimal_fiber_length: 0.087
    tendon_slack_length: 0.136
    pennation_angle_at_optimal: 0.05235988
    max_contraction_velocity: 10.0
    activation_time_constant: 0.01
    deactivation_time_constant: 0.04
    minimum_activation: 0.01
    active_force_length_curve: { minimum_value: 0.0 }
    force_velocity_curve: { concentric_slope_at_vmax: 0.0, concentric_slope_near_vmax: 0.25, isometric_slope: 5.0, eccentric_slope_at_vmax: 0.0, eccentric_slope_near_vmax: 0.15, max_eccentric_velocity_force_multiplier: 1.4 }
    path:
      points:
        - { body: femur_r, position: [0.029, -0.1924, 0.031] }    # vas_int_r-P1
        - { body: femur_r, position: [0.0335, -0.2084, 0.0285] }    # vas_int_r-P2
        - { body: femur_r_distal, position: [0.0343, -0.0030000000000000027, 0.0055], active_when: { coordinate: knee_angle_r, range: [-2.61799, -1.42] } }    # vas_int_r-P3
        - body: tibia_r_proximal    # vas_int_r-P4
          moving:
            x: { coordinate: knee_angle_r, function: { simm_spline: { x: [-2.0944, -1.99997, -1.5708, -1.45752, -1.39626, -1.0472, -0.698132, -0.526391, -0.349066, -0.174533, 0.0, 0.00017453, 0.00034907, 0.0279253, 0.0872665, 0.174533, 2.0944], y: [0.0082733, 0.0106866, 0.0202042, 0.022353, 0.0234583, 0.0292715, 0.0349465, 0.037871, 0.0412569, 0.0465287, 0.0554632, 0.0554735, 0.0554837, 0.0571717, 0.061272, 0.0684368, 0.0648818] } } }
            y: { coordinate: knee_angle_r, function: { simm_spline: { x: [-2.0944, -1.99997, -1.5708, -1.45752, -1.39626, -1.0472, -0.698132, -0.526391, -0.349066, -0.174533, 0.0, 0.00017453, 0.00034907, 0.0279253, 0.0872665, 0.174533, 2.0944], y: [0.025599, 0.0259487, 0.0273124, 0.0274796, 0.0275151, 0.0271363, 0.0265737, 0.0263073, 0.0261187, 0.0260129, 0.0252923, 0.0252911, 0.0252898, 0.0250526, 0.0242191, 0.0218288, -0.0685706] } } }
            z: { coordinate: knee_angle_r, function: { simm_spline: { x: [-2.0944, 2.0944], y: [0.0018, 0.0018] } } }
  - name: gastroc_r
    model: opensim_millard2012
    max_isometric_force: 2500.0
    optimal_fiber_length: 0.06
    tendon_slack_length: 0.39
    pennation_angle_at_optimal: 0.29670597
    max_contraction_velocity: 10.0
    activation_time_constant: 0.01
    deactivation_time_constant: 0.04
    minimum_activation: 0.01
    active_force_length_curve: { minimum_value: 0.0 }
    force_velocity_curve: { concentric_slope_at_vmax: 0.0, concentric_slope_near_vmax: 0.25, isometric_slope: 5.0, eccentric_slope_at_vmax: 0.0, eccentric_slope_near_vmax: 0.15, max_eccentric_velocity_force_multiplier: 1.4 }
    path:
      points:
        - { body: femur_r, position: [-0.019, -0.3929, -0.0235] }    # med_gas_r-P1
        - { body: femur_r_distal, position: [-0.03, -0.0021999999999999797, -0.0258], active_when: { coordinate: knee_angle_r, range: [-0.785398, 0.174533] } }    # med_gas_r-P2
        - { body: calcn_r, position: [0.0, 0.031, -0.0053] }    # med_gas_r-P3
  - name: soleus_r
    model: opensim_millard2012
    max_isometric_force: 5137.0
    optimal_fiber_length: 0.05
    tendon_slack_length: 0.25
    pennation_angle_at_optimal: 0.43633231
    max_contraction_velocity: 10.0
    activation_time_constant: 0.01
    deactivation_time_constant: 0.04
    minimum_activation: 0.01
    active_force_length_curve: { minimum_value: 0.0 }
    force_velocity_curve: { concentric_slope_at_vmax: 0.0, concentric_slope_near_vmax: 0.25, isometric_slope: 5.0, eccentric_slope_at_vmax: 0.0, eccentric_slope_near_vmax: 0.15, max_eccentric_velocity_force_multiplier: 1.4 }
    path:
      points:
        - { body: tibia_r, position: [-0.0024, -0.1533, 0.0071] }    # soleus_r-P1
        - { body: calcn_r, position: [0.0, 0.031, -0.0053] }    # soleus_r-P2
  - name: tib_ant_r
    model: opensim_millard2012
    max_isometric_force: 3000.0
    optimal_fiber_length: 0.098
    tendon_slack_length: 0.223
    pennation_angle_at_optimal: 0.08726646
    max_contraction_velocity: 10.0
    activation_time_constant: 0.01
    deactivation_time_constant: 0.04
    minimum_activation: 0.01
    active_force_length_curve: { minimum_value: 0.0 }
    force_velocity_curve: { concentric_slope_at_vmax: 0.0, concentric_slope_near_vmax: 0.25, isometric_slope: 5.0, eccentric_slope_at_vmax: 0.0, eccentric_slope_near_vmax: 0.15, max_eccentric_velocity_force_multiplier: 1.4 }
    path:
      points:
        - { body: tibia_r, position: [0.0179, -0.1624, 0.0115] }    # tib_ant_r-P1
        - { body: tibia_r, position: [0.0329, -0.3951, -0.0177] }    # tib_ant_r-P2
        - { body: calcn_r, position: [0.1166, 0.0178, -0.0305] }    # tib_ant_r-P3
  - name: hamstrings_l
    model: opensim_millard2012
    max_isometric_force: 2700.0
    optimal_fiber_length: 0.109
    tendon_slack_length: 0.326
    pennation_angle_at_optimal: 0.0
    max_contraction_velocity: 10.0
    activation_time_constant: 0.01
    deactivation_time_constant: 0.04
    minimum_activation: 0.01
    active_force_length_curve: { minimum_value: 0.0 }
    force_velocity_curve: { concentric_slope_at_vmax: 0.0, concentric_slope_near_vmax: 0.25, isometric_slope: 5.0, eccentric_slope_at_vmax: 0.0, eccentric_slope_near_vmax: 0.15, max_eccentric_velocity_force_multiplier: 1.4 }
    path:
      points:
        - { body: pelvis, position: [-0.12596, -0.10257, -0.06944] }    # bifemlh_l-P1
        - { body: tibia_l, position: [-0.0301, -0.036, -0.02943] }    # bifemlh_l-P2
        - { body: tibia_l, position: [-0.0234, -0.0563, -0.0343] }    # bifemlh_l-P3
  - name: bifemsh_l
    model: opensim_millard2012
    max_isometric_force: 804.0
    optimal_fiber_length: 0.173
    tendon_slack_length: 0.089
    pennation_angle_at_optimal: 0.40142573
    max_contraction_velocity: 10.0
    activation_time_constant: 0.01
    deactivation_time_constant: 0.04
    minimum_activation: 0.01
    active_force_length_curve: { minimum_value: 0.0 }
    force_velocity_curve: { concentric_slope_at_vmax: 0.0, concentric_slope_near_vmax: 0.25, isometric_slope: 5.0, eccentric_slope_at_vmax: 0.0, eccentric_slope_near_vmax: 0.15, max_eccentric_velocity_force_multiplier: 1.4 }
    path:
      points:
        - { body: femur_l, position: [0.005, -0.2111, -0.0234] }    # bifemsh_l-P1
        - { body: tibia_l, position: [-0.0301, -0.036, -0.02943] }    # bifemsh_l-P2
        - { body: tibia_l, position: [-0.0234, -0.0563, -0.0343] }    # bifemsh_l-P3
  - name: glut_max_l
    model: opensim_millard2012
    max_isometric_force: 1944.0
    optimal_fiber_length: 0.147
    tendon_slack_length: 0.127
    pennation_angle_at_optimal: 0.0
    max_contraction_velocity: 10.0
    activation_time_constant: 0.01
    deactivation_time_constant: 0.04
    minimum_activation: 0.01
    active_force_length_curve: { minimum_value: 0.0 }
    force_velocity_curve: { concentric_slope_at_vmax: 0.0, concentric_slope_near_vmax: 0.25, isometric_slope: 5.0, eccentric_slope_at_vmax: 0.0, eccentric_slope_near_vmax: 0.15, max_eccentric_velocity_force_multiplier: 1.4 }
    path:
      points:
        - { body: pelvis, position: [-0.1349, 0.0176, -0.0563] }    # glut_max_l-P1
        - { body: pelvis, position: [-0.1376, -0.052, -0.0914] }    # glut_max_l-P2
        - { body: femur_l, position: [-0.0426, -0.053, -0.0293] }    # glut_max_l-P3
        - { body: femur_l, position: [-0.0156, -0.1016, -0.0419] }    # glut_max_l-P4
  - name: iliopsoas_l
    model: opensim_millard2012
    max_isometric_force: 2342.0
    optimal_fiber_length: 0.1
    tendon_slack_length: 0.16
    pennation_angle_at_optimal: 0.13962634
    max_contraction_velocity: 10.0
    activation_time_constant: 0.01
    deactivation_time_constant: 0.04
    minimum_activation: 0.01
    active_force_length_curve: { minimum_value: 0.0 }
    force_velocity_curve: { concentric_slope_at_vmax: 0.0, concentric_slope_near_vmax: 0.25, isometric_slope: 5.0, eccentric_slope_at_vmax: 0.0, eccentric_slope_near_vmax: 0.15, max_eccentric_velocity_force_multiplier: 1.4 }
    path:
      points:
        - { body: pelvis, position: [-0.0647, 0.0887, -0.0289] }    # psoas_l-P1
        - { body: pelvis, position: [-0.0238, -0.057, -0.0759] }    # psoas_l-P2
        - { body: pelvis, position: [-0.0288, -0.0805, -0.0816], active_when: { coordinate: hip_flexion_l, range: [-1.5708, 0.785398] } }    # psoas_l-P3
        - { body: femur_l, position: [0.0016, -0.0507, -0.0038] }    # psoas_l-P4
        - { body: femur_l, position: [-0.0188, -0.0597, -0.0104] }    # psoas_l-P5
  - name: rect_fem_l
    model: opensim_millard2012
    max_isometric_force: 1169.0
    optimal_fiber_length: 0.114
    tendon_slack_length: 0.31
    pennation_angle_at_optimal: 0.08726646
    max_contraction_velocity: 10.0
    activation_time_constant: 0.01
    deactivation_time_constant: 0.04
    minimum_activation: 0.01
    active_force_length_curve: { minimum_value: 0.0 }
    force_velocity_curve: { concentric_slope_at_vmax: 0.0, concentric_slope_near_vmax: 0.25, isometric_slope: 5.0, eccentric_slope_at_vmax: 0.0, eccentric_slope_near_vmax: 0.15, max_eccentric_velocity_force_multiplier: 1.4 }
    path:
      points:
        - { body: pelvis, position: [-0.0295, -0.0311, -0.0968] }    # rect_fem_l-P1
        - { body: femur_l, position: [0.0334, -0.403, -0.0019], active_when: { coordinate: knee_angle_l, range: [-2.61799, -1.45997] } }    # rect_fem_l-P2
        - body: tibia_l    # rect_fem_l-P3
          moving:
            x: { coordinate: knee_angle_l, function: { simm_spline: { x: [-2.0944, -1.99997, -1.5708, -1.45752, -1.39626, -1.0472, -0.698132, -0.526391, -0.349066, -0.174533, 0.0, 0.00017453, 0.00034907, 0.0279253, 0.0872665, 0.174533, 2.0944], y: [0.0155805, 0.0179938, 0.0275081, 0.0296564, 0.0307615, 0.0365695, 0.0422074, 0.0450902, 0.048391, 0.0534299, 0.0617576, 0.0617669, 0.0617762, 0.0633083, 0.066994, 0.0733035, 0.0573481] } } }
            y: { coordinate: knee_angle_l, function: { simm_spline: { x: [-2.0944, -1.99997, -1.5708, -1.45752, -1.39626, -1.0472, -0.698132, -0.526391, -0.349066, -0.174533, 0.0, 0.00017453, 0.00034907, 0.0279253, 0.0872665, 0.174533, 2.0944], y: [0.0234116, 0.0237613, 0.0251141, 0.0252795, 0.0253146, 0.0249184, 0.0242373, 0.0238447, 0.0234197, 0.0227644, 0.020984, 0.0209814, 0.0209788, 0.0205225, 0.0191754, 0.0159554, -0.0673774] } } }
            z: { coordinate: knee_angle_l, function: { simm_spline: { x: [-2.0944, 0.1745], y: [-0.0014, -0.0014] } } }
  - name: vasti_l
    model: opensim_millard2012
    max_isometric_force: 5000.0
    optimal_fiber_length: 0.087
    tendon_slack_length: 0.136
    pennation_angle_at_optimal: 0.05235988
    max_contraction_velocity: 10.0
    activation_time_constant: 0.01
    deactivation_time_constant: 0.04
    minimum_activation: 0.01
    active_force_length_curve: { minimum_value: 0.0 }
    force_velocity_curve: { concentric_slope_at_vmax: 0.0, concentric_slope_near_vmax: 0.25, isometric_slope: 5.0, eccentric_slope_at_vmax: 0.0, eccentric_slope_near_vmax: 0.15, max_eccentric_velocity_force_multiplier: 1.4 }
    path:
      points:
        - { body: femur_l, position: [0.029, -0.1924, -0.031] }    # vas_int_l-P1
        - { body: femur_l, position: [0.0335, -0.2084, -0.0285] }    # vas_int_l-P2
        - { body: femur_l, position: [0.0343, -0.403, -0.0055], active_when: { coordinate: knee_angle_l, range: [-2.61799, -1.42] } }    # vas_int_l-P3
        - body: tibia_l    # vas_int_l-P4
          moving:
            x: { coordinate: knee_angle_l, function: { simm_spline: { x: [-2.0944, -1.99997, -1.5708, -1.45752, -1.39626, -1.0472, -0.698132, -0.526391, -0.349066, -0.174533, 0.0, 0.00017453, 0.00034907, 0.0279253, 0.0872665, 0.174533, 2.0944], y: [0.0082733, 0.0106866, 0.0202042, 0.022353, 0.0234583, 0.0292715, 0.0349465, 0.037871, 0.0412569, 0.0465287, 0.0554632, 0.0554735, 0.0554837, 0.0571717, 0.061272, 0.0684368, 0.0648818] } } }
            y: { coordinate: knee_angle_l, function: { simm_spline: { x: [-2.0944, -1.99997, -1.5708, -1.45752, -1.39626, -1.0472, -0.698132, -0.526391, -0.349066, -0.174533, 0.0, 0.00017453, 0.00034907, 0.0279253, 0.0872665, 0.174533, 2.0944], y: [0.025599, 0.0259487, 0.0273124, 0.0274796, 0.0275151, 0.0271363, 0.0265737, 0.0263073, 0.0261187, 0.0260129, 0.0252923, 0.0252911, 0.0252898, 0.0250526, 0.0242191, 0.0218288, -0.0685706] } } }
            z: { coordinate: knee_angle_l, function: { simm_spline: { x: [-2.0944, 2.0944], y: [-0.0018, -0.0018] } } }
  - name: gastroc_l
    model: opensim_millard2012
    max_isometric_force: 2500.0
    optimal_fiber_length: 0.06
    tendon_slack_length: 0.39
    pennation_angle_at_optimal: 0.29670597
    max_contraction_velocity: 10.0
    activation_time_constant: 0.01
    deactivation_time_constant: 0.04
    minimum_activation: 0.01
    active_force_length_curve: { minimum_value: 0.0 }
    force_velocity_curve: { concentric_slope_at_vmax: 0.0, concentric_slope_near_vmax: 0.25, isometric_slope: 5.0, eccentric_slope_at_vmax: 0.0, eccentric_slope_near_vmax: 0.15, max_eccentric_velocity_force_multiplier: 1.4 }
    path:
      points:
        - { body: femur_l, position: [-0.019, -0.3929, 0.0235] }    # med_gas_l-P1
        - { body: femur_l, position: [-0.03, -0.4022, 0.0258], active_when: { coordinate: knee_angle_l, range: [-0.785398, 0.174533] } }    # med_gas_l-P2
        - { body: calcn_l, position: [0.0, 0.031, 0.0053] }    # med_gas_l-P3
  - name: soleus_l
    model: opensim_millard2012
    max_isometric_force: 5137.0
    optimal_fiber_length: 0.05
    tendon_slack_length: 0.25
    pennation_angle_at_optimal: 0.43633231
    max_contraction_velocity: 10.0
    activation_time_constant: 0.01
    deactivation_time_constant: 0.04
    minimum_activation: 0.01
    active_force_length_curve: { minimum_value: 0.0 }
    force_velocity_curve: { concentric_slope_at_vmax: 0.0, concentric_slope_near_vmax: 0.25, isometric_slope: 5.0, eccentric_slope_at_vmax: 0.0, eccentric_slope_near_vmax: 0.15, max_eccentric_velocity_force_multiplier: 1.4 }
    path:
      points:
        - { body: tibia_l, position: [-0.0024, -0.1533, -0.0071] }    # soleus_l-P1
        - { body: calcn_l, position: [0.0, 0.031, 0.0053] }    # soleus_l-P2
  - name: tib_ant_l
    model: opensim_millard2012
    max_isometric_force: 3000.0
    optimal_fiber_length: 0.098
    tendon_slack_length: 0.223
    pennation_angle_at_optimal: 0.08726646
    max_contraction_velocity: 10.0
    activation_time_constant: 0.01
    deactivation_time_constant: 0.04
    minimum_activation: 0.01
    active_force_length_curve: { minimum_value: 0.0 }
    force_velocity_curve: { concentric_slope_at_vmax: 0.0, concentric_slope_near_vmax: 0.25, isometric_slope: 5.0, eccentric_slope_at_vmax: 0.0, eccentric_slope_near_vmax: 0.15, max_eccentric_velocity_force_multiplier: 1.4 }
    path:
      points:
        - { body: tibia_l, position: [0.0179, -0.1624, -0.0115] }    # tib_ant_l-P1
        - { body: tibia_l, position: [0.0329, -0.3951, 0.0177] }    # tib_ant_l-P2
        - { body: calcn_l, position: [0.1166, 0.0178, 0.0305] }    # tib_ant_l-P3
import:
  source: gait10dof18musc.osim
  left_out: []
  approximated:
    - { element: CustomJoint, name: "knee_r", line: 814, reason: "parent frame moved 0.39582069644835033 m along the flexible `femur_r` to station 0.39582069644835033 (where its child sits at the default coordinates), translations reduced by the same offset: the same pose, but the child hangs from the bent bone there" }
    - { element: MovingPathPoint, name: "rect_fem_r-P3", line: 1861, reason: "on the flexible `tibia_r`: carried by its rigid end link at the clamp, so it does not follow the bone's bending" }
    - { element: MovingPathPoint, name: "vas_int_r-P4", line: 1983, reason: "on the flexible `tibia_r`: carried by its rigid end link at the clamp, so it does not follow the bone's bending" }
    - { element: "flexible body end", name: "femur_r_distal", line: 102, reason: "what the .osim fixes in this body beyond the flexible beam's tip is on a rigid end link fixed to the tip (it moves with the tip's deflection and slope)" }
    - { element: "flexible body end", name: "tibia_r_proximal", line: 140, reason: "what the .osim fixes in this body before the flexible beam's origin, and its MovingPathPoints, are on a rigid end link at the clamp (the clamped section neither deflects nor turns)" }
