# Domain randomisation (thesis §5.2), loaded into the simulator's perturb/ parameters by
#   roslaunch drl_nav train.launch perturb:=$(rospack find drl_nav)/config/perturb.yaml      (training)
#   roslaunch drl_nav evaluate.launch perturb:=$(rospack find drl_nav)/config/perturb.yaml   (a perturbed test)
# Each field is [lo, hi]; every reset draws each value uniformly from it, from a stream of its own that the
# reset's seed reseeds: fixed episode i of a world is perturbed the same way in every evaluation. A field left out
# keeps the value config/sim.yaml gives. These ranges bracket what a Pioneer 3-DX with a VLP-16 meets; widen
# them for a robot less like the simulated one.
enabled: true
lidar_noise: [0.0, 0.05]   # m, stddev of every range (the simulator's 0.01; a VLP-16's is quoted at 0.03)
dropout: [0.0, 0.05]       # share of returns lost (dark, glossy or glass surfaces), read as no return
latency: [0, 2]            # control periods the state lags the robot (0-200 ms: driver, network, inference)
wheel_noise: [0.01, 0.05]  # relative wheel-travel noise of the odometry (the simulator's 0.02)
friction: [0.6, 1.2]       # wheel-ground friction (1.0: the simulator's rubber on a hard floor)
mass: [8.0, 12.0]          # kg of the chassis (9; a payload or a laptop on top)
torque: [2.0, 3.0]         # N m per motor (2.5): worn motors, a low battery
