# The classical baseline of evaluate.launch policy:=astar_dwa (drl_nav.planning):
# a Dijkstra potential on the mapper's grid inflated by the robot radius, and a
# DWA local controller. Every value here is the built-in default; unknown names,
# non-numbers and non-positive values are refused with the file and field named.

max_linear: 1.0           # m/s, the learned policies' limit (thesis §3.1)
max_angular: 1.5707963    # rad/s
linear_accel: 2.5         # m/s^2: the dynamic window; the simulated motors reach ~4
angular_accel: 6.0        # rad/s^2
control_period: 0.1       # s, the simulator's

chassis_length: 0.455     # m: the footprint, two circles covering the simulator's P3-DX chassis, one on
chassis_width: 0.381      # each half of its length (0.22 m + footprint_margin); no sampled trajectory
chassis_behind: 0.05      # brings either closer to an occupied cell. m the chassis centre lies behind base_link
footprint_margin: 0.04    # m: map cells are 5 cm and the SLAM pose is ~1 cm off
lethal_radius: 0.36       # m: the global plan keeps this far from occupied cells; 1 m doors leave 0.5
inflation_radius: 1.0     # m: past this distance a cell costs nothing extra (costmap_2d's inflation_radius)
inflation_weight: 3.0     # extra cost per metre of path at lethal_radius, falling quadratically to zero
plan_resolution: 0.1      # m per Dijkstra cell: two map cells pooled, ~50 ms per plan of a 20 m map
replan_every: 10          # control steps (1 s) between global plans; also when the robot's cell is cut off
stall_steps: 10           # control steps standing still (DWA's local minimum) before turning in place onto the plan

horizon: 2.0              # s each sampled (v, w) is held (dwa_local_planner's sim_time is 1.7)
linear_samples: 7
angular_samples: 15
goal_tolerance: 0.2       # m: a trajectory passing this close to the goal wins (success needs 0.3)
lookahead: 0.6            # m: a trajectory is also judged by the potential this far ahead of its end
path_weight: 1.0          # cost per m between a trajectory and the global plan (dwa's path_distance_bias)
path_window: 3.0          # m of the plan ahead of the robot that count
clearance_weight: 0.5     # cost per unit of inflation cost met along a trajectory
speed_weight: 0.3         # cost per m/s below max_linear

# The velocity-aware variant, policy:=astar_dwa_tracked (drl_nav/planning/tracker.py): the scan cut into segments,
# those no wider than a mover tracked from scan to scan, and DWA's trajectories checked against each mover's
# position predicted at constant velocity for the moment the robot would be there.
track_gap: 0.25           # m between consecutive returns that ends a segment
track_max_width: 1.0      # m: a wider segment is a wall, never a mover (the worlds' movers are 0.2-0.8 m across)
track_min_radius: 0.15    # m: a mover's radius is at least this, however few beams it spans
track_gate: 0.6           # m from a track's prediction within which a segment is that track (1.2 m/s for 0.5 s)
track_alpha: 0.5          # alpha-beta filter: the share of the position's residual taken
track_beta: 0.3           # ... and of the residual per second added to the velocity
track_min_speed: 0.2      # m/s: a slower track is a static obstacle, left to the map
track_max_speed: 2.5      # m/s: a faster one is a wrong match; its velocity starts afresh
track_confirm: 3          # scans a track is seen before it counts as a mover
track_forget: 5           # scans a track goes unseen before it is dropped (behind another, for half a second)
track_margin: 0.05        # m added to a mover's radius
