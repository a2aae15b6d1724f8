# The paper's scenario (Roéfero, Ricardo Jr, dos Santos, COBEM 2021, §4), made precise in docs/model.md.
# Also built into `wayguide` as the default scenario; docs/scenarios.md lists every key.
name: paper
seed: 1

simulation:
  step: 0.01               # T, s: RK4 step, inner loops and guidance rate
  end: fixed_duration      # the paper flies a fixed 40 s
  duration: 40.0           # s
  initial_position: [0, 0, 0]
  initial_heading: 0.0

divergence:
  max_tracking_error: 3.0  # m, ‖r − η_{1:3}‖
  max_tilt: 1.3            # rad

vehicle:                   # Table 1, plus docs/model.md §1 rotor defaults
  mass: 1.0                # kg
  inertia: [0.015, 0.015, 0.03]   # kg m²
  gravity: 9.81            # m/s²
  arm_length: 0.25         # m
  half_frontal_angle: pi/4 # rad
  rotor:
    thrust_coefficient: 1.0e-5    # N s²
    drag_coefficient: 1.5e-7      # N m s²
    min_speed: 0.0                # rad/s
    max_speed: 900.0              # rad/s
    time_constant: 0.02           # s

inner_loop:                # eqs (4)–(5)
  K1: [60, 60, 3]
  K2: [15, 15, 4.5]
  K3: [3, 3, 3]
  K4: [4.5, 4.5, 4.5]
  thrust: norm             # T = ‖f̄‖ (or: projection)

reference:
  pole: 1.0                # p, rad/s: triple pole of the third-order reference filter

waypoints:
  acceptance_radius: 0.10  # m
  heading_tolerance: 0.05  # rad
  list:                    # [x, y, z, ψ]
    - [0, 0, 1, pi/6]
    - [0, 1, 1, pi/6]
    - [1, 1, 1, pi/6]
    - [1, 0, 1, pi/6]
    - [1, 0, 0, pi/6]

disturbances:              # docs/model.md §6
  - type: sinusoid
    force:                 # ground axes, N
      amplitude: [0.2, 0.2, 0.2]
      angular_frequency: [1, 1, 1]     # rad/s (1/(2π) Hz)
      phase: [0, 0, 0]
    torque:                # body axes, N m
      amplitude: [0.01, 0.01, 0.01]
      angular_frequency: [2, 2, 2]     # rad/s (1/π Hz)
      phase: [0, 0, 0]

# The gains the guidance designs on; by default those of the inner loop (K3, K4, K1_33, K2_33).
# guidance_model: {from_file: model.yaml}   # from `wayguide identify`

guidance:
  laws: [agsmc, unsupervised]
  agsmc:                   # docs/model.md §5
    C1: [1, 1]
    C2: 1
    C3: 1
    lambda: [1, 1, 1]
    gamma: [1, 1, 1]
    kappa0: [0, 0, 0]
    epsilon: [0.081, 0.006, 0.01]
    saturation: componentwise
  unsupervised: {}
