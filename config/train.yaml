# Training hyperparameters (drl_nav.training.DEFAULTS holds the same defaults).
# train.launch's steps and seed arguments override these.
steps: 100000
start_steps: 2000         # uniform random actions before the policy acts
batch_size: 256
updates_per_step: 1
buffer_size: 300000
hidden: [256, 256]        # both hidden layers, actor and critics (thesis code's networks are of this size)
lr: 3.0e-4
gamma: 0.99
tau: 0.005
eval_every: 10000         # deterministic evaluation on the world's fixed episodes
checkpoint_every: 5000
log_every_updates: 100
seed: 0

env:                      # drl_nav.env.NavEnv
  max_steps: 300          # an episode's step limit: a truncation, not a terminal state
  curriculum_start: 4.0   # m: drawn goals start this close and reach the whole world ...
  curriculum_steps: 50000 # ... after this many steps (0: no curriculum)
