# How far each guidance law's performance holds: the paper's disturbance scaled from 0.5× to 5×
# (random phases), Dryden wind at MIL-F-8785C's light, moderate and severe levels (mean wind
# 2, 4, 6 m/s along x; drag C_D A = 0.01 m²), plant mass ±30 % while the inner loops and the
# guidance keep the nominal 1 kg, a slower rotor (τ_m 0.02 → 0.05 s) and a guidance model whose
# gains are 20–25 % off the inner loop's, in both directions.
name: robustness
description: Disturbance amplitude 0.5–5×, Dryden wind light/moderate/severe, mass ±30 %, rotor lag, model mismatch both ways
scenarios: [../paper/scenario.yaml]
methods: [agsmc, asmc, smc_fixed, agsmc_unit, super_twisting, unsupervised]
seeds: {first: 1, count: 20}
settings:
  - sweep:
      name: amplitude
      parameter: disturbance_scale
      paths: [disturbances.0.force.0.amplitude, disturbances.0.torque.0.amplitude]
      scale: [0.5, 1, 2, 3, 5]
    set:
      disturbances:
        - type: sum_of_sines
          random_phases: true
          force: [{amplitude: [0.2, 0.2, 0.2], angular_frequency: 1}]
          torque: [{amplitude: [0.01, 0.01, 0.01], angular_frequency: 2}]
  - name: wind_light
    set:
      disturbances: [{type: dryden, level: light, mean_wind: [2, 0, 0], altitude: 1.0}]
  - name: wind_moderate
    set:
      disturbances: [{type: dryden, level: moderate, mean_wind: [4, 0, 0], altitude: 1.0}]
  - name: wind_severe
    set:
      disturbances: [{type: dryden, level: severe, mean_wind: [6, 0, 0], altitude: 1.0}]
  - sweep:
      name: mass
      parameter: plant_mass_kg
      path: vehicle.mass
      values: [0.7, 0.85, 1.15, 1.3]
    set:
      controller_vehicle: {mass: 1.0}
  - name: rotor_lag
    set:
      vehicle.rotor.time_constant: 0.05
      controller_vehicle: {mass: 1.0}
  # The guidance model's gains off the inner loop's (K3 = 3, K4 = 4.5, K1_33 = 3, K2_33 = 4.5),
  # in both directions: all scaled by 0.8 or 1.25, and the two opposed mismatches (stiffness
  # −20 % with damping +20 %, and stiffness +20 % with damping −20 %).
  - sweep:
      name: model
      parameter: guidance_model_scale
      paths: [guidance_model.stiffness, guidance_model.damping]
      scale: [0.8, 1.25]
    set:
      guidance_model: {stiffness: [3, 3, 3, 3], damping: [4.5, 4.5, 4.5, 4.5]}
  - name: model_mismatch
    set:
      guidance_model: {stiffness: [2.4, 2.4, 2.4, 2.4], damping: [5.4, 5.4, 5.4, 5.4]}
  - name: model_mismatch_mirror
    set:
      guidance_model: {stiffness: [3.6, 3.6, 3.6, 3.6], damping: [3.6, 3.6, 3.6, 3.6]}
trajectories: {seed: 1, settings: [wind_moderate]}
quick:
  seeds: 1
  waypoints: 1
  duration: 8
  settings: [amplitude=5, wind_severe, mass=1.3, model=0.8, model=1.25]
