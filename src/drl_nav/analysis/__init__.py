"""Scoring and reporting without ROS: bag scoring, metrics, the comparison across runs, figures and the grid's
report."""
