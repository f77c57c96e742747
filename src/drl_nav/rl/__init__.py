"""Reinforcement learning without ROS: actions, rewards, the navigation environment (over any simulator client),
the training and evaluation loops, their configuration, logs and the validation pick."""
