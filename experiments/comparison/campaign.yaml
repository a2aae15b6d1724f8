# Every guidance law under the paper's disturbance with random phases: 50 seeds, each drawing the
# phases of the six sinusoids uniformly on [0, 2π) (sum_of_sines with random_phases). A second
# setting adds sensor noise and a 20 ms delay to the state the guidance sees. (The flight starts
# at rest on its reference, so σ(0) = 0 and the AGSMC's global term vanishes: agsmc and asmc
# coincide bit for bit unless noise makes σ(0) ≠ 0; experiments/global_term starts them off it.)
# Two settings more: started off the reference (0.8 m/s in a direction drawn from the seed, and
# up to 0.3 m away), and a disturbance of unknown bound (a random walk of 0.06 N/√s per ground
# axis, whose peak over the 40 s is about 0.5 N, beyond smc_fixed's assumed 0.2 N).
name: comparison
description: All guidance laws, the paper's disturbance with random phases, 50 seeds
scenarios: [../paper/scenario.yaml]
methods: [agsmc, asmc, smc_fixed, agsmc_unit, agsmc_capped, agsmc_id, agsmc_leak, super_twisting,
          unsupervised]
optional_methods: [mpc, mpc-do]   # flown when the build has the Ipopt target
seeds: {first: 1, count: 50}
settings:
  - name: random_phase
    set:
      disturbances:
        - type: sum_of_sines
          random_phases: true
          force:                       # ground axes, N
            - {amplitude: [0.2, 0.2, 0.2], angular_frequency: 1}
          torque:                      # body axes, N m
            - {amplitude: [0.01, 0.01, 0.01], angular_frequency: 2}
  - name: random_phase_noisy        # the same, with the guidance seeing a noisy, delayed state
    set:
      disturbances:
        - type: sum_of_sines
          random_phases: true
          force:
            - {amplitude: [0.2, 0.2, 0.2], angular_frequency: 1}
          torque:
            - {amplitude: [0.01, 0.01, 0.01], angular_frequency: 2}
    measurement: {position_noise: 0.005, velocity_noise: 0.02, heading_noise: 0.005,
                  heading_rate_noise: 0.02, delay: 0.02}
  - name: off_reference             # started off its reference: σ(0) ≠ 0, the global term acts
    set:
      disturbances:
        - type: sum_of_sines
          random_phases: true
          force:
            - {amplitude: [0.2, 0.2, 0.2], angular_frequency: 1}
          torque:
            - {amplitude: [0.01, 0.01, 0.01], angular_frequency: 2}
    initial_conditions: {velocity: {sphere: 0.8}, position_offset: {ball: 0.3}}
  - name: unknown_bound             # a random walk: no bound is known before the flight
    set:
      disturbances: [{type: random_walk, force_intensity: [0.06, 0.06, 0.06]}]
trajectories: {seed: 1, settings: [random_phase]}
quick:
  seeds: 2
  waypoints: 1
  duration: 8
