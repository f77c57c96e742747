steps: 220000
start_steps: 2000
batch_size: 128
updates_per_step: 1
update_every: 1
buffer_size: 300000
hidden:
- 128
- 128
lr: 0.0003
gamma: 0.99
tau: 0.005
eval_every: 10000
checkpoint_every: 5000
log_every_updates: 100
seed: 1
memory:
  kind: stack
  units: 64
  length: 16
  burn_in: 8
  frames: 4
algorithm: sac
reward: slam
world: train_structures
env:
  max_steps: 500
  curriculum_start: 4.0
  curriculum_steps: 60000
  initial_action: zero
  state_source: scan
rewards:
  goal_radius: 0.3
  min_goal_distance: 0.5
  sparse:
    goal: 200.0
    collision: -100.0
    linear: 1.0
    angular: 1.0
  slam:
    goal: 200.0
    collision: -100.0
    gain: 1.0
    laser: 0.5
    laser_range: 1.0
    linear: 0.5
    angular: 0.5
  dense:
    goal: 200.0
    collision: -100.0
    progress: 100.0
    smooth: 0.05
    linear: 0.1
    eta_a: 0.5
    laser: 0.5
    laser_range: 1.0
    map: 0.2
guidance: direct
perturb: {}
