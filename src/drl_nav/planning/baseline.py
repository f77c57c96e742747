"""The classical baseline: a global Dijkstra potential (navfn-style) on the mapper's occupancy grid inflated
by the robot radius, followed by a DWA local controller with the same velocity limits as the learned policies.

No ROS here: the grid comes in as a numpy array with its resolution and origin, so the planner is tested on
hand-made maps; drl_nav.nodes.evaluate wires it to the mapper's dynamic_map service and its pose estimate.
"""
import math

import numpy as np

from drl_nav.common.geometry import wrap
from drl_nav.planning.costmap import CostMap
from drl_nav.planning.dwa import DWA
from drl_nav.planning.params import PlannerParams
from drl_nav.planning.potential import Potential


class Replanning:
    """A global plan to a goal in the map frame, made anew every replan_every steps and at once
    when the robot's cell is cut off: what the classical baseline and the path guide share."""

    # The path guide reads the potential only along the path down from the robot; the baseline's controller
    # reads it all around the robot, so its search had better settle the whole grid at once.
    lazy_potential = False

    def __init__(self, params=None):
        self.params = params or PlannerParams()
        self.reset(None)

    def reset(self, goal):
        self.goal, self.potential, self.costmap, self.since_plan, self.plans = goal, None, None, 0, 0

    def replan_if_due(self, pose, grid):
        """grid() gives (occupancy, resolution, origin) of the map as it stands; asked only to plan."""
        if self.potential is None or self.since_plan >= self.params.replan_every or \
                not math.isfinite(self.potential.value_at(pose)):
            self.costmap = CostMap(*grid(), self.params)
            self.potential = Potential(self.costmap, self.goal, pose, lazy=self.lazy_potential)
            self.since_plan, self.plans = 0, self.plans + 1
        self.since_plan += 1


class ClassicalPlanner(Replanning):
    """A goal in the map frame, a map and a pose per step in, (v, w) out."""

    def __init__(self, params=None):
        self.dwa = DWA(params or PlannerParams())
        super().__init__(self.dwa.p)

    def reset(self, goal):
        super().reset(goal)
        self.stuck_steps = self.recoveries = 0
        self.idle, self.recovering = 0, False

    def command(self, pose, v0, w0, occupancy, resolution, origin, movers=None):
        """movers: (n, 5) x, y, vx, vy, radius of tracked movers (the velocity-aware variant), or None."""
        self.replan_if_due(pose, lambda: (occupancy, resolution, origin))
        if self.recovering:
            w = self._face_the_plan(pose)
            if w is not None:
                return 0.0, w
            self.recovering = False
        p = self.params
        reach = p.max_linear * p.horizon + p.inflation_radius + 0.5
        local = CostMap.around(occupancy, resolution, origin, p, pose, reach)
        v, w, admissible = self.dwa.choose(pose, v0, w0, local, self.potential, movers)
        self.stuck_steps += not admissible
        # DWA's local minimum: facing the lowest potential with an obstacle in the way, standing
        # still scores best for ever. After a second of that, turn in place onto the plan.
        self.idle = self.idle + 1 if v < 0.05 and abs(w) < 0.1 else 0
        if self.idle >= p.stall_steps:
            self.idle, self.recovering, self.recoveries = 0, True, self.recoveries + 1
        return v, w

    def _face_the_plan(self, pose):
        """The turn rate onto the global plan 1 m ahead, or None once facing it (or without a plan)."""
        path = self.potential.path(pose)
        if len(path) < 2:
            return None
        along = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(path, axis=0).T))])
        target = path[min(int(np.searchsorted(along, 1.0)), len(path) - 1)]
        error = math.atan2(target[1] - pose[1], target[0] - pose[0]) - pose[2]
        error = wrap(error)
        if abs(error) < 0.2:
            return None
        return float(np.clip(2.0 * error, -self.params.max_angular, self.params.max_angular))


def goal_in_map(pose, distance, heading_error):
    """The goal in the map frame, from the pose estimate and the relative goal that the policies see:
    at the start of an episode the goal enters the map frame this way, once."""
    bearing = pose[2] + heading_error
    return pose[0] + distance * math.cos(bearing), pose[1] + distance * math.sin(bearing)
