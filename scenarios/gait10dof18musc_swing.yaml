# gait10dof18musc imported from OpenSim (models/gait10dof18musc, `sinew import` with the flexible
# right femur and tibia of models/gait10dof18musc/overlay.yaml): the pelvis held still by drives
# (as the OpenSim forward run of tests/fixtures/opensim/gait10dof18musc/forward.json locks it; the
# model has no ground contact), the right leg swung forward by an iliopsoas burst with the knee
# extended by the vasti, from the default pose with a floor excitation 0.05.
description: >-
  gait10dof18musc with a flexible right femur and tibia, pelvis held: right hip flexion swing.
model: ../models/gait10dof18musc/gait10dof18musc.yaml
duration: 0.25                # s
output_interval: 0.002        # s
drives:                       # held at constant values (rad, m)
  pelvis_tilt: { kind: constant_velocity, from: 0.0, rate: 0.0 }
  pelvis_tx: { kind: constant_velocity, from: 0.0, rate: 0.0 }
  pelvis_ty: { kind: constant_velocity, from: 0.95, rate: 0.0 }   # m, as the OpenSim forward run
  lumbar_extension: { kind: constant_velocity, from: 0.0, rate: 0.0 }
initial_state:
  flex: static                # bones bent by gravity and the muscles at t = 0, joints held
excitations:
  iliopsoas_r: { step: { value: 0.5, start: 0.05, end: 0.25, base: 0.05 } }
  vasti_r: { step: { value: 0.3, start: 0.05, end: 0.25, base: 0.05 } }
integrator:
  method: bdf
  rtol: 1.0e-6
  atol: 1.0e-8
