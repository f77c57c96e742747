"""The reward functions of thesis Table 4.1, each term returned on its own."""
import yaml

NAMES = ("sparse", "slam", "dense")
TERMS = {"sparse": ("terminal", "velocity"),
         "slam": ("terminal", "gain", "laser", "velocity"),
         "dense": ("terminal", "progress", "smooth", "velocity", "laser", "map")}


class RewardError(ValueError):
    pass


def load_config(path):
    try:
        with open(path) as f:
            cfg = yaml.safe_load(f)
    except (OSError, yaml.YAMLError) as e:
        raise RewardError("%s: %s" % (path, e)) from e
    if not isinstance(cfg, dict):
        raise RewardError("%s: expected a mapping" % path)
    return cfg


class Reward:
    """r(step) for one of the three reward functions; `needs_gain` tells whether the mapper is needed."""

    def __init__(self, name, config, source="rewards.yaml"):
        if name not in NAMES:
            raise RewardError("unknown reward '%s' (choose from %s)" % (name, ", ".join(NAMES)))
        self.name, self.terms = name, TERMS[name]
        self.goal_radius = self._number(config, "goal_radius", source)
        self.min_d = self._number(config, "min_goal_distance", source)
        section = config.get(name)
        if not isinstance(section, dict):
            raise RewardError("%s: no '%s' section" % (source, name))
        self.c = {k: self._number(section, k, "%s: %s" % (source, name)) for k in section}
        needed = {"sparse": ("goal", "collision", "linear", "angular"),
                  "slam": ("goal", "collision", "gain", "laser", "laser_range", "linear", "angular"),
                  "dense": ("goal", "collision", "progress", "smooth", "linear", "eta_a", "laser", "laser_range",
                            "map")}[name]
        for k in needed:
            if k not in self.c:
                raise RewardError("%s: %s.%s is missing" % (source, name, k))
        self.needs_gain = name in ("slam", "dense")

    @staticmethod
    def _number(section, key, where):
        v = section.get(key)
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise RewardError("%s: '%s' must be a number, got %r" % (where, key, v))
        return float(v)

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
