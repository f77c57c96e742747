"""The path guide (guidance:=path): the goal a path-guided policy sees, moved onto the global plan."""
import math

import numpy as np

from drl_nav.common.geometry import wrap
from drl_nav.planning.baseline import Replanning, goal_in_map


class PathGuide(Replanning):
    """The goal as a path-guided policy sees it (guidance:=path). The policies' state has no
    memory, so a goal behind a partition draws them straight at the wall; the plan on the map
    built so far knows the door. The guide pulls the plan taut from the robot: its first corner,
    the last point of the plan in the robot's line of sight, gives the bearing, and the distance
    is the way to the goal through it. While the goal itself is in sight, as it is in the open
    and in unmapped space, the goal stays what it is."""

    lazy_potential = True

    def begin(self, pose, distance, heading_error):
        self.reset(goal_in_map(pose, distance, heading_error))

    def relative_goal(self, pose, distance, heading_error, grid):
        """(distance, heading error) of the goal as the guided policy sees it. The turn from the goal's
        bearing to the corner's, both from the pose estimate, is added to the true heading error, so
        that the state stays exact wherever the goal is in sight."""
        guided = self.guide(pose, grid)
        if guided is None:
            return distance, heading_error
        along, bearing = guided
        turn = bearing - math.atan2(self.goal[1] - pose[1], self.goal[0] - pose[0])
        heading = heading_error + turn
        return along, wrap(heading)

    def guide(self, pose, grid):
        """(distance to the goal via the corner, bearing of the corner in the map frame), or None
        where the goal is in sight or there is no plan (grid: as Replanning.replan_if_due's)."""
        self.replan_if_due(pose, grid)
        if not self.potential.reachable_from_robot:
            return None
        path = self.potential.path(pose)
        if len(path) < 2:
            return None
        if math.hypot(path[-1, 0] - self.goal[0], path[-1, 1] - self.goal[1]) <= self.potential.res:
            path[-1] = self.goal  # the goal's own position, not its cell's centre
        # Every other cell of the plan is enough to find the corner to a fifth of a metre.
        candidates = np.unique(np.r_[np.arange(0, len(path), 2), len(path) - 1])
        seen = self._in_sight(pose, path[candidates])
        if seen.all():
            return None
        k = candidates[max(int(np.argmin(seen)) - 1, 0)]
        corner = path[k]
        rest = float(np.hypot(*np.diff(path[k:], axis=0).T).sum())
        return math.hypot(corner[0] - pose[0], corner[1] - pose[1]) + rest, \
            math.atan2(corner[1] - pose[1], corner[0] - pose[0])

    def _in_sight(self, pose, points):
        """Whether the straight line from the robot to each point keeps the chassis clear of the map's
        walls. The first few decimetres do not count: the robot may stand closer than that already.
        A line through a wall passes within half a step of it, so steps of 0.1 m find every wall."""
        p = self.params
        step = 0.1
        length = np.hypot(points[:, 0] - pose[0], points[:, 1] - pose[1])
        t = np.arange(step, max(float(length.max()), step) + step, step)
        x = pose[0] + (points[:, 0:1] - pose[0]) * np.minimum(t[None, :] / np.maximum(length[:, None], 1e-9), 1.0)
        y = pose[1] + (points[:, 1:2] - pose[1]) * np.minimum(t[None, :] / np.maximum(length[:, None], 1e-9), 1.0)
        clear = self.costmap.clearance(x, y) >= p.footprint_radius
        clear |= t[None, :] <= p.lethal_radius + 0.2
        return clear.all(axis=1)
