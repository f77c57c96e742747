#!/usr/bin/python3
"""The thesis code's environment module, kept as a thin alias of drl_nav.rl.env."""
from drl_nav.rl.env import NavEnv  # noqa: F401
from drl_nav.rl.state import heading_eq3  # noqa: F401
