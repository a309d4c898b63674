# Flexible bones for the arm26 import (sinew import, docs/model-format.md "Importing OpenSim models").
# The humerus is a beam clamped at the glenohumeral centre (the r_humerus origin), hanging along
# -y of the OpenSim frame (y up, x forward, z to the right) to the elbow centre, 0.2904 m below
# (arm26's r_elbow parent frame). The section values are those of models/arm_shoulder (its README,
# "Flexible links", gives each value's source and how sure it is):
#   E, G      cortical bone, 17 GPa and 3.3 GPa: Reilly D.T., Burstein A.H., "The elastic and
#             ultimate properties of compact bone tissue", J Biomech 8:393-405, 1975 (human femoral
#             cortical bone, longitudinal tension and torsion).
#   section   an elliptic cortical tube of outer semi-axes 10 mm (AP) x 11.5 mm (ML), cortex 3.5 mm:
#             I = pi/4 (b a^3 - b_i a_i^3) toward AP, pi/4 (a b^3 - a_i b_i^3) toward ML, area
#             pi (a b - a_i b_i), J ~ I1 + I2. Textbook-sized midshaft dimensions, not a measured
#             table (uncertain, +-30 %).
#   damping   MODELLING CHOICE, as models/arm_shoulder: 5 % of critical at the first bending,
#             torsional and axial modes; Rayleigh 2e-4 s against the element modes.
# What arm26 fixes in the humerus above the glenohumeral centre (the humeral-head wrap ellipsoid,
# path points on the head) goes to the rigid end link r_humerus_proximal at the clamp.
flexible_links:
  - link: r_humerus
    length: 0.2904                 # m, glenohumeral centre to the elbow centre (arm26)
    axis: [0, -1, 0]               # down the humerus in the OpenSim body frame
    bending_direction: [1, 0, 0]   # antero-posterior; e_n = axis x b = +z, medio-lateral
    youngs_modulus: 17.0e9         # Pa (Reilly & Burstein 1975)
    second_moment_of_area: 7.31e-9     # m^4, toward AP (elliptic tube above)
    second_moment_of_area_2: 9.33e-9   # m^4, toward ML
    bending_planes: 2
    torsion:
      shear_modulus: 3.3e9         # Pa (Reilly & Burstein 1975)
      torsion_constant: 1.664e-8   # m^4, ~ I1 + I2 of the tube
      rotary_inertia_per_length: 0.015671   # kg m = arm26 r_humerus long-axis inertia 0.004551 kg m^2 / 0.2904 m
      damping: 3.1e-4              # s, 5 % at the first torsional mode (320 rad/s)
    axial:
      area: 1.979e-4               # m^2, cortical area of the tube
      damping: 2.55e-5             # s, 5 % at the first axial mode (3915 rad/s)
    surface_distance: 0.010        # m, AP outer semi-axis
    surface_distance_2: 0.0115     # m, ML outer semi-axis
    elements: 4
    damping: 118.0                 # N s/m^2, 5 % at the clamped-free first bending mode (183 rad/s)
    stiffness_damping: 2.0e-4      # s, Rayleigh bending damping (models/arm_shoulder README)
    yield_strain: 0.008            # cortical bone tensile yield 0.7-0.8 % (Reilly & Burstein 1975: ~0.7 %)
