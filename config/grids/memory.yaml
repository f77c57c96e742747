# Policies with memory (issue 38.4, make retrain-memory): the thesis's method (the true goal, the train world,
# config/rewards.yaml, config/train.yaml's 110,000 steps) with the memory the pilot chose on the corridor
# validation worlds (stack, config/train_memory_stack.yaml; docs/choices.md, results/pilots/memory_*), for SAC with
# all three rewards and TD3 and DDPG with the dense reward, 3 seeds each. Each run is picked on validation and
# validation_open, as the pilot's were; tested once on the thesis's two test worlds and its third condition, beside
# the memoryless thesis-method grid, the shipped guided grid and A*+DWA. Resumable: run it again after an
# interruption (about 1 hour a run two at a time on 2 cores, about 8 hours of training in all).
combinations: [sac-dense, sac-sparse, sac-slam, td3-dense, ddpg-dense]
jobs: 2
world: train
guidance: direct
train_config: config/train_memory_stack.yaml
validation_worlds: [validation, validation_open]
# The three test conditions of issue 38; then among movers (the thesis's other condition), which the finished runs
# met once afterwards, nothing chosen from them, beside A*+DWA and its velocity-aware variant as in the dynamic grid.
test_worlds: [sparse, cluttered, corridors, sparse_dynamic, crowd]
baselines: [astar_dwa, astar_dwa_tracked]
report:
  out: docs/results_memory.md
  notes: docs/results_memory_notes.md
  title: "Policies with memory (stack), the thesis's method otherwise, beside the memoryless grids and A*+DWA"
  compare: [thesis_method, rest]
