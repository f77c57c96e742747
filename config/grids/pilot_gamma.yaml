# Pilot (issue 38): the grid with memory's SAC-Dense as memory_structures.yaml trains it (the stacked state, the true
# goal, config/rewards.yaml, train_structures, 220,000 steps; seeds 0 and 1) with the discount 0.995 instead of 0.99
# (config/train_memory_stack_gamma.yaml says why); make pilot-gamma.
# Why: the structures pilot fails where a door must be found. On the corridor validation worlds its two seeds
# reached 26 of 30 goals with no partition between start and goal, 23 of 80 through one and none of 18 through two
# (its report's "Goals beyond partitions"), most failures time-outs; moving the doors in training
# (pilot_partitions.yaml) did not change that. A horizon of 100 steps leaves a long detour to a door worth little.
# Picked on validation and validation_open among every agent from 50,000 steps on, as the structures pilots were;
# scored on validation_corridors and validation_traps beside them. No test world scores it.
# Its rule, written before any of its runs had a score (docs/choices.md): the discount 0.995 is taken as a change to
# report beside the thesis's method only if the two seeds make more than 51 goals over the 128 episodes of
# validation_corridors and validation_traps (the 220,000-step structures pilot's 49, a margin of 2 as before).
combinations: [sac-dense]
seeds: [0, 1]
steps: 220000
jobs: 2
world: train_structures
guidance: direct
train_config: config/train_memory_stack_gamma.yaml
validation_worlds: [validation, validation_open]
test_worlds: [validation_corridors, validation_traps]
publish: results/pilots/gamma
report:
  out: results/pilots/gamma/report/results.md
  title: "Pilot: SAC-Dense with memory (stack) and the discount 0.995, trained in train_structures for 220,000 steps, on the corridor validation worlds"
  compare: [pilot_structures_220k, pilot_partitions]
