# The state from the 3D cloud (issue 42): the shipped grid's method (path guidance, config/rewards_guided.yaml,
# 150,000 steps) with the state's sectors from the projected cloud (config/train_cloud.yaml), for the grid's best
# combinations, SAC, TD3 and DDPG with the dense reward, 3 seeds each, in train_low (train_doors_near with boxes
# and steps below the scan plane and tables whose top lies above it). Picked on the validation worlds,
# validation_low among them; tested once on every test world and low_obstacles, beside the shipped scan-state grid, and A*+DWA here plans on the projected
# cloud's costmap, the shipped grid's on the scan's: both costmaps.
combinations: [sac-dense, td3-dense, ddpg-dense]
steps: 150000
jobs: 2
world: train_low
guidance: path
train_config: config/train_cloud.yaml
rewards_config: config/rewards_guided.yaml
baseline_state_source: cloud
test_worlds: [sparse, cluttered, low_obstacles, corridors, sparse_dynamic, crowd]
validation_worlds: [validation, validation_open, validation_low]
report:
  out: docs/results_cloud.md
  notes: docs/results_cloud_notes.md
  title: "The state from the 3D cloud: cloud-state runs beside the shipped scan-state grid, A*+DWA on both costmaps"
  compare: [rest]
