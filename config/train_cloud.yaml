# The cloud-state grid's training (config/grids/cloud.yaml): config/train_guided.yaml's, with the state's sectors
# from the projected cloud. Only what differs from config/train.yaml, whose values stand for the rest.
steps: 150000             # the shipped grid's budget (its recipe's steps says it again)
env:
  initial_action: rest    # as config/train_guided.yaml: the state's previous action at a reset stands the robot
  state_source: cloud     # the 16 rings projected into the plane between state/floor and state/top (config/sim.yaml)
