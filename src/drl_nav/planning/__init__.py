"""The classical planner without ROS: the C++ core's binding, parameters, costmap, global potential, DWA, the
A*+DWA baseline and the path guide that guided training uses."""
