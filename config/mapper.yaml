# Parameters of the mapper node (private: ~name), with their built-in defaults.
# mapping.launch loads this file. Wrong types or ranges stop the node with a
# message naming the parameter; unknown names are warned about.

frames:
  map: map
  odom: odom
  base: base_link

resolution: 0.05          # m per cell of /map (gmapping's default delta)
initial_size: 20.0        # m, square around the first pose; the grid grows beyond it
grow_margin: 5.0          # m added past a reading that falls outside
hit_guard: 0.05           # m before a return that its beam leaves alone (range noise is 0.01 m)
no_return_clears: true    # +inf readings (REP 117: nothing within range) free the beam up to range_max
map_publish_interval: 1.0 # s of scan time between /map publications
tf_timeout: 1.0           # s (wall) a scan or cloud waits for its tf before it is dropped and counted
max_odom_jump: 1.0        # m between two scans: the robot was re-placed (a simulator reset), a new map begins

log_odds:                 # occupancy as log-odds, clamped so cells can change their mind
  hit: 0.85               # p = 0.7 per return
  miss: -0.4              # p = 0.4 per beam passing through
  clamp_min: -2.0
  clamp_max: 3.5
  occupied_above: 0.2     # /map: 100 above this, 0 below free_below, -1 between
  free_below: -0.2

matcher:                  # scan-to-map matching on a normal-distributions map of past returns
  enabled: true           # false: map at the odometry pose (no SLAM)
  ndt_resolution: 0.25    # m per distribution cell
  ndt_min_points: 5       # returns a cell needs before it takes part
  ndt_min_stddev: 0.015   # m, floor of a cell's thin axis
  iterations: 12
  max_correction: 0.3     # m and rad: a larger correction of the odometry guess is rejected
  min_points: 30          # fewer returns matched: keep the odometry guess

octomap:                  # /velodyne_points into an octomap::OcTree from the same pose estimate
  enabled: true
  resolution: 0.1         # m
  max_range: 10.0         # m
  insert_every: 1         # every n-th cloud (an insertion takes ~10 ms)
  publish_interval: 2.0   # s between ~octomap_projected_map updates
  project_min_z: 0.05     # m, occupied voxels in this band make the 2D projection
  project_max_z: 2.0
save_dir: ""               # the only folder ~save_map and ~save_octomap write in; "": $ROS_HOME/drl_nav_maps
