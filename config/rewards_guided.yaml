# The reward coefficients of the guided grids (config/grids/rest.yaml, initial_zero.yaml): only what differs from
# config/rewards.yaml, whose coefficients stand for the rest. The pilots results/pilots/smooth_0.5 and
# doors_guided tried it first. Train with it as `roslaunch drl_nav train.launch ... rewards:=$PWD/config/rewards_guided.yaml`.
dense:
  smooth: 0.5             # r_smooth = -smooth * (|dv| + |dw|) between consecutive commands (m/s, rad/s). Ten
                          # times config/rewards.yaml's: at 0.05 SAC-dense stalled beside the goal in a cycle of
                          # period two through the previous action (w = +-0.17 rad/s), charged 0.017 a step
