# Pilot (issue 38): the grid with memory's SAC-Dense (stack, config/train_memory_stack.yaml; the true goal,
# config/rewards.yaml, config/train.yaml's 110,000 steps) trained in train_structures, where the corridor worlds'
# traps, pockets and corridors are re-placed on every reset, instead of the thesis's train world; seeds 0 and 1.
# Picked on the validation worlds the memory pilot was picked on, scored on the corridor validation worlds beside
# that pilot's runs (results/pilots/memory_stack, the train world). No test world scores it (make pilot-structures).
# Its rule, written before any of its runs had a score (docs/choices.md): train_structures goes into a grid with
# memory only if its two seeds make more than 37 goals over the 128 episodes of validation_corridors and
# validation_traps (35 for memory_stack's two seeds; a margin of 2 goals, as the memory pilot's rule had).
combinations: [sac-dense]
seeds: [0, 1]
jobs: 2
world: train_structures
guidance: direct
train_config: config/train_memory_stack.yaml
validation_worlds: [validation, validation_open]
test_worlds: [validation_corridors, validation_traps]
publish: results/pilots/structures
report:
  out: results/pilots/structures/report/results.md
  title: "Pilot: SAC-Dense with memory (stack) trained in train_structures, on the corridor validation worlds"
  compare: [pilot_memory_stack]
