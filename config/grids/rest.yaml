# The shipped grid (make retrain, make results): 9 combinations x 3 seeds, path guidance, the train_doors_near
# world, config/rewards_guided.yaml, config/train_guided.yaml (150,000 steps, every episode from the robot at
# rest), two processes at a time, trainings and evaluations together (about 17 hours on 2 cores), resumable: run
# it again after an interruption. Each finished run is validated, evaluated and copied into results/grids/rest/.
# Relative paths are the repository's. Read by `rosrun drl_nav experiments <command> --grid <this file>`.
steps: 150000
jobs: 2
world: train_doors_near
guidance: path
train_config: config/train_guided.yaml
rewards_config: config/rewards_guided.yaml
# The thesis's two test worlds, and its third condition (narrow corridors and local minima), which the committed runs
# met after they were finished (make evaluate-corridors), nothing chosen after it.
test_worlds: [sparse, cluttered, corridors]
report:
  out: docs/results.md
  notes: docs/results_notes.md
  # randomised: its SAC-Dense trained under domain randomisation, beside the shipped one on the test worlds as they
  # are and perturbed (the worlds both grids were evaluated in), once make retrain-randomised has published it.
  compare: [thesis_method, initial_zero, randomised]
  # The thesis's claim among moving obstacles, judged on the dynamic grid's runs: its verdict repeated here.
  movers_from: [dynamic]
