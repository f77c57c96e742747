"""The training configuration (config/train.yaml, train.launch's config:=): the defaults live here, in the
dataclasses; config/train.yaml holds the same values with the reasons for them (a test checks that they agree),
and a file given to train.launch names only what it changes."""
import dataclasses
from typing import List

from drl_nav.common.config import ConfigError, as_dict, choice, load, load_file  # noqa: F401 (ConfigError: API)

# The state's previous action at a reset (env/initial_action). zero, the thesis-method and first guided grids',
# reads as 0.5 m/s straight on although the robot stands; rest, the shipped grid's, is the action that stands it
# (v = 0, w = 0).
INITIAL_ACTIONS = {"zero": (0.0, 0.0), "rest": (-1.0, 0.0)}
# Where the state's 21 sectors come from (the simulator's state/source): the planar scan, as the thesis's state
# and every shipped policy, or the 16-ring cloud projected between a floor and the robot's height.
STATE_SOURCES = ("scan", "cloud")


@dataclasses.dataclass
class EnvConfig:
    max_steps: int = 500            # an episode's step limit: a truncation, not a terminal state
    curriculum_start: float = 4.0   # m: drawn goals start this close and reach the whole world ...
    curriculum_steps: int = 60000   # ... after this many steps (0: no curriculum)
    initial_action: str = choice("zero", INITIAL_ACTIONS)
    state_source: str = choice("scan", STATE_SOURCES)

    def validate(self):
        for name in ("max_steps", "curriculum_start", "curriculum_steps"):
            if getattr(self, name) < 0:
                return "'%s' must be >= 0, got %r" % (name, getattr(self, name))
        return None


# The policy's memory: none (the thesis's memoryless agent), gru (a recurrent SAC on sequences with a burn-in) or
# stack (SAC on the last `frames` states side by side); drl_nav.agents.memory.
MEMORIES = ("none", "gru", "stack")


@dataclasses.dataclass
class MemoryConfig:
    kind: str = choice("none", MEMORIES)
    units: int = 64                 # gru: the GRU's width, in the actor and in the critics
    length: int = 16                # gru: steps per training sequence that the losses see ...
    burn_in: int = 8                # ... after this many that only warm the hidden state up
    frames: int = 4                 # stack: states side by side

    def validate(self):
        for name in ("units", "length", "frames"):
            if getattr(self, name) < 1:
                return "'%s' must be >= 1, got %r" % (name, getattr(self, name))
        if self.burn_in < 0:
            return "'burn_in' must be >= 0, got %r" % self.burn_in
        return None


@dataclasses.dataclass
class TrainConfig:
    steps: int = 110000             # environment steps in total
    start_steps: int = 2000         # uniform random actions first, to fill the buffer
    batch_size: int = 128
    updates_per_step: int = 1
    update_every: int = 1           # env steps between rounds of updates_per_step updates (1: every step)
    buffer_size: int = 300000
    hidden: List[int] = dataclasses.field(default_factory=lambda: [128, 128])
    lr: float = 3.0e-4
    gamma: float = 0.99
    tau: float = 0.005
    eval_every: int = 10000         # steps between deterministic evaluations (0: only at the end)
    checkpoint_every: int = 5000
    log_every_updates: int = 100
    seed: int = 0
    memory: MemoryConfig = dataclasses.field(default_factory=MemoryConfig)
    env: EnvConfig = dataclasses.field(default_factory=EnvConfig)

    def validate(self):
        for key in ("steps", "batch_size", "updates_per_step", "update_every", "buffer_size", "log_every_updates"):
            if getattr(self, key) < 1:
                return "'%s' must be >= 1, got %r" % (key, getattr(self, key))
        for key in ("start_steps", "eval_every", "checkpoint_every", "seed"):
            if getattr(self, key) < 0:
                return "'%s' must be >= 0, got %r" % (key, getattr(self, key))
        if not (0 < self.gamma < 1) or not (0 < self.tau <= 1) or not (self.lr > 0):
            return "need 0 < gamma < 1, 0 < tau <= 1, lr > 0"
        if not self.hidden or not all(h > 0 for h in self.hidden):
            return "'hidden' must be a list of positive layer widths"
        return None

    def without_env(self):
        """The top-level fields, as a run's config.yaml holds them beside its env section."""
        return {k: v for k, v in as_dict(self).items() if k != "env"}


TRAIN_FIELDS = tuple(f.name for f in dataclasses.fields(TrainConfig) if f.name != "env")


def resolve_config(values=None, source="config"):
    """A TrainConfig from a mapping of the fields it changes."""
    return load(TrainConfig, values, source)


def load_train_file(path, **overrides):
    """A TrainConfig from a file of the fields it changes (config/train.yaml itself, or a file such as
    config/train_guided.yaml), with overrides (train.launch's seed and steps) over it."""
    cfg = dataclasses.replace(load_file(TrainConfig, path), **overrides)
    problem = cfg.validate()
    if problem:
        raise ConfigError("%s: %s" % (path, problem))
    return cfg


def from_run(resolved, source):
    """The TrainConfig of a run's resolved config.yaml; a run from before env/initial_action was recorded was
    trained with its default."""
    values = {k: resolved[k] for k in TRAIN_FIELDS if k in resolved}
    values["env"] = resolved.get("env") or {}
    return load(TrainConfig, values, source)
