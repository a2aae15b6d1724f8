# What the AGSMC's global term does. Every other experiment starts at rest on its reference, so
# σ(0) = 0, the global term e^{−λt} σ(0) vanishes and `agsmc` equals `asmc` bit for bit. Here the
# vehicle starts off its reference: with an initial velocity (a grid of speeds along the issue's
# direction (0.5, −0.5, 0.3) m/s, and random directions), an initial position offset, or both,
# with the paper's disturbance (random phases) and without any. The AGSMC's s = σ − e^{−λt}σ(0)
# starts at zero (no reaching phase); the ASMC's s = σ starts at σ(0), and its gains, adapting
# from κ(0) = 0, have to grow through a reaching phase first.
name: global_term
description: Flights started off their reference (initial velocity and offset), AGSMC vs ASMC and the other laws
scenarios: [../paper/scenario.yaml]
methods: [agsmc, asmc, smc_fixed, agsmc_unit, super_twisting, unsupervised]
seeds: {first: 1, count: 20}
settings:
  # Speed grid along (0.5, −0.5, 0.3) m/s (scale 1 is the issue's case, 0.77 m/s), disturbed.
  - sweep:
      name: velocity
      parameter: initial_velocity_scale
      path: simulation.initial_velocity
      scale: [0.5, 1, 1.5, 2]
    set:
      simulation.initial_velocity: [0.5, -0.5, 0.3]
      disturbances:
        - type: sum_of_sines
          random_phases: true
          force: [{amplitude: [0.2, 0.2, 0.2], angular_frequency: 1}]
          torque: [{amplitude: [0.01, 0.01, 0.01], angular_frequency: 2}]
  # The same grid without any disturbance: what is left is the reaching phase itself.
  - sweep:
      name: velocity_calm
      parameter: initial_velocity_scale
      path: simulation.initial_velocity
      scale: [0.5, 1, 1.5, 2]
    set:
      simulation.initial_velocity: [0.5, -0.5, 0.3]
      disturbances: []
  # Position offset grid along (0.2, −0.2, −0.1) m (0.3 m at scale 1), disturbed.
  - sweep:
      name: offset
      parameter: initial_offset_scale
      path: simulation.initial_position_offset
      scale: [0.5, 1, 2]
    set:
      simulation.initial_position_offset: [0.2, -0.2, -0.1]
      disturbances:
        - type: sum_of_sines
          random_phases: true
          force: [{amplitude: [0.2, 0.2, 0.2], angular_frequency: 1}]
          torque: [{amplitude: [0.01, 0.01, 0.01], angular_frequency: 2}]
  # Random draws from each run's seed: a speed of 0.8 m/s in a uniform direction, with and
  # without disturbance, and a speed and offset drawn in balls.
  - name: random_velocity
    set:
      disturbances:
        - type: sum_of_sines
          random_phases: true
          force: [{amplitude: [0.2, 0.2, 0.2], angular_frequency: 1}]
          torque: [{amplitude: [0.01, 0.01, 0.01], angular_frequency: 2}]
    initial_conditions: {velocity: {sphere: 0.8}}
  - name: random_velocity_calm
    set:
      disturbances: []
    initial_conditions: {velocity: {sphere: 0.8}}
  - name: random_velocity_offset
    set:
      disturbances:
        - type: sum_of_sines
          random_phases: true
          force: [{amplitude: [0.2, 0.2, 0.2], angular_frequency: 1}]
          torque: [{amplitude: [0.01, 0.01, 0.01], angular_frequency: 2}]
    initial_conditions: {velocity: {ball: 1.0}, position_offset: {ball: 0.3}}
trajectories: {seed: 1, settings: [velocity=1]}
quick:
  seeds: 1
  waypoints: 1
  duration: 8
  settings: [velocity=1, random_velocity_calm]
  methods: [agsmc, asmc]
