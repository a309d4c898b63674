# Reaching forward while holding a 2 kg load (issue 3 §5).
# The shoulder flexes from the hanging arm to 1.2 rad (69°) along a minimum-jerk
# path (kinematic driving, Flash & Hogan 1985); the elbow is free and held by
# co-contracting elbow flexors and triceps against the load; the trunk,
# shoulder abduction/rotation and pronation are held still (driven at rest).
# Outputs: motion, bone strain along humerus and forearm, the drive torque the
# shoulder needs (<joint>.drive_force), the strain-energy split.
description: >-
  Arm reaching forward (shoulder flexion 0 -> 1.2 rad, minimum jerk over 0.8 s)
  holding a 2 kg load in the hand; elbow muscle-driven.
model: ../models/arm_shoulder/arm_shoulder.yaml
duration: 1.2                 # s
output_interval: 0.002        # s
strain_profile_interval: 0.05 # s
initial_state:
  flex: static                # bones start statically deflected under gravity, muscles and load
  joints:
    elbow: { q: 1.0, s: 0.0 } # rad, forearm forward, holding the load
payloads:
  - { body: hand, mass: 2.0, com: [0.0, 0.0, -0.07], inertia: 0.002 }  # kg, m (hand frame, in the grip), kg m²
drives:
  trunk: { kind: constant_velocity, from: 0.0, rate: 0.0 }
  shoulder_flexion: { kind: min_jerk, from: 0.0, to: 1.2, start: 0.1, end: 0.9 }
  shoulder_abduction: { kind: constant_velocity, from: 0.0, rate: 0.0 }
  shoulder_rotation: { kind: constant_velocity, from: 0.0, rate: 0.0 }
  radioulnar: { kind: constant_velocity, from: 0.0, rate: 0.0 }
excitations:
  # Co-contraction: net flexor torque ≈ 8 N m at a horizontal forearm (2 kg at
  # 0.3 m plus the forearm), flexor moment arms ≈ 40 mm (Pigeon 1996 at 90°).
  BIClong: { constant: 0.12 }
  BICshort: { constant: 0.12 }
  BRA: { constant: 0.12 }
  BRD: { constant: 0.10 }
  TRIlong: { constant: 0.08 }
  TRIlat: { constant: 0.08 }
  TRImed: { constant: 0.08 }
integrator:
  method: bdf
  rtol: 1.0e-4
  atol: 1.0e-6
