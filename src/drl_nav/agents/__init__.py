"""Off-policy agents in plain PyTorch, free of ROS: SAC, TD3 and DDPG behind
one interface (act, update, save, load)."""
from drl_nav.agents.base import Agent, CheckpointError
from drl_nav.agents.registry import ALGORITHMS, MEMORY_AGENTS, load_agent
from drl_nav.agents.replay_buffer import ReplayBuffer
from drl_nav.agents.sac import SAC
from drl_nav.agents.td3 import DDPG, TD3

__all__ = ["Agent", "CheckpointError", "load_agent", "ReplayBuffer", "SAC", "TD3", "DDPG", "ALGORITHMS",
           "MEMORY_AGENTS"]
