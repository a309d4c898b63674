# Flexible bones for the gait10dof18musc import (sinew import, docs/model-format.md "Importing
# OpenSim models"): the right femur and tibia. Each is a beam clamped at its body origin (the hip
# centre, the knee's tibial frame) along -y of the OpenSim body frame (y up, x forward, z right).
# The importer moves the knee's parent frame from the hip centre to the station of the tibia's origin
# (0.3966 m at the default knee angle), so the tibia hangs from the bent femur there.
#   E          17 GPa, human femoral cortical bone in longitudinal tension: Reilly D.T., Burstein A.H.,
#              "The elastic and ultimate properties of compact bone tissue", J Biomech 8:393-405, 1975.
#   sections   elliptic cortical tubes, I = pi/4 (b a^3 - b_i a_i^3) toward AP and pi/4 (a b^3 - a_i b_i^3)
#              toward ML (a: AP, b: ML outer semi-axes; a_i, b_i: less the cortical thickness), area
#              pi (a b - a_i b_i). MODELLING CHOICE of dimensions sized to adult midshafts, not a measured
#              table (uncertain, +-30 %):
#     femur    outer 29 mm (AP) x 27 mm (ML), cortex 6 mm: I_AP 2.87e-8, I_ML 2.52e-8 m^4, area 4.15e-4 m^2.
#              Check: the regression of Friedl et al. (CT of 206 femora, "Estimation of femoral second
#              moments of area from shaft's external dimensions", American Association of Physical
#              Anthropologists annual meeting 2012), J = -120859 + 3121 AP + 2929 ML [mm^4, mm], gives
#              J = 4.87e-8 m^4 for these diameters, against I_AP + I_ML = 5.39e-8 (11 % higher).
#     tibia    outer 30 mm (AP) x 22 mm (ML), cortex 5 mm: I_AP 2.44e-8, I_ML 1.40e-8 m^4, area 3.30e-4 m^2.
#              The tibial midshaft is antero-posteriorly elongated (Capozza R.F. et al., "Structural
#              analysis of the human tibia by tomographic (pQCT) serial scans", J Anat 216:470-481, 2010).
#   damping    MODELLING CHOICE, as models/arm_shoulder: gamma for 5 % of critical at the clamped-free
#              first bending mode omega = 3.516 sqrt(EI/(rho L^4)) (femur 101 rad/s, tibia 132 rad/s,
#              rho = the OpenSim body mass / length); Rayleigh 2e-4 s against the element modes.
# Mass per length defaults to the OpenSim body mass / length (soft tissue included, uniform).
flexible_links:
  - link: femur_r
    length: 0.40                   # m, hip centre to the knee (the tibia origin is 0.3966 m below at knee 0)
    axis: [0, -1, 0]
    bending_direction: [1, 0, 0]   # antero-posterior (the sagittal plane of this planar model)
    youngs_modulus: 17.0e9         # Pa (Reilly & Burstein 1975)
    second_moment_of_area: 2.87e-8     # m^4, toward AP
    second_moment_of_area_2: 2.52e-8   # m^4, toward ML
    bending_planes: 2
    surface_distance: 0.0145       # m, AP outer semi-axis
    surface_distance_2: 0.0135     # m, ML outer semi-axis
    axial: { area: 4.15e-4 }       # m^2, cortical area
    elements: 4
    damping: 234.0                 # N s/m^2, 2 * 0.05 * (9.3014 kg / 0.40 m) * 101 rad/s
    stiffness_damping: 2.0e-4      # s
    yield_strain: 0.008            # cortical bone tensile yield ~0.7-0.8 % (Reilly & Burstein 1975)
  - link: tibia_r
    length: 0.43                   # m, tibia origin to the ankle centre (gait10dof18musc ankle_r)
    axis: [0, -1, 0]
    bending_direction: [1, 0, 0]
    youngs_modulus: 17.0e9         # Pa (Reilly & Burstein 1975)
    second_moment_of_area: 2.44e-8     # m^4, toward AP
    second_moment_of_area_2: 1.40e-8   # m^4, toward ML
    bending_planes: 2
    surface_distance: 0.015        # m, AP outer semi-axis
    surface_distance_2: 0.011      # m, ML outer semi-axis
    axial: { area: 3.30e-4 }       # m^2, cortical area
    elements: 4
    damping: 114.0                 # N s/m^2, 2 * 0.05 * (3.7075 kg / 0.43 m) * 132 rad/s
    stiffness_damping: 2.0e-4      # s
    yield_strain: 0.008
