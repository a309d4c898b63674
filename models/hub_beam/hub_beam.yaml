# A uniform cantilever beam on a rotating hub, the spin-up benchmark of
# T. R. Kane, R. R. Ryan and A. K. Banerjee, "Dynamics of a cantilever beam
# attached to a moving base", Journal of Guidance, Control, and Dynamics 10(2),
# 139-151 (1987): L = 10 m, E = 7e10 Pa, I = 2e-7 m^4 (EI = 1.4e4 N m^2),
# rho A = 1.2 kg/m. Undamped: every bending mode is a pure oscillation, the
# test of an integrator's stability on undamped stiff modes. Format:
# docs/model-format.md.
name: hub_beam
urdf: hub_beam.urdf
gravity: [0.0, 0.0, 0.0]          # m/s^2: the beam turns in the horizontal plane (KRB 1987)

flexible_links:
  - link: beam
    length: 10.0                  # m (KRB 1987)
    axis: [1, 0, 0]               # link frame: the beam along x from the hub axis (convention)
    bending_direction: [0, 1, 0]  # link frame: in the plane of rotation, toward +y (convention)
    youngs_modulus: 7.0e10        # Pa (KRB 1987)
    second_moment_of_area: 2.0e-7 # m^4 (KRB 1987)
    mass_per_length: 1.2          # kg/m (KRB 1987)
    surface_distance: 0.0224      # m, MODELLING CHOICE: the radius of a solid circle of I = 2e-7 m^4
                                  #   (KRB give no section shape)
    elements: 10                  # Hermite elements
    damping: 0.0                  # N s/m^2: undamped
    geometric_stiffening: true    # the centrifugal stiffening that keeps the beam bounded above its
                                  #   first non-rotating frequency (3.76 rad/s), as KRB show
