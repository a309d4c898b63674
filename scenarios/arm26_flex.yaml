# arm26 imported from OpenSim (models/arm26, `sinew import` with the flexible humerus of
# models/arm26/overlay.yaml): elbow flexion by a biceps-brachialis burst, then a triceps burst,
# from the default pose (shoulder 0, elbow 0, hanging), muscles from the floor excitation 0.05.
# The excitations follow the arm26 forward run of tests/fixtures/opensim/arm26/forward.json
# (floor 0.05, bursts 0.2-0.4 s and 0.5-0.7 s), here as steps.
description: >-
  arm26 with a flexible humerus: biceps/brachialis burst 0.2-0.4 s, triceps burst 0.5-0.7 s.
model: ../models/arm26/arm26.yaml
duration: 0.8                 # s
output_interval: 0.002        # s
initial_state:
  flex: static                # humerus bent by gravity and the muscles at t = 0, joints held
excitations:
  BIClong:  { step: { value: 0.25, start: 0.2, end: 0.4, base: 0.05 } }
  BICshort: { step: { value: 0.25, start: 0.2, end: 0.4, base: 0.05 } }
  BRA:      { step: { value: 0.25, start: 0.2, end: 0.4, base: 0.05 } }
  TRIlong:  { step: { value: 0.15, start: 0.5, end: 0.7, base: 0.05 } }
  TRIlat:   { step: { value: 0.15, start: 0.5, end: 0.7, base: 0.05 } }
  TRImed:   { step: { value: 0.15, start: 0.5, end: 0.7, base: 0.05 } }
integrator:
  method: bdf
  rtol: 1.0e-6
  atol: 1.0e-8
