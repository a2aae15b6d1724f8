# Where each guidance law flies a mission: the 100 m QGroundControl square and the 1 km leg at
# 10 m/s with a loiter and a 90° turn (long_leg.yaml), with the reference's acceleration
# (m/s²) × jerk (m/s³) limits of an autopilot, PX4's default 3 m/s² and 4 m/s³ included.
name: envelope_missions
description: Reference aggressiveness (maximum acceleration x jerk) on a square mission and a long leg
scenarios: [../../examples/missions/square.yaml, long_leg.yaml]
methods: [agsmc, asmc, agsmc_unit, agsmc_capped, agsmc_id, agsmc_leak, asmc_capped, asmc_id,
          asmc_leak, smc_fixed, super_twisting, mpc, mpc-do]
seeds: [1]
settings:
  - sweep: {name: acceleration_1, parameter: max_jerk_m_s3, path: reference.max_jerk,
            values: [1, 2, 4]}
    set: {reference.max_acceleration: 1}
  - sweep: {name: acceleration_2, parameter: max_jerk_m_s3, path: reference.max_jerk,
            values: [1, 2, 4]}
    set: {reference.max_acceleration: 2}
  - sweep: {name: acceleration_3, parameter: max_jerk_m_s3, path: reference.max_jerk,
            values: [1, 2, 4]}
    set: {reference.max_acceleration: 3}
trajectories: {seed: 1, settings: [acceleration_3=4]}
quick:
  seeds: 1
  waypoints: 2
  duration: 30
  settings: [acceleration_3=4]
  methods: [agsmc, agsmc_capped]
