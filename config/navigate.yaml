# navigate.launch: a trained policy driving a robot (drl_nav.planning.safety). Every value here is the
# built-in default; a file given as config:= names only what it changes. Unknown names are warned about,
# non-numbers and non-positive values refused with the file and field named.

safety:                     # between the policy and the motors, at every control period
  stale_after: 0.3          # s: a scan (or cloud) or odometry older than this stops the robot at once
  stop_distance: 0.2        # m of free floor kept ahead of the chassis along the commanded arc, beyond the
                            # braking distance at the commanded speed; inside it the forward speed goes to 0
                            # and turning in place stays allowed, so the policy can turn away
  side_margin: 0.05         # m each side of the chassis the corridor is wider
  linear_accel: 2.5         # m/s^2: the baseline's dynamic window; the simulated motors reach ~4
  linear_decel: 4.0         # m/s^2 of braking
  angular_accel: 6.0        # rad/s^2
  max_linear: 1.0           # m/s: the policies' range (thesis §3.1); lower it to slow a real robot down
  max_angular: 1.5707963    # rad/s
  chassis_length: 0.455     # m: the P3-DX chassis (config/baseline.yaml's)
  chassis_width: 0.381
  chassis_behind: 0.05      # m the chassis centre lies behind base_link (the axle)

goal:                       # what ends a goal of the move_base action (or of /move_base_simple/goal)
  time_limit: 120.0         # s: aborted as a timeout; the test worlds' 500-step limit is 50 s
  progress_window: 30.0     # s within which the robot must come progress_distance closer ...
  progress_distance: 0.5    # m ... or the goal is aborted for no progress
  blocked_limit: 10.0       # s of the safety layer holding the robot before an object: aborted, collision risk
  sensor_limit: 5.0         # s without a fresh scan or odometry: aborted, no sensor data

base_height: 0.0            # m base_link lies above the ground (0: on it, as in the simulator)
floor: 0.12                 # m: cloud points below this height are the floor (config/sim.yaml state/floor)
top: 0.5                    # m: the robot drives under anything higher (state/top)
