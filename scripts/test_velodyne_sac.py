#!/usr/bin/python3
"""Evaluates a trained SAC policy on a world's fixed episodes (the thesis code's entry point):
    rosrun drl_nav test_velodyne_sac.py _policy:=<run dir or checkpoint> _world:=train
beside a lockstep simulator and mapper (roslaunch drl_nav sim.launch lockstep:=true world:=train; mapping.launch)."""
import sys

from drl_nav.nodes import entry

if __name__ == "__main__":
    sys.exit(entry.run("fixed_episodes", "sac"))
