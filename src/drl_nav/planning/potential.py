"""The global plan: navfn's potential, Dijkstra from the goal over a coarse grid of the costmap, and the
path down it."""
import math

import numpy as np

from drl_nav.planning.core import LazyDijkstra, descend, grid_dijkstra
from drl_nav.planning.costmap import cells_of, lookup


class Potential:
    """Cost-to-goal (m, inflated) of each cell of a coarse grid that covers the
    map, the robot and the goal; Dijkstra from the goal over 8-connected cells.
    lazy: the search settles only the cells that at() and path() ask for (and
    those nearer the goal), so values is final only there; the answers are
    the same to the bit."""

    def __init__(self, costmap, goal, robot, margin=3.0, lazy=False):
        p = costmap.params
        res = p.plan_resolution
        h, w = costmap.distance.shape
        x0, y0 = costmap.origin
        x1, y1 = x0 + w * costmap.resolution, y0 + h * costmap.resolution
        self.x0 = math.floor((min(x0, goal[0] - margin, robot[0] - margin)) / res) * res
        self.y0 = math.floor((min(y0, goal[1] - margin, robot[1] - margin)) / res) * res
        cols = int(math.ceil((max(x1, goal[0] + margin, robot[0] + margin) - self.x0) / res))
        rows = int(math.ceil((max(y1, goal[1] + margin, robot[1] + margin) - self.y0) / res))
        self.res, self.shape = res, (rows, cols)
        cx = self.x0 + res * (np.arange(cols) + 0.5)
        cy = self.y0 + res * (np.arange(rows) + 0.5)
        X, Y = np.meshgrid(cx, cy)
        # A coarse cell's clearance: the least of the map cells under it, its centre sampled
        # with a half-cell allowance so pooling never hides a wall.
        clearance = costmap.clearance_on_grid(cx, cy) - 0.5 * res
        cost = costmap.inflation_cost(clearance) * p.inflation_weight
        # The robot may stand closer to a wall than the plan would pass (it squeezed by, or the
        # map grew next to it), and the goal may too: cells near either, outside obstacles, stay
        # open so that the potential around them is finite and leads out.
        near = np.zeros(self.shape, bool)
        for centre, radius in ((robot, p.lethal_radius + 0.2), (goal, p.goal_tolerance)):
            around = self._window(centre, radius)
            near[around] |= np.hypot(X[around] - centre[0], Y[around] - centre[1]) <= radius
        near &= clearance > 0.5 * p.footprint_radius
        g = self._cell(goal)
        self.goal = (float(goal[0]), float(goal[1]))
        # A door the noisy map shows narrower than lethal_radius allows is still worth trying with
        # what the chassis needs before falling back to the straight line.
        for radius in (p.lethal_radius, p.footprint_radius + 0.02):
            free = (clearance >= radius) | near
            free[g] = True
            self._search = LazyDijkstra(free, cost, res, g) if lazy else None
            self.values = self._search.values if lazy else grid_dijkstra(free, cost, res, g)
            self.radius = radius
            self.reachable_from_robot = math.isfinite(self.value_at(robot))
            if self.reachable_from_robot:
                break

    def _window(self, centre, radius):
        """Slices of the grid that hold every cell whose centre lies within radius of centre."""
        def span(c0, origin, n):
            return slice(min(max(math.floor((c0 - radius - origin) / self.res) - 1, 0), n),
                         min(max(math.ceil((c0 + radius - origin) / self.res) + 1, 0), n))
        return span(centre[1], self.y0, self.shape[0]), span(centre[0], self.x0, self.shape[1])

    def _cell(self, xy):
        r = int((xy[1] - self.y0) / self.res)
        c = int((xy[0] - self.x0) / self.res)
        return min(max(r, 0), self.shape[0] - 1), min(max(c, 0), self.shape[1] - 1)

    def path(self, start, max_cells=2000):
        """Cell centres from start down the potential to the goal (steepest descent over the 8
        neighbours): the global plan, empty where start is cut off."""
        r, c = self._cell(start)
        if self._search is not None:
            # Every cell down from the start is then final, and every other one larger than the start's.
            self._search.settle(r, c)
        cells = descend(self.values, (r, c), self._cell(self.goal), max_cells).astype(float)
        return np.stack([self.x0 + self.res * (cells[:, 1] + 0.5), self.y0 + self.res * (cells[:, 0] + 0.5)], axis=1)

    def at(self, x, y):
        """Cost-to-goal at the points; inf where blocked or unreachable."""
        if self._search is not None:
            row, col, inside = cells_of(self.shape, self.x0, self.y0, self.res, x, y)
            for r, c in zip(row[inside], col[inside]):
                self._search.settle(r, c)
        return lookup(self.values, self.x0, self.y0, self.res, x, y)

    def value_at(self, xy):
        """at() of one point, which the path guide asks at every step: in plain floats, the same ones."""
        if not (math.isfinite(xy[0]) and math.isfinite(xy[1])):
            return math.inf
        row, col = math.floor((xy[1] - self.y0) / self.res), math.floor((xy[0] - self.x0) / self.res)
        if not (0 <= row < self.shape[0] and 0 <= col < self.shape[1]):
            return math.inf
        if self._search is not None:
            self._search.settle(row, col)
        return float(self.values[row, col])

    def estimate(self, x, y):
        """Cost-to-goal where the robot has a path; else, with no path in the map as it stands,
        the straight-line distance: the robot then heads for the goal as the crow flies."""
        if self.reachable_from_robot:
            return self.at(x, y)
        return np.hypot(np.asarray(x) - self.goal[0], np.asarray(y) - self.goal[1])
