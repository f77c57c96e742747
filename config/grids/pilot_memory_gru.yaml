# Pilot (issue 38): SAC-Dense with memory (gru, config/train_memory_gru.yaml), by the thesis's method otherwise
# (the true goal, the train world, config/rewards.yaml, config/train.yaml's 110,000 steps), seeds 0 and 1. Each run
# is picked on the validation worlds the thesis-method grid was picked on, and scored on the corridor validation
# worlds, validation_corridors and validation_traps, which choose between the memories (and so the memory grid's
# settings) beside the memoryless thesis-method runs scored there too (results/pilots/memory_none). No test world
# scores it (make pilot-memory).
combinations: [sac-dense]
seeds: [0, 1]
jobs: 2
world: train
guidance: direct
train_config: config/train_memory_gru.yaml
validation_worlds: [validation, validation_open]
test_worlds: [validation_corridors, validation_traps]
publish: results/pilots/memory_gru
report:
  out: results/pilots/memory_gru/report/results.md
  title: "Pilot: SAC-Dense with memory (gru), the thesis's method otherwise, on the corridor validation worlds"
