# The first guided grid (make retrain-initial-zero): the shipped grid's settings with config/train.yaml's start of
# an episode, the state's previous action at (0, 0) (about 12 hours on 2 cores).
steps: 150000
jobs: 2
world: train_doors_near
guidance: path
rewards_config: config/rewards_guided.yaml
# The thesis's third condition (narrow corridors and local minima), which the committed runs met after they were
# finished (make evaluate-corridors), nothing chosen after it.
test_worlds: [sparse, cluttered, corridors]
report:
  out: docs/results_initial_zero.md
  notes: docs/results_initial_zero_notes.md
  title: "Results of the first guided grid: every episode starting from the previous action (0, 0)"
  compare: [thesis_method]
