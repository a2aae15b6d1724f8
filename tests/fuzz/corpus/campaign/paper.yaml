# The paper's experiment (Roéfero et al., COBEM 2021, §4): its scenario, its disturbance with the
# zero phases of docs/model.md §6, the AGSMC against the unsupervised guidance. One seed: nothing in this
# scenario is random. The table of docs/results.md §1; Figs. 2–4 come from `wayguide run`.
name: paper
description: The paper's scenario and disturbance, AGSMC vs unsupervised guidance (its Figs. 2–4 and table)
scenarios: [scenario.yaml]
methods: [agsmc, unsupervised]
optional_methods: [mpc, mpc-do]   # flown when the build has the Ipopt target
seeds: [1]
settings:
  - name: paper
trajectories: {seed: 1, settings: [paper]}
quick:
  duration: 10
