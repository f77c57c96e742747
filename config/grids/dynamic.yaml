# Among moving obstacles (make retrain-dynamic): the shipped grid's method (path guidance, config/train_guided.yaml,
# config/rewards_guided.yaml, 150,000 steps) in train_dynamic (train_doors_near's layout with 4 to 10 movers of
# every behaviour and an actor), for the combinations the claim needs: SAC, TD3 and DDPG with the dense reward,
# and SAC with the other two rewards, 3 seeds each. Each run is picked on the two validation worlds with movers and
# tested once on the two test worlds with movers and on the two static ones (what training among movers costs
# there), beside A*+DWA and its velocity-aware variant in the same worlds. Resumable: run it again after an interruption.
combinations: [sac-dense, td3-dense, ddpg-dense, sac-sparse, sac-slam]
steps: 150000
jobs: 2
world: train_dynamic
guidance: path
train_config: config/train_guided.yaml
rewards_config: config/rewards_guided.yaml
# The thesis's third condition (narrow corridors and local minima), which the committed runs met after they were
# finished (make evaluate-corridors), nothing chosen after it.
test_worlds: [sparse_dynamic, crowd, sparse, cluttered, corridors]
validation_worlds: [validation_dynamic, validation_crowd]
# Beside A*+DWA, its velocity-aware variant (movers tracked in the scan): chosen on the validation worlds
# (results/pilots/tracked_baseline/).
baselines: [astar_dwa, astar_dwa_tracked]
report:
  out: docs/results_dynamic.md
  notes: docs/results_dynamic_notes.md
  title: "Results among moving obstacles: learned policies trained among movers and the classical baseline"
  compare: [rest]
