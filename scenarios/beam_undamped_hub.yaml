# Undamped flexible beam driven by its hub: the hub's speed ramps up
# linearly from rest to 2 rad/s over 10 s (0.2 rad/s²) and then stays
# constant for 5 s.
# The Euler force of the spin-up, switched on at t = 0, bends the beam in the
# plane of rotation (static tip deflection 11 ρ Ω̇ L⁵ / (120 EI) = 0.16 m, about
# twice that dynamically); when the ramp ends the beam vibrates freely about its centrifugally
# stiffened equilibrium, undamped, for the rest of the run. An integrator
# that is not A-stable on undamped modes (BDF above order 2) must keep its
# steps short here: the step counts of the methods are in BENCHMARKS.md.
description: >-
  Undamped 10-element beam (Kane, Ryan & Banerjee 1987) spun up by its hub
  to 2 rad/s in 10 s, then turning at constant speed.
model: ../models/hub_beam/hub_beam.yaml
duration: 15.0                # s
output_interval: 0.01         # s
strain_profile_interval: 0.5  # s
drives:
  hub: { kind: ramp_velocity, from: 0.0, rate: 2.0, start: 0.0, end: 10.0 }   # rad, rad/s, s, s
integrator:                   # method: the default, radau5 (BENCHMARKS.md: BDF takes 13x the steps here)
  rtol: 1.0e-6
  atol: 1.0e-8
