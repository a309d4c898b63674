# Reaching forward while holding a 2 kg load, the elbow held by feedback.
# The same reach as arm_reach_load.yaml (shoulder flexion 0 -> 1.2 rad along a
# minimum-jerk path, 2 kg in the hand, trunk, shoulder abduction/rotation and
# pronation held still), but the elbow muscles get a closed-loop excitation:
# a joint-angle PD "reflex" that holds the elbow at 1.1 rad,
#   u = clamp(base + sign (kp (1.1 - q) - kd q'), 0, 1),
# flexors with sign +1 (their excitation rises when the elbow extends below
# target), extensors with sign -1 (docs/scenario-format.md, `feedback`).
# base is the open-loop co-contraction of arm_reach_load.yaml.
description: >-
  Arm reaching forward (shoulder flexion 0 -> 1.2 rad, minimum jerk over 0.8 s)
  holding a 2 kg load in the hand; elbow held at 1.1 rad by feedback.
model: ../models/arm_shoulder/arm_shoulder.yaml
duration: 1.2                 # s
output_interval: 0.002        # s
strain_profile_interval: 0.05 # s
initial_state:
  flex: quasi_static          # bones start deflected under gravity, muscles, load and the free elbow's initial acceleration (no start-up ringing)
  joints:
    elbow: { q: 1.1, s: 0.0 } # rad, on target
payloads:
  - { body: hand, mass: 2.0, com: [0.0, 0.0, -0.07], inertia: 0.002 }  # kg, m (hand frame, in the grip), kg m²
drives:
  trunk: { kind: constant_velocity, from: 0.0, rate: 0.0 }
  shoulder_flexion: { kind: min_jerk, from: 0.0, to: 1.2, start: 0.1, end: 0.9 }
  shoulder_abduction: { kind: constant_velocity, from: 0.0, rate: 0.0 }
  shoulder_rotation: { kind: constant_velocity, from: 0.0, rate: 0.0 }
  radioulnar: { kind: constant_velocity, from: 0.0, rate: 0.0 }
excitations:
  # kp [1/rad], kd [s/rad]: 0.1 rad of error adds 0.2 to the excitation.
  BIClong:  { feedback: { joint: elbow, target: 1.1, kp: 2.0, kd: 0.2, base: 0.08, sign: 1 } }
  BICshort: { feedback: { joint: elbow, target: 1.1, kp: 2.0, kd: 0.2, base: 0.08, sign: 1 } }
  BRA:      { feedback: { joint: elbow, target: 1.1, kp: 2.0, kd: 0.2, base: 0.08, sign: 1 } }
  BRD:      { feedback: { joint: elbow, target: 1.1, kp: 2.0, kd: 0.2, base: 0.08, sign: 1 } }
  TRIlong:  { feedback: { joint: elbow, target: 1.1, kp: 2.0, kd: 0.2, base: 0.05, sign: -1 } }
  TRIlat:   { feedback: { joint: elbow, target: 1.1, kp: 2.0, kd: 0.2, base: 0.05, sign: -1 } }
  TRImed:   { feedback: { joint: elbow, target: 1.1, kp: 2.0, kd: 0.2, base: 0.05, sign: -1 } }
integrator:
  method: bdf
  rtol: 1.0e-4
  atol: 1.0e-6
