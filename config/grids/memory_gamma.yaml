# SAC-Dense with memory and the discount 0.995 (issue 38): memory_structures.yaml's SAC-Dense (the stacked state, the
# true goal, config/rewards.yaml, train_structures, 220,000 steps) with config/train_memory_stack_gamma.yaml, seeds
# 0-2, tested once on every test world beside the grids without it (make retrain-memory-gamma). Its seeds 0 and 1
# are the discount pilot's runs (config/grids/pilot_gamma.yaml), whose picks stand.
# What chose it, and how (docs/choices.md, the row 'The grid memory_gamma'): a validation world, validation_cluttered,
# after its scores were seen, by no rule written before them; its test-world figures are reported beside the
# thesis's method, as a change with its 95 % interval, never in its place.
combinations: [sac-dense]
seeds: [0, 1, 2]
steps: 220000
jobs: 2
world: train_structures
guidance: direct
train_config: config/train_memory_stack_gamma.yaml
validation_worlds: [validation, validation_open]
test_worlds: [sparse, cluttered, corridors, sparse_dynamic, crowd]
baselines: [astar_dwa, astar_dwa_tracked]
report:
  out: docs/results_memory_gamma.md
  notes: docs/results_memory_gamma_notes.md
  title: "SAC-Dense with memory (stack) and the discount 0.995, trained among local minima (train_structures), beside the grids without it and A*+DWA"
  compare: [memory_structures, memory, thesis_method, rest]
