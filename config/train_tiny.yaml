# A training of a few seconds, for the grid's machinery rather than for a policy: the cluster test
# (tests/python/test_cluster.py) and `rosrun drl_nav bench --cluster` run grids of it. Over config/train.yaml.
steps: 3000
start_steps: 300
batch_size: 32
hidden: [16, 16]
eval_every: 0             # one evaluation, at the end: what marks the run trained
checkpoint_every: 500     # six checkpoints, each sent to the head: a node that dies mid-run loses at most 500 steps
buffer_size: 5000
log_every_updates: 20
env:
  max_steps: 40
  curriculum_start: 3.0
  curriculum_steps: 1000
