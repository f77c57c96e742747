# Parameters of the simulator node (private: ~name). Every value here is the
# built-in default; sim.launch loads this file, so edit it or override on the
# command line. Out-of-range or wrongly typed values stop the node with a
# message that names the parameter; unknown names are warned about.

world: cluttered          # a name in worlds/ (train, sparse, cluttered) or a path to an SDF file
lockstep: false           # true: time advances only through ~step (training); false: free-running
step_socket: true         # lockstep: ~step also on a Unix socket in a folder of mode 0700 (~step_socket_path), with less
                          # overhead than rospy's service call; drl_nav.ros.sim_client steps through it when it is there
real_time_factor: 1.0     # free-running speed; 0 = as fast as possible
cmd_timeout: 0.5          # s of sim time without cmd_vel before the robot brakes (free-running)
seed: 0                   # seeds placement, sensor noise, odometry noise and ODE
control_period: 0.1       # s per action and per published scan (thesis: 10 Hz)
# start: [x, y, yaw]      # free-running initial pose; default: the world's first episode, else drawn
# goal: [x, y]

physics:
  step_size: 0.01         # s; ODE steps per control period = control_period / step_size

robot:                    # Pioneer 3-DX (Adept MobileRobots data sheet)
  max_linear: 1.0         # m/s, thesis §3.1: v in [0, 1]
  max_angular: 1.5707963  # rad/s, thesis §3.1: w in [-pi/2, pi/2]
  wheel_radius: 0.0975    # m, 195 mm wheels
  wheel_separation: 0.33  # m, track width
  wheel_torque: 2.5       # N m per motor; caps acceleration near 4 m/s^2
  radius: 0.3             # m, free space a start or goal needs around it

odom:                     # wheel-encoder odometry on /odom and tf odom -> base_link
  wheel_noise: 0.02       # relative stddev of each wheel's travel per control step
  wheel_radius_bias: 0.002  # relative left/right radius mismatch: a slow, systematic heading drift

lidar:                    # Velodyne-like (thesis §3.1)
  rings: 16
  vertical_fov_deg: 30    # rings spread evenly over +-15 deg
  samples: 360            # per ring, across the horizontal field of view
  horizontal_fov_deg: 180 # the front half, as the thesis's state uses
  min_range: 0.1          # m
  max_range: 10.0         # m
  noise_stddev: 0.01      # m, Gaussian range noise
  state_sectors: 21       # sector minima of the planar scan that enter the RL state
  publish_cloud: true     # false in training: the full 16-ring cloud is cast only when published
  mount_x: 0.0            # m, sensor position on base_link
  mount_z: 0.32

reset:                    # random starts and goals (training)
  min_goal_distance: 1.5  # m
  max_goal_distance: 0.0  # m, 0 = anywhere in the world
  margin: 0.2             # m of free space beyond robot/radius around drawn poses
  max_tries: 5000

state:                    # where the state's 21 sectors come from
  source: scan            # scan: the planar scan in the sensor's plane (0.32 m up), as the shipped policies were
                          # trained; cloud: the 16-ring cloud projected between floor and top, which also sees
                          # obstacles below or above the scan plane
  floor: 0.12             # m above the ground: the thesis code keeps cloud points above -0.2 m in the sensor frame
  top: 0.5                # m: above the robot's top (its sensor reaches 0.356 m), with a margin; higher it drives under

frames:
  world: world            # ground truth frame of /ground_truth/odom
  odom: odom
  base: base_link
  sensor: velodyne
