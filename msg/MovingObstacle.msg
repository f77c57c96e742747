# One moving obstacle (a Gazebo actor, or a mover of the drl_nav_movers plugin), world frame.
string name                      # its model; the collision the robot can touch is <name>::link::collision (actors: their own)
string shape                     # box | cylinder
string behaviour                 # scripted (an actor) | bounce | patrol | pedestrian
geometry_msgs/Vector3 size       # box: full extent; cylinder: (radius, radius, length)
geometry_msgs/Pose2D pose
geometry_msgs/Vector3 velocity   # planar linear velocity (m/s); z unused
