# Pilot (issue 38): the grid with memory's SAC-Dense as memory_structures.yaml trains it (the stacked state,
# config/train_memory_stack.yaml; the true goal, config/rewards.yaml; 220,000 steps), in train_partitions instead
# of train_structures: the same re-placed traps, pockets, corridors, walls and boxes, and two partitions from wall
# to wall whose doors the simulator slides and turns on every reset; seeds 0 and 1 (make pilot-partitions).
# Why: on the corridor validation worlds the 220,000-step structures pilot's two seeds reached 26 of their 30 goals
# that lie in the start's band, 23 of 80 through one partition and none of 18 through two (A*+DWA 15 of 15, 33 of
# 40, 2 of 9); most of their failures are time-outs after 10-35 m of driving, the serpentine's door not found. No training world so far had a
# partition whose door moves: train_doors' is fixed.
# Picked on validation and validation_open among every agent from 50,000 steps on, as the structures pilots were;
# scored on validation_corridors and validation_traps beside them. No test world scores it.
# Its rule, written before any of its runs had a score (docs/choices.md): train_partitions replaces
# train_structures in a grid with memory only if the two seeds make more than 51 goals over the 128 episodes of
# validation_corridors and validation_traps (the 220,000-step structures pilot's 49, a margin of 2 as before).
combinations: [sac-dense]
seeds: [0, 1]
steps: 220000
jobs: 2
world: train_partitions
guidance: direct
train_config: config/train_memory_stack.yaml
validation_worlds: [validation, validation_open]
test_worlds: [validation_corridors, validation_traps]
publish: results/pilots/partitions
report:
  out: results/pilots/partitions/report/results.md
  title: "Pilot: SAC-Dense with memory (stack) trained in train_partitions for 220,000 steps, on the corridor validation worlds"
  compare: [pilot_structures_220k, pilot_memory_stack]
