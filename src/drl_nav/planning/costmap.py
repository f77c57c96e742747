"""The occupancy grid as the planner reads it: cells, clearance to the nearest occupied cell, the inflation
cost. Cells outside the grid are unknown and count as free, as move_base's allow_unknown does."""
import math

import numpy as np

from drl_nav.planning.core import distance_transform

OCCUPIED = 50  # nav_msgs/OccupancyGrid: 100 occupied, 0 free, -1 unknown


def cells_of(shape, x0, y0, res, x, y):
    """Row and column of each point in a grid of shape (rows along y from y0, columns along x from x0), and
    whether it lies inside."""
    row = np.floor((np.asarray(y) - y0) / res).astype(int)
    col = np.floor((np.asarray(x) - x0) / res).astype(int)
    return row, col, (row >= 0) & (row < shape[0]) & (col >= 0) & (col < shape[1])


def lookup(grid, x0, y0, res, x, y):
    """grid's values at the points (rows along y from y0, columns along x from x0); inf off the grid."""
    row, col, inside = cells_of(grid.shape, x0, y0, res, x, y)
    out = np.full(np.shape(row), np.inf)
    out[inside] = grid[row[inside], col[inside]]
    return out


def body_clearance(costmap, params, x, y, yaw):
    """Clearance of the chassis at the poses: the least of its two circles' centre clearances."""
    x, y, yaw = np.asarray(x), np.asarray(y), np.asarray(yaw)
    return np.minimum.reduce([costmap.clearance(x + d * np.cos(yaw), y + d * np.sin(yaw))
                              for d in params.footprint_offsets])


class CostMap:
    """An occupancy grid with each cell's distance to the nearest occupied cell.
    Cells outside the grid are unknown and count as free, as move_base's
    allow_unknown does: the map grows as the robot drives."""

    def __init__(self, occupancy, resolution, origin, params):
        occ = np.asarray(occupancy)
        if occ.ndim != 2:
            raise ValueError("occupancy must be a 2-D array (rows along y), not shape %s" % (occ.shape,))
        self.resolution, self.origin, self.params = float(resolution), (float(origin[0]), float(origin[1])), params
        self.occupied = occ >= OCCUPIED
        if self.occupied.any():
            self.distance = distance_transform(self.occupied) * self.resolution
        else:
            self.distance = np.full(occ.shape, np.inf)

    @classmethod
    def around(cls, occupancy, resolution, origin, params, centre, half_width):
        """The part of the grid within half_width of centre: enough for the local controller,
        whose trajectories and clearances reach no farther, at a fraction of the cost."""
        occ = np.asarray(occupancy)
        c0 = max(0, int((centre[0] - half_width - origin[0]) / resolution))
        r0 = max(0, int((centre[1] - half_width - origin[1]) / resolution))
        c1 = min(occ.shape[1], int(math.ceil((centre[0] + half_width - origin[0]) / resolution)))
        r1 = min(occ.shape[0], int(math.ceil((centre[1] + half_width - origin[1]) / resolution)))
        window = occ[r0:max(r0, r1), c0:max(c0, c1)]
        return cls(window, resolution, (origin[0] + c0 * resolution, origin[1] + r0 * resolution), params)

    def clearance(self, x, y):
        """Distance (m) from the points to the nearest occupied cell; inf off the grid."""
        return lookup(self.distance, self.origin[0], self.origin[1], self.resolution, x, y)

    def clearance_on_grid(self, cx, cy):
        """clearance() at every point of the grid cx x cy (rows along cy), the same values: each row and column
        is found once, not once per point."""
        rows = np.floor((np.asarray(cy) - self.origin[1]) / self.resolution).astype(int)
        cols = np.floor((np.asarray(cx) - self.origin[0]) / self.resolution).astype(int)
        rows_inside = (rows >= 0) & (rows < self.distance.shape[0])
        cols_inside = (cols >= 0) & (cols < self.distance.shape[1])
        out = np.full((len(cy), len(cx)), np.inf)
        out[np.ix_(rows_inside, cols_inside)] = self.distance[np.ix_(rows[rows_inside], cols[cols_inside])]
        return out

    def inflation_cost(self, clearance):
        p = self.params
        c = np.clip((p.inflation_radius - clearance) / (p.inflation_radius - p.lethal_radius), 0.0, None)
        return np.minimum(c, 1.0) ** 2
