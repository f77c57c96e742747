"""A world's fixed episodes (worlds/<world>.episodes.yaml), the one reader of that file: the evaluator, the
analysis and the grid all count and draw them from here."""
import functools

import yaml

from drl_nav.common.paths import require_episodes


def load_episodes(path):
    """A world's fixed episodes (worlds/<world>.episodes.yaml): [((x, y, yaw), (x, y))], start and goal."""
    with open(path) as f:
        eps = yaml.safe_load(f)
    if not isinstance(eps, list):
        raise ValueError("%s: expected a list of {start: [x, y, yaw], goal: [x, y]}" % path)
    return [(tuple(e["start"]), tuple(e["goal"])) for e in eps]


@functools.lru_cache(maxsize=None)
def episode_count(world):
    """How many fixed episodes a whole evaluation on a world holds: all of its file's (a test world's 64, a
    validation world's 32; a variant "sparse+perturb" has its world's)."""
    return len(load_episodes(require_episodes(world)))
