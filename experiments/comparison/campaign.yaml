# Every guidance law under the paper's disturbance with random phases: 50 seeds, each drawing the
# phases of the six sinusoids uniformly on [0, 2π) (sum_of_sines with random_phases). A second
# setting adds sensor noise and a 20 ms delay to the state the guidance sees. (The flight starts
# at rest on its reference, so σ(0) = 0 and the AGSMC's global term vanishes: agsmc and asmc
# coincide bit for bit unless noise makes σ(0) ≠ 0; experiments/global_term starts them off it.)
name: comparison
description: All guidance laws, the paper's disturbance with random phases, 50 seeds
scenarios: [../paper/scenario.yaml]
methods: [agsmc, asmc, smc_fixed, agsmc_unit, super_twisting, unsupervised]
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
trajectories: {seed: 1, settings: [random_phase]}
quick:
  seeds: 2
  waypoints: 1
  duration: 8
