# One tuning protocol for every guidance law with parameters (experiments/tuning/tune.py): the
# same budget of evaluations of the same seeded random search, on the same training seeds and
# conditions, then every law at its defaults and tuned, evaluated on held-out seeds.
#
# A law's entry is its guidance.<law> mapping with some values replaced by a range:
#   {log: [a, b]}     log-uniform on [a, b]
#   {range: [a, b]}   uniform on [a, b]
#   {choice: [x, y]}  one of them, each as likely
# Evaluation 0 of every law is its defaults (an empty mapping).
budget: 24              # evaluations per law, its defaults included
seed: 2026              # the search's draws (each law's stream: this seed and the law's name)
penalty: 1.0            # m: the cost of a run that does not complete, in place of its RMS error
training_seeds: [1, 2, 3, 4]
held_out_seeds: {first: 101, count: 16}
# The conditions (campaign settings) of training and evaluation alike: the paper's disturbance
# with random phases, from rest; the same started at 1 m/s east; and at a roll of 0.2 rad.
conditions:
  - name: paper
    set: {}
  - name: velocity
    set: {simulation.initial_velocity: [1, 0, 0]}
  - name: roll
    set: {simulation.initial_attitude: [0.2, 0, 0]}
disturbances:
  - type: sum_of_sines
    random_phases: true
    force: [{amplitude: [0.2, 0.2, 0.2], angular_frequency: 1}]
    torque: [{amplitude: [0.01, 0.01, 0.01], angular_frequency: 2}]
laws:
  agsmc: &sliding
    epsilon: [{log: [0.02, 0.3]}, {log: [0.002, 0.03]}, {log: [0.003, 0.05]}]
    gamma: {log: [0.1, 10]}
    C1: {range: [0.5, 2]}
  asmc: *sliding
  agsmc_unit: *sliding
  agsmc_capped:
    epsilon: [{log: [0.02, 0.3]}, {log: [0.002, 0.03]}, {log: [0.003, 0.05]}]
    gamma: {log: [0.1, 10]}
    C1: {range: [0.5, 2]}
    kappa1_ceiling: {range: [0.3, 0.95]}
  agsmc_id: *sliding
  agsmc_leak:
    epsilon: [{log: [0.02, 0.3]}, {log: [0.002, 0.03]}, {log: [0.003, 0.05]}]
    gamma: {log: [0.1, 10]}
    C1: {range: [0.5, 2]}
    leakage: {log: [0.01, 1]}
  smc_fixed:
    epsilon: [{log: [0.02, 0.3]}, {log: [0.002, 0.03]}, {log: [0.003, 0.05]}]
    C1: {range: [0.5, 2]}
    known_bound: {margin: {range: [0.5, 3]}}
  super_twisting:
    alpha_max: {log: [1, 8]}     # at least alpha0 (1)
    alpha_rate: {log: [0.1, 4]}
    mu: {log: [0.002, 0.05]}
    C1: {range: [0.5, 2]}
  mpc: &mpc
    weights:
      tracking: [{log: [5, 100]}, {log: [5, 100]}, {log: [5, 100]}, {log: [1, 25]}]
      command_rate: {log: [0.02, 1]}
    attitude_lag: {choice: [false, true]}
  mpc-do: *mpc
