"""NavEnv's guide for guidance:=path, on the mapper's grid and pose estimate."""
from drl_nav.common.names import GUIDANCE
from drl_nav.planning.guide import PathGuide
from drl_nav.planning.params import load_planner_params
from drl_nav.ros.mapper_client import MapReader


class MapPathGuide:
    """drl_nav.planning.guide.PathGuide on the mapper's grid (dynamic_map) and its pose estimate."""

    def __init__(self, params, map_service="/dynamic_map"):
        self.map = MapReader(map_service)
        self.guide = PathGuide(params)

    def begin(self, obs, pose):
        self.guide.begin((pose.x, pose.y, pose.theta), obs.goal_distance, obs.heading_error)

    def goal(self, obs, pose):
        return self.guide.relative_goal((pose.x, pose.y, pose.theta), obs.goal_distance, obs.heading_error,
                                        self.map.grid)


def check_guidance(guidance):
    if guidance not in GUIDANCE:
        raise ValueError("guidance:=%s: expected one of %s" % (guidance, ", ".join(GUIDANCE)))
    return guidance


def make_guide(guidance, baseline_config):
    """NavEnv's guide: None for direct; for path, the path guide on the mapper's grid with the planner of
    baseline_config (read only then; it waits for the mapper's grid)."""
    if check_guidance(guidance) == "direct":
        return None
    return MapPathGuide(load_planner_params(baseline_config))
