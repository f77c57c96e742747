# Policies with memory trained among local minima (issue 38.4; make retrain-memory-structures): the memory grid
# (config/grids/memory.yaml: the thesis's inputs, the stacked state, config/rewards.yaml) with two changes the pilots
# adopted on the corridor validation worlds (docs/choices.md): the training world train_structures (the corridor
# worlds' U-shaped traps, dead-end pockets and narrow corridors re-placed on every reset) in place of the thesis's
# train world, and 220,000 steps in place of 110,000 (config/grids/pilot_structures*.yaml, results/pilots/structures*:
# 34 goals of 128 at 110,000 steps, 49 at 220,000, against the bar of 37). SAC with all three rewards, TD3 and DDPG
# with the dense reward, 3 seeds each; each run picked on validation and validation_open, as the memory grid's were;
# tested once on the memory grid's test worlds, beside it, the memoryless thesis-method grid, the shipped guided grid
# and A*+DWA. SAC-Dense s0 and s1 are the 220,000-step pilot's runs (the same method and seeds). Resumable: run it
# again after an interruption (about 40 min a run two at a time on 2 cores on a fast day).
combinations: [sac-dense, sac-sparse, sac-slam, td3-dense, ddpg-dense]
steps: 220000
jobs: 2
world: train_structures
guidance: direct
train_config: config/train_memory_stack.yaml
validation_worlds: [validation, validation_open]
test_worlds: [sparse, cluttered, corridors, sparse_dynamic, crowd]
baselines: [astar_dwa, astar_dwa_tracked]
report:
  out: docs/results_memory_structures.md
  notes: docs/results_memory_structures_notes.md
  title: "Policies with memory (stack) trained among local minima (train_structures), beside the memory grid and A*+DWA"
  compare: [memory, thesis_method, rest]
