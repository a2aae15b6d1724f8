# Where each guidance law flies: the paper's scenario (its disturbance with random phases) taken
# one axis at a time away from the paper's conditions. Each sweep's value is the quantity itself
# (m/s, rad, rad/s, ×, rad/s, N, N/√s, m/s); tools/plot_envelope.py maps the share of runs that
# complete, and the median RMS error of those that do, one panel per law on shared axes.
name: envelope
description: The region each law flies in - initial velocity, attitude and rates, disturbance size, kind and frequency
scenarios: [../paper/scenario.yaml]
methods: [agsmc, asmc, agsmc_unit, agsmc_capped, agsmc_id, agsmc_leak, asmc_capped, asmc_id,
          asmc_leak, smc_fixed, super_twisting, mpc, mpc-do, unsupervised]
seeds: {first: 1, count: 6}
settings:
  # Initial velocity: its magnitude (m/s) along six directions (ground frame).
  - sweep: {name: v_east, parameter: initial_speed_m_s, path: simulation.initial_velocity,
            scale: [0.5, 1, 1.5, 2, 3]}
    set:
      simulation.initial_velocity: [1, 0, 0]
      disturbances:
        - type: sum_of_sines
          random_phases: true
          force: [{amplitude: [0.2, 0.2, 0.2], angular_frequency: 1}]
          torque: [{amplitude: [0.01, 0.01, 0.01], angular_frequency: 2}]
  - sweep: {name: v_north, parameter: initial_speed_m_s, path: simulation.initial_velocity,
            scale: [0.5, 1, 1.5, 2, 3]}
    set:
      simulation.initial_velocity: [0, 1, 0]
      disturbances:
        - type: sum_of_sines
          random_phases: true
          force: [{amplitude: [0.2, 0.2, 0.2], angular_frequency: 1}]
          torque: [{amplitude: [0.01, 0.01, 0.01], angular_frequency: 2}]
  - sweep: {name: v_west, parameter: initial_speed_m_s, path: simulation.initial_velocity,
            scale: [0.5, 1, 1.5, 2, 3]}
    set:
      simulation.initial_velocity: [-1, 0, 0]
      disturbances:
        - type: sum_of_sines
          random_phases: true
          force: [{amplitude: [0.2, 0.2, 0.2], angular_frequency: 1}]
          torque: [{amplitude: [0.01, 0.01, 0.01], angular_frequency: 2}]
  - sweep: {name: v_south, parameter: initial_speed_m_s, path: simulation.initial_velocity,
            scale: [0.5, 1, 1.5, 2, 3]}
    set:
      simulation.initial_velocity: [0, -1, 0]
      disturbances:
        - type: sum_of_sines
          random_phases: true
          force: [{amplitude: [0.2, 0.2, 0.2], angular_frequency: 1}]
          torque: [{amplitude: [0.01, 0.01, 0.01], angular_frequency: 2}]
  - sweep: {name: v_up, parameter: initial_speed_m_s, path: simulation.initial_velocity,
            scale: [0.5, 1, 1.5, 2, 3]}
    set:
      simulation.initial_velocity: [0, 0, 1]
      disturbances:
        - type: sum_of_sines
          random_phases: true
          force: [{amplitude: [0.2, 0.2, 0.2], angular_frequency: 1}]
          torque: [{amplitude: [0.01, 0.01, 0.01], angular_frequency: 2}]
  - sweep: {name: v_down, parameter: initial_speed_m_s, path: simulation.initial_velocity,
            scale: [0.5, 1, 1.5, 2, 3]}
    set:
      simulation.initial_velocity: [0, 0, -1]
      disturbances:
        - type: sum_of_sines
          random_phases: true
          force: [{amplitude: [0.2, 0.2, 0.2], angular_frequency: 1}]
          torque: [{amplitude: [0.01, 0.01, 0.01], angular_frequency: 2}]
  # Initial attitude: a roll (rad), and a roll rate (rad/s), from rest on the reference.
  - sweep: {name: roll, parameter: initial_roll_rad, path: simulation.initial_attitude,
            scale: [0.1, 0.2, 0.3, 0.4, 0.5]}
    set:
      simulation.initial_attitude: [1, 0, 0]
      disturbances:
        - type: sum_of_sines
          random_phases: true
          force: [{amplitude: [0.2, 0.2, 0.2], angular_frequency: 1}]
          torque: [{amplitude: [0.01, 0.01, 0.01], angular_frequency: 2}]
  - sweep: {name: roll_rate, parameter: initial_roll_rate_rad_s, path: simulation.initial_rates,
            scale: [0.5, 1, 2, 4]}
    set:
      simulation.initial_rates: [1, 0, 0]
      disturbances:
        - type: sum_of_sines
          random_phases: true
          force: [{amplitude: [0.2, 0.2, 0.2], angular_frequency: 1}]
          torque: [{amplitude: [0.01, 0.01, 0.01], angular_frequency: 2}]
  # The disturbance's size: the paper's force and torque scaled.
  - sweep:
      name: amplitude
      parameter: disturbance_scale
      paths: [disturbances.0.force.0.amplitude, disturbances.0.torque.0.amplitude]
      scale: [0.5, 1, 2, 3, 4]
    set:
      disturbances:
        - type: sum_of_sines
          random_phases: true
          force: [{amplitude: [0.2, 0.2, 0.2], angular_frequency: 1}]
          torque: [{amplitude: [0.01, 0.01, 0.01], angular_frequency: 2}]
  # Its kind: the force's sinusoid faster (rad/s), a step from 12 s on x and y (N per axis), a
  # random walk (N/√s per axis: the bound is not known in advance), Dryden wind (W20, m/s).
  - sweep: {name: frequency, parameter: force_frequency_rad_s,
            path: disturbances.0.force.0.angular_frequency, values: [1, 2, 4, 6, 8]}
    set:
      disturbances:
        - type: sum_of_sines
          random_phases: true
          force: [{amplitude: [0.2, 0.2, 0.2], angular_frequency: 1}]
          torque: [{amplitude: [0.01, 0.01, 0.01], angular_frequency: 2}]
  - sweep: {name: step, parameter: step_force_n, path: disturbances.1.force,
            scale: [0.1, 0.2, 0.3, 0.5]}
    set:
      disturbances:
        - type: sum_of_sines
          random_phases: true
          force: [{amplitude: [0.2, 0.2, 0.2], angular_frequency: 1}]
          torque: [{amplitude: [0.01, 0.01, 0.01], angular_frequency: 2}]
        - {type: step, start_time: 12, force: [1, 1, 0]}
  - sweep: {name: random_walk, parameter: walk_intensity_n_per_sqrt_s,
            path: disturbances.0.force_intensity, scale: [0.02, 0.05, 0.1, 0.2]}
    set:
      disturbances: [{type: random_walk, force_intensity: [1, 1, 1]}]
  - sweep: {name: dryden, parameter: w20_m_s, path: disturbances.0.w20,
            values: [7.716, 15.433, 23.15]}
    set:
      disturbances: [{type: dryden, w20: 7.716, mean_wind: [2, 0, 0], altitude: 1.0}]
trajectories: {seed: 1, settings: [roll=0.3]}
quick:
  seeds: 1
  waypoints: 1
  duration: 8
  settings: [v_east=1, roll=0.3, step=0.3, random_walk=0.05]
  methods: [agsmc, agsmc_capped, agsmc_id, agsmc_leak]
