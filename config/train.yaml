# Training hyperparameters; drl_nav.rl.config.TrainConfig holds the same values as its defaults.
# train.launch's steps and seed arguments override these.
steps: 110000             # SAC-dense passed 90 % on the fixed episodes at 60,000 steps (14 min here)
start_steps: 2000         # uniform random actions before the policy acts
batch_size: 128
updates_per_step: 1
update_every: 1           # steps between rounds of updates_per_step updates: a recurrent agent's update costs about
                          # eight of SAC's, and a round every few steps on a larger batch learns from as many samples
buffer_size: 300000
hidden: [128, 128]        # both hidden layers, actor and critics. With one BLAS thread SAC makes 60-100 updates/s
                          # here at 128 x 128 / batch 128 and 30-70 at the thesis code's 256 x 256 / 256 (bench's
                          # learner); the validation worlds rated both alike (results/pilots/nets_256), so the
                          # cheaper one stays
lr: 3.0e-4
gamma: 0.99
tau: 0.005
eval_every: 10000         # deterministic evaluation on the world's fixed episodes
checkpoint_every: 5000
log_every_updates: 100
seed: 0

memory:                   # drl_nav.agents.memory; SAC, TD3 and DDPG alike
  kind: none              # none: the thesis's memoryless state; gru: a recurrent agent, trained on sequences of the
                          # replay buffer; stack: the agent on the last `frames` states side by side
  units: 64               # gru: the GRU's width in the actor and in the critics
  length: 16              # gru: steps per sequence the losses see, after ...
  burn_in: 8              # ... steps that only warm the hidden state up (R2D2's zero start and burn-in)
  frames: 4               # stack: states side by side, zeros before an episode began

env:                      # drl_nav.rl.env.NavEnv
  max_steps: 500          # an episode's step limit (the thesis code's max_ep): a truncation, not a terminal state
  curriculum_start: 4.0   # m: drawn goals start this close and reach the whole world ...
  curriculum_steps: 60000 # ... after this many steps (0: no curriculum)
  initial_action: zero    # the state's previous action at a reset. zero, (0, 0), as the thesis-method and the
                          # first guided grids were trained, reads as 0.5 m/s straight on while the robot stands;
                          # rest, (-1, 0), the shipped grid's, is the action that stands it
                          # (config/train_guided.yaml, results/pilots/initial_rest_150k)
  state_source: scan      # the state's sectors from the planar scan (the thesis's) or from the projected cloud
                          # (cloud: it sees obstacles below the scan plane); the simulator is told at each reset
