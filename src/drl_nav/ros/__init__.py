"""The ROS side of the Python half: the simulator's and the mapper's clients, the path guide on the mapper's
grid, and running ROS processes on loopback."""
