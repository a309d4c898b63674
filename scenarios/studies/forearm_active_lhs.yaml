# How the active forearm's peak bone strain depends on bone stiffness, biceps
# strength and tendon compliance: 64 Latin-hypercube samples of the run of
# scenarios/forearm_active.yaml (paper Figs. 5-7).
#   sinew sweep scenarios/studies/forearm_active_lhs.yaml
#   sinew sweep report out/forearm_active_lhs
description: Forearm E, biceps F_max and tendon strain at F_max, 64 LHS samples.
scenario: ../forearm_active.yaml
design: joint
sampling: latin_hypercube
samples: 64
seed: 1
parameters:
  # Pa: cortical bone longitudinal modulus, 15-20 GPa (the model's 17 GPa in the middle).
  - path: model.flexible_links.forearm.youngs_modulus
    distribution: { uniform: { low: 15.0e9, high: 20.0e9 } }
  # factor of the model's 624.3 N: strength varies between people by tens of percent.
  - path: model.muscles.biceps.max_isometric_force
    mode: scale
    distribution: { log_normal: { median: 1.0, sigma: 0.2 } }
  # -: tendon strain at maximum isometric force (the model's 0.033, arm26).
  - path: model.muscles.biceps.tendon.strain_at_max_force
    distribution: { normal: { mean: 0.033, sd: 0.004 } }
