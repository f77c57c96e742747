#!/usr/bin/python3
"""Trains SAC on the simulated P3-DX (the thesis code's entry point):
    roslaunch drl_nav train.launch algorithm:=sac reward:=dense seed:=0"""
import sys

from drl_nav.nodes import entry

if __name__ == "__main__":
    sys.exit(entry.run("train", "sac"))
