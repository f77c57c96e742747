# What one control period produced; the state of thesis §3.1 is built from it.
time stamp                       # sim time at the end of the period
uint32 step                      # control steps since the last reset
float32[] sectors                # minima of the front 180 deg planar scan, per sector (m); no return reads as max range
float32 min_range                # smallest reading of the planar scan (m)
geometry_msgs/Pose2D pose        # ground truth, world frame
geometry_msgs/Pose2D odom_pose   # wheel odometry, odom frame (origin: the episode start)
float64 linear_velocity          # ground truth, body frame (m/s)
float64 angular_velocity         # (rad/s)
float64 command_linear           # the command applied, after clamping
float64 command_angular
bool command_clamped
bool collision                   # the chassis touched an obstacle during the period
string collision_with            # that obstacle, as model::link::collision
bool collision_moving            # an obstacle touched was a moving one (collision_with may name a static one too)
float64 mover_distance           # gap from the robot (a disc of robot/radius) to the nearest mover (m); inf: none
float64 goal_x
float64 goal_y
float64 goal_distance            # eq. 1 (m)
float64 heading_error            # eq. 2, wrapped to [-pi, pi] (rad)
# What the simulator refused since it started, by kind; the first of each kind is also logged.
uint32 refused_cmd_vel           # cmd_vel messages with a value that is not finite, ignored
uint32 refused_steps             # step requests refused (a command that is not finite, a step before reset)
uint32 refused_resets            # reset requests refused (a pose in an obstacle or outside the world, ...)
