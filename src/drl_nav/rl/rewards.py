"""The reward functions of thesis Table 4.1, each term returned on its own. Their coefficients have no defaults
in code: config/rewards.yaml holds them with where each value comes from, and another file (train.launch's
rewards:=) names only the coefficients it changes."""
import dataclasses

from drl_nav.common.config import ConfigError, as_dict, load, merge, read_yaml
from drl_nav.common.names import REWARDS as NAMES
from drl_nav.common.paths import package_path

TERMS = {"sparse": ("terminal", "velocity"),
         "slam": ("terminal", "gain", "laser", "velocity"),
         "dense": ("terminal", "progress", "smooth", "velocity", "laser", "map")}


class RewardError(ConfigError):
    pass


@dataclasses.dataclass
class Sparse:
    goal: float
    collision: float
    linear: float
    angular: float


@dataclasses.dataclass
class Slam:
    goal: float
    collision: float
    gain: float
    laser: float
    laser_range: float
    linear: float
    angular: float


@dataclasses.dataclass
class Dense:
    goal: float
    collision: float
    progress: float
    smooth: float
    linear: float
    eta_a: float
    laser: float
    laser_range: float
    map: float


@dataclasses.dataclass
class RewardsConfig:
    goal_radius: float
    min_goal_distance: float
    sparse: Sparse
    slam: Slam
    dense: Dense


def shipped_file():
    return package_path("config", "rewards.yaml")


def load_config(path=None):
    """The coefficients as a mapping: config/rewards.yaml's, with those of the file at `path` over them (a file of
    only the coefficients it changes, or a whole one). Checked here, so that a bad file fails before training."""
    values = read_yaml(shipped_file())
    if path and path != shipped_file():
        values = merge(values, read_yaml(path))
    checked(values, path or shipped_file())
    return values


def checked(values, source):
    try:
        return load(RewardsConfig, values, source)
    except RewardError:
        raise
    except ConfigError as e:
        raise RewardError(str(e)) from None


class Reward:
    """r(step) for one of the three reward functions; `needs_gain` tells whether the mapper is needed."""

    def __init__(self, name, config, source="rewards.yaml"):
        if name not in NAMES:
            raise RewardError("unknown reward '%s' (choose from %s)" % (name, ", ".join(NAMES)))
        cfg = config if isinstance(config, RewardsConfig) else checked(config, source)
        self.name, self.terms = name, TERMS[name]
        self.goal_radius, self.min_d = cfg.goal_radius, cfg.min_goal_distance
        self.c = as_dict(getattr(cfg, name))
        self.needs_gain = name in ("slam", "dense")

    def __call__(self, outcome, v, w, prev_v, prev_w, d_prev, d, d_total, min_range, gain_area):
        """outcome: 'goal', 'collision' or ''; velocities as applied (m/s, rad/s); distances in m;
        gain_area: m^2 of newly known map cells. Returns (reward, {term: value})."""
        c, t = self.c, {}
        if outcome:
            t["terminal"] = c["goal"] if outcome == "goal" else c["collision"]
            for name in self.terms[1:]:
                t[name] = 0.0
            return t["terminal"], t
        t["terminal"] = 0.0
        laser = -c.get("laser", 0.0) * max(0.0, 1.0 - min_range / c["laser_range"]) if "laser_range" in c else 0.0
        if self.name == "sparse":
            t["velocity"] = c["linear"] * v - c["angular"] * abs(w)
        elif self.name == "slam":
            t["gain"] = c["gain"] * gain_area / max(d, self.min_d)
            t["laser"] = laser
            t["velocity"] = c["linear"] * v - c["angular"] * abs(w)
        else:
            t["progress"] = c["progress"] * (d_prev - d) / max(d_total, 1e-6)
            t["smooth"] = -c["smooth"] * (abs(v - prev_v) + abs(w - prev_w))
            t["velocity"] = c["linear"] * (v - c["eta_a"] * abs(w))
            t["laser"] = laser
            t["map"] = c["map"] * gain_area / max(d, self.min_d)
        return sum(t.values()), t


def run_reward(config):
    """The reward a run was trained with, from its resolved config.yaml (its `reward` and `rewards`); None for a
    config without them (a bare checkpoint's folder, the baseline)."""
    if not config or "reward" not in config or "rewards" not in config:
        return None
    return Reward(config["reward"], config["rewards"], "the run's config.yaml")
