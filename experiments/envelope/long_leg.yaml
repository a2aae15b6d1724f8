# A survey-style mission one step outside the paper: from 10 m up, a 1 km leg at 10 m/s, a
# loiter at its end while the heading turns by 90°, a 100 m leg and the 1 km leg back, under the
# paper's disturbance.
# The reference is limited as a mission's is by default (1 m/s², 1 m/s³). The paper's AGSMC
# loses this flight: its switching gain κ1 grows on the long leg past what the inner loops
# tolerate (docs/guidance.md, "Where the paper's law breaks").
name: long_leg
seed: 1
simulation:
  step: 0.01
  end: after_last_waypoint
  hold_time: 2.0
  time_limit: 600.0
reference:
  pole: 1.0
  max_speed: 10.0
  max_acceleration: 1.0
  max_jerk: 1.0
waypoints:
  acceptance_radius: 0.1
  heading_tolerance: 0.05
  list:
    - [0, 0, 10, 0]
    - [1000, 0, 10, 0]
    - [1000, 0, 10, pi/2]
    - [1000, 100, 10, pi/2]
    - [0, 100, 10, pi]
disturbances:
  - type: sinusoid
guidance:
  laws: [agsmc, agsmc_capped, agsmc_id, agsmc_leak, smc_fixed, super_twisting]
