#!/usr/bin/python3
"""The thesis code's replay buffer module, kept as a thin alias of drl_nav.agents.replay_buffer."""
from drl_nav.agents.replay_buffer import ReplayBuffer  # noqa: F401
