# The shipped grid's training (make retrain, config/grids/rest.yaml; results/pilots/initial_rest_150k): only what
# differs from config/train.yaml, whose values (drl_nav.rl.config.TrainConfig's defaults) stand for the rest.
steps: 150000             # the shipped grid's budget (its recipe's steps says it again)
env:
  initial_action: rest    # the state's previous action at a reset: (-1, 0), the action that stands the robot
