# The discount pilot's training (config/grids/pilot_gamma.yaml): config/train_memory_stack.yaml's, the stacked
# state on the thesis's inputs, with a longer horizon. Only what differs from config/train.yaml.
# Why: at gamma 0.99 (train.yaml; the thesis gives none) the returns look about 100 steps ahead, while a door
# in a partition is often 100-300 steps of driving away along the wall, so a detour from the goal's bearing costs
# the dense reward's progress now and pays back almost nothing. 0.995 looks 200 steps ahead, and keeps what driving
# in circles is worth for ever (dense: 0.1 v / (1 - gamma) = 20) a tenth of the goal's 200.
memory:
  kind: stack             # frames 4: config/train.yaml's
gamma: 0.995
