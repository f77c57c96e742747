# Pilot (issue 38): pilot_structures.yaml's runs (SAC-Dense with memory, the stacked state, the true goal,
# config/rewards.yaml, trained in train_structures) at 220,000 steps instead of 110,000; seeds 0 and 1. The 110,000-
# step pilot made 34 of 128 goals on the corridor validation worlds, below its rule's 37, while its runs' training
# success was still rising (s0 from 42 % to 62-75 %, s1 from 65 % to 81-89 % over the last 50,000 steps) and each
# picked its last agent: an underfitted budget, not yet a refuted world. Here they were the 110,000-step pilot's runs
# resumed from their checkpoints and replay buffers (a clone trains them from the start: make pilot-structures-220k).
# Picked on validation and validation_open among every agent from 50,000 steps on, the earlier ones' rows kept;
# scored on validation_corridors and validation_traps beside both pilots. No test world scores it.
# Its rule, written before any agent past 110,000 steps had a score (docs/choices.md): train_structures at 220,000
# steps goes into a grid with memory only if the two seeds make more than 37 goals over the 128 episodes of
# validation_corridors and validation_traps, the bar the 110,000-step pilot had (memory_stack's 35, a margin of 2).
combinations: [sac-dense]
seeds: [0, 1]
steps: 220000
jobs: 2
world: train_structures
guidance: direct
train_config: config/train_memory_stack.yaml
validation_worlds: [validation, validation_open]
test_worlds: [validation_corridors, validation_traps]
publish: results/pilots/structures_220k
report:
  out: results/pilots/structures_220k/report/results.md
  title: "Pilot: SAC-Dense with memory (stack) trained in train_structures for 220,000 steps, on the corridor validation worlds"
  compare: [pilot_structures, pilot_memory_stack]
