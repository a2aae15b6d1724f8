# The forest: 8 places to visit, in no particular order, among 22 trees (vertical cylinders) and
# 8 boxes (buildings, walls), drawn by make_forest.py. `wayguide plan` orders and connects them
# (OMPL PRM*, Held-Karp) and writes the mission; `wayguide run` on this file plans, then flies.
# Results and figures: README.md. Keys of places/planning: docs/planning.md.
name: forest
seed: 1

simulation:
  step: 0.01
  end: after_last_waypoint  # stop hold_time s after the last place, fail at time_limit
  hold_time: 2.0
  time_limit: 600.0
  initial_position: [0, 0, 0]
  initial_heading: 0.0

waypoints:                 # the supervisor's; the list comes from planning
  acceptance_radius: 0.10  # m
  heading_tolerance: 0.05  # rad

disturbances:              # the paper's (docs/model.md §6)
  - type: sinusoid
    force: {amplitude: [0.2, 0.2, 0.2], angular_frequency: [1, 1, 1], phase: [0, 0, 0]}
    torque: {amplitude: [0.01, 0.01, 0.01], angular_frequency: [2, 2, 2], phase: [0, 0, 0]}

guidance:
  laws: [agsmc, unsupervised]

environment:
  bounds: {min: [-1, -1, 0], max: [13, 13, 4]}
  vehicle_radius: 0.25     # m: arm length, the sphere that holds the rotors' hubs
  safety_clearance: 0.10   # m: what the flight must keep (metrics.json min_clearance_m)
  obstacles:
    - {type: box, min: [6.89, 1.23, 0], max: [8.08, 2.21, 1.2]}
    - {type: box, min: [3.59, 8.71, 0], max: [4.57, 9.65, 2.0]}
    - {type: box, min: [2.39, 1.43, 0], max: [3.32, 2.91, 1.2]}
    - {type: box, min: [5.23, 5.53, 0], max: [6.70, 7.07, 3.0]}
    - {type: box, min: [9.64, 1.66, 0], max: [11.32, 2.81, 4.0]}
    - {type: box, min: [9.83, 4.63, 0], max: [10.83, 5.84, 1.2]}
    - {type: box, min: [5.99, 9.80, 0], max: [7.29, 11.04, 1.2]}
    - {type: box, min: [1.59, 5.20, 0], max: [3.12, 6.57, 4.0]}
    - {type: cylinder, center: [5.76, 3.74], radius: 0.18, z_min: 0, z_max: 4}
    - {type: cylinder, center: [9.00, 8.88], radius: 0.25, z_min: 0, z_max: 4}
    - {type: cylinder, center: [8.30, 6.20], radius: 0.19, z_min: 0, z_max: 4}
    - {type: cylinder, center: [10.97, 9.10], radius: 0.21, z_min: 0, z_max: 4}
    - {type: cylinder, center: [2.39, 10.67], radius: 0.24, z_min: 0, z_max: 4}
    - {type: cylinder, center: [8.88, 10.77], radius: 0.28, z_min: 0, z_max: 4}
    - {type: cylinder, center: [0.74, 8.19], radius: 0.26, z_min: 0, z_max: 4}
    - {type: cylinder, center: [0.68, 2.30], radius: 0.16, z_min: 0, z_max: 4}
    - {type: cylinder, center: [11.68, 7.27], radius: 0.19, z_min: 0, z_max: 4}
    - {type: cylinder, center: [11.26, 11.63], radius: 0.20, z_min: 0, z_max: 4}
    - {type: cylinder, center: [11.93, 0.44], radius: 0.15, z_min: 0, z_max: 4}
    - {type: cylinder, center: [5.17, 0.66], radius: 0.28, z_min: 0, z_max: 4}
    - {type: cylinder, center: [0.01, 6.45], radius: 0.35, z_min: 0, z_max: 4}
    - {type: cylinder, center: [0.78, 9.91], radius: 0.17, z_min: 0, z_max: 4}
    - {type: cylinder, center: [8.52, 4.20], radius: 0.16, z_min: 0, z_max: 4}
    - {type: cylinder, center: [10.00, 7.33], radius: 0.20, z_min: 0, z_max: 4}
    - {type: cylinder, center: [4.21, 11.16], radius: 0.16, z_min: 0, z_max: 4}
    - {type: cylinder, center: [0.11, 4.62], radius: 0.26, z_min: 0, z_max: 4}
    - {type: cylinder, center: [0.90, 11.67], radius: 0.21, z_min: 0, z_max: 4}
    - {type: cylinder, center: [4.35, 4.40], radius: 0.17, z_min: 0, z_max: 4}
    - {type: cylinder, center: [9.64, 0.16], radius: 0.26, z_min: 0, z_max: 4}
    - {type: cylinder, center: [7.21, 8.38], radius: 0.15, z_min: 0, z_max: 4}

places:                    # to visit, in no particular order: {name, position [m], heading [rad]}
  list:
    - {name: A, position: [4.50, 7.80, 1.5], heading: 0.5}
    - {name: B, position: [11.29, 4.86, 2.5], heading: 1.0}
    - {name: C, position: [7.31, 11.54, 2.0], heading: 1.0}
    - {name: D, position: [1.77, 8.83, 1.0], heading: -1.5}
    - {name: E, position: [3.36, 11.95, 1.5], heading: 2.5}
    - {name: F, position: [2.69, 4.13, 2.0], heading: 2.0}
    - {name: G, position: [3.62, 0.63, 2.5], heading: 0.5}
    - {name: H, position: [8.15, 0.42, 2.0], heading: -1.5}

planning:
  planner: prm_star        # one roadmap answers all pairs
  seed: 1                  # OMPL's generator, seeded once per planning run
  path_margin: 0.15        # m on top of safety_clearance: acceptance radius + tracking error
  resolution: 0.001        # m, accuracy of the exact segment clearance check
  roadmap_samples: 1500
  max_roadmap_samples: 24000
  time_budget: 30.0        # s, wall-clock cap (the sample budget decides the result)
  exact_limit: 12          # Held-Karp up to 12 places
  intermediate_heading: next_place
  max_step_length: 1.0     # m: split longer steps (the paper's legs are 1 m)
  max_heading_step: 0.5    # rad: split larger turns (the paper's are pi/6)
