# Where the AGSMC stops working. The paper warns that ε1 must be tuned precisely: too small and
# the x–y command violates the time-scale separation with the attitude loop (κ1 runs away), too
# large and the disturbance leaks through. The reference-filter pole sets how fast the commands
# must be followed; docs/model.md §7 expects κ1 to run away at p = 2 rad/s. Random phases, 10 seeds.
name: tuning
description: AGSMC boundary layer ε1 and reference-filter pole p, where the AGSMC stops working
scenarios: [../paper/scenario.yaml]
methods: [agsmc, super_twisting, unsupervised]
seeds: {first: 1, count: 10}
settings:
  - sweep:
      name: epsilon1
      parameter: epsilon1
      path: guidance.agsmc.epsilon.0
      values: [0.005, 0.01, 0.02, 0.04, 0.081, 0.15, 0.3, 0.6]
    set: &disturbance
      disturbances:
        - type: sum_of_sines
          random_phases: true
          force: [{amplitude: [0.2, 0.2, 0.2], angular_frequency: 1}]
          torque: [{amplitude: [0.01, 0.01, 0.01], angular_frequency: 2}]
  - sweep:
      name: pole
      parameter: reference_pole_rad_s
      path: reference.pole
      values: [0.5, 1, 1.5, 2, 3, 4]
    set: *disturbance
trajectories: {seed: 1, settings: [pole=2]}
quick:
  seeds: 1
  duration: 6
  settings: [epsilon1=0.01, epsilon1=0.6, pole=3]
