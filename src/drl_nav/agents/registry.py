"""The agents by name, and the agent a checkpoint holds."""
from drl_nav.agents.base import CheckpointError, read_checkpoint
from drl_nav.agents.memory import (RecurrentDDPG, RecurrentSAC, RecurrentTD3, StackedDDPG, StackedSAC,
                                   StackedTD3)
from drl_nav.agents.sac import SAC
from drl_nav.agents.td3 import DDPG, TD3
from drl_nav.common.names import ALGORITHMS as NAMES

ALGORITHMS = dict(zip(NAMES, (SAC, TD3, DDPG)))
assert all(cls.name == name for name, cls in ALGORITHMS.items())
# The agents with memory, by (TrainConfig.memory.kind, algorithm); a checkpoint names its class.
MEMORY_AGENTS = {("gru", "sac"): RecurrentSAC, ("gru", "td3"): RecurrentTD3, ("gru", "ddpg"): RecurrentDDPG,
                 ("stack", "sac"): StackedSAC, ("stack", "td3"): StackedTD3, ("stack", "ddpg"): StackedDDPG}
KINDS = dict(ALGORITHMS, **{cls.name: cls for cls in MEMORY_AGENTS.values()})


def load_agent(path, **overrides):
    """The agent a checkpoint holds, rebuilt from its own hyperparameters."""
    _, meta = read_checkpoint(path)
    cls = KINDS.get(meta["algorithm"])
    if cls is None:
        raise CheckpointError("%s: unknown algorithm '%s'" % (path, meta["algorithm"]))
    hp = dict(meta["hyperparameters"], **overrides)
    agent = cls(**hp)
    agent.load(path)
    return agent
