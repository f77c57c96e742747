"""The classical baseline: a global Dijkstra potential (navfn-style) on the
mapper's occupancy grid inflated by the robot radius, followed by a DWA local
controller with the same velocity limits as the learned policies.

No ROS here: the grid comes in as a numpy array with its resolution and
origin, so the planner is tested on hand-made maps. evaluate_node wires it to
the mapper's dynamic_map service and its pose estimate.
"""
import ctypes
import functools
import math
from dataclasses import dataclass, fields

import numpy as np

OCCUPIED = 50  # nav_msgs/OccupancyGrid: 100 occupied, 0 free, -1 unknown
# Neighbour offsets (row, column), each undirected pair of cells once: the order the C++ core takes lengths in.
NEIGHBOUR_OFFSETS = ((0, 1), (1, 0), (1, 1), (1, -1))
PLANNER_CORE = "libdrl_nav_planner_core.so"


@functools.lru_cache(maxsize=None)
def planner_core():
    """The C++ core (src/planner_core), which catkin builds into devel/lib, on the library path once
    devel/setup.bash is sourced. scipy's Dijkstra and distance transform took ~140 and ~40 ms for a 20 m map's
    plan, and the path guide plans every second of every guided episode, in training too."""
    try:
        lib = ctypes.CDLL(PLANNER_CORE)
    except OSError as e:
        raise OSError("%s: %s (build the workspace with make build, then source catkin_ws/devel/setup.bash)"
                      % (PLANNER_CORE, e)) from None
    flags = np.ctypeslib.ndpointer(np.uint8, flags="C_CONTIGUOUS")
    doubles = np.ctypeslib.ndpointer(np.float64, flags="C_CONTIGUOUS")
    lib.drl_nav_grid_dijkstra.argtypes = [ctypes.c_int, ctypes.c_int, flags, doubles, doubles, ctypes.c_int,
                                          ctypes.c_int, doubles]
    lib.drl_nav_grid_dijkstra.restype = ctypes.c_int
    lib.drl_nav_distance_transform.argtypes = [ctypes.c_int, ctypes.c_int, flags, doubles]
    lib.drl_nav_distance_transform.restype = ctypes.c_int
    lib.drl_nav_dijkstra_new.argtypes = lib.drl_nav_grid_dijkstra.argtypes
    lib.drl_nav_dijkstra_new.restype = ctypes.c_void_p
    lib.drl_nav_dijkstra_settle.argtypes = [ctypes.c_void_p, ctypes.c_int, ctypes.c_int]
    lib.drl_nav_dijkstra_settle.restype = ctypes.c_int
    lib.drl_nav_dijkstra_delete.argtypes = [ctypes.c_void_p]
    lib.drl_nav_dijkstra_delete.restype = None
    lib.drl_nav_descend.argtypes = [ctypes.c_int, ctypes.c_int, doubles, ctypes.c_int, ctypes.c_int, ctypes.c_int,
                                    ctypes.c_int, ctypes.c_int, np.ctypeslib.ndpointer(np.intc, flags="C_CONTIGUOUS")]
    lib.drl_nav_descend.restype = ctypes.c_int
    return lib


def distance_transform(occupied):
    """Each cell's distance (in cells) to the nearest occupied one, as scipy.ndimage.distance_transform_edt(
    ~occupied) gives it, to the bit; the grid must hold an occupied cell."""
    occupied = np.ascontiguousarray(occupied, dtype=np.uint8)
    if occupied.ndim != 2 or occupied.size == 0 or not occupied.any():
        raise ValueError("need a non-empty 2-D grid with an occupied cell, not shape %s" % (occupied.shape,))
    out = np.empty(occupied.shape)
    planner_core().drl_nav_distance_transform(occupied.shape[0], occupied.shape[1], occupied, out)
    return out


def _dijkstra_arguments(free, cost, resolution, goal_cell):
    free = np.ascontiguousarray(free, dtype=np.uint8)
    cost = np.ascontiguousarray(cost, dtype=np.float64)
    if free.ndim != 2 or cost.shape != free.shape:
        raise ValueError("free and cost must be 2-D arrays of one shape, not %s and %s" % (free.shape, cost.shape))
    rows, cols = free.shape
    if not (0 <= goal_cell[0] < rows and 0 <= goal_cell[1] < cols):
        raise ValueError("goal cell %s outside the %d x %d grid" % (tuple(goal_cell), rows, cols))
    lengths = np.array([resolution * math.hypot(dr, dc) for dr, dc in NEIGHBOUR_OFFSETS])
    return rows, cols, free, cost, lengths, int(goal_cell[0]), int(goal_cell[1])


def grid_dijkstra(free, cost, resolution, goal_cell):
    """Least cost-to-goal of each cell of an 8-connected grid: an edge between free neighbours weighs its
    length times 1 + the mean of their two costs. inf where no free path leads to the goal."""
    args = _dijkstra_arguments(free, cost, resolution, goal_cell)
    out = np.empty(args[2].shape)
    planner_core().drl_nav_grid_dijkstra(*args, out)
    return out


class LazyDijkstra:
    """grid_dijkstra's search, settled only as far as settle() asks. values holds grid_dijkstra's cost-to-goal
    of every cell no farther from the goal than an asked one, and elsewhere inf or an upper bound of it."""

    def __init__(self, free, cost, resolution, goal_cell):
        args = _dijkstra_arguments(free, cost, resolution, goal_cell)
        self.values = np.empty(args[2].shape)
        self._lib = planner_core()
        self._search = self._lib.drl_nav_dijkstra_new(*args, self.values)

    def settle(self, row, col):
        """Makes (row, col)'s value final, and that of every cell no farther from the goal."""
        if self._lib.drl_nav_dijkstra_settle(self._search, int(row), int(col)) != 0:
            raise ValueError("cell (%d, %d) outside the %d x %d grid" % ((row, col) + self.values.shape))

    def __del__(self):
        if getattr(self, "_search", None):
            self._lib.drl_nav_dijkstra_delete(self._search)
            self._search = None


def descend(values, start_cell, goal_cell, max_steps):
    """The cells (row, col) of steepest descent on values from start_cell over the 8 neighbours, to goal_cell or
    to a cell no neighbour improves on, at most max_steps moves; none where start_cell's value is not finite."""
    values = np.ascontiguousarray(values, dtype=np.float64)
    cells = np.empty((max_steps + 1, 2), np.intc)
    n = planner_core().drl_nav_descend(values.shape[0], values.shape[1], values, int(start_cell[0]),
                                       int(start_cell[1]), int(goal_cell[0]), int(goal_cell[1]), int(max_steps),
                                       cells)
    if n < 0:
        raise ValueError("start %s or goal %s outside the %d x %d grid" % ((tuple(start_cell), tuple(goal_cell)) +
                                                                         values.shape))
    return cells[:n]


@dataclass
class PlannerParams:
    max_linear: float = 1.0          # m/s, the policies' range (thesis §3.1)
    max_angular: float = math.pi / 2  # rad/s
    linear_accel: float = 2.5        # m/s^2 of the dynamic window
    angular_accel: float = 6.0       # rad/s^2
    control_period: float = 0.1      # s
    chassis_length: float = 0.455    # m, the P3-DX chassis the simulator drives ...
    chassis_width: float = 0.381
    chassis_behind: float = 0.05     # m its centre lies behind base_link (the axle)
    footprint_margin: float = 0.04   # m added to the circles: map cells are 5 cm, the SLAM pose is ~1 cm off
    lethal_radius: float = 0.36      # m: the global plan does not pass closer
    inflation_radius: float = 1.0    # m: cost decays to zero at this distance
    inflation_weight: float = 3.0    # extra cost per metre at lethal_radius
    plan_resolution: float = 0.1     # m per cell of the Dijkstra grid (the map's cells pooled)
    replan_every: int = 10           # control steps between global plans
    stall_steps: int = 10            # control steps standing still before turning onto the plan
    horizon: float = 2.0             # s a sampled velocity is held
    linear_samples: int = 7
    angular_samples: int = 15
    goal_tolerance: float = 0.2      # m: a trajectory passing this close to the goal is taken at once
    lookahead: float = 0.6           # m ahead of a trajectory's end where its heading is judged
    path_weight: float = 1.0         # cost per m between a trajectory and the global plan
    path_window: float = 3.0         # m of the plan ahead of the robot that count
    clearance_weight: float = 0.5    # cost per unit of inflation cost along the trajectory
    speed_weight: float = 0.3        # cost per m/s below max_linear

    @classmethod
    def from_dict(cls, values, source="planner parameters"):
        known = {f.name: f for f in fields(cls)}
        out = cls()
        for key, value in (values or {}).items():
            if key not in known:
                raise ValueError("%s: unknown parameter '%s' (known: %s)" % (source, key, ", ".join(sorted(known))))
            cast = int if known[key].type in (int, "int") else float
            try:
                value = cast(value)
            except (TypeError, ValueError):
                raise ValueError("%s: %s must be a number, not %r" % (source, key, value)) from None
            if not (value > 0 and math.isfinite(value)):
                raise ValueError("%s: %s must be positive, not %r" % (source, key, value))
            setattr(out, key, value)
        if out.footprint_radius > out.lethal_radius or out.lethal_radius >= out.inflation_radius:
            raise ValueError("%s: need the footprint's circles (%.3f m) <= lethal_radius < inflation_radius"
                             % (source, out.footprint_radius))
        return out

    @property
    def footprint_radius(self):
        """Radius of the two circles that cover the chassis, one on each half of its length."""
        return math.hypot(self.chassis_length / 4, self.chassis_width / 2) + self.footprint_margin

    @property
    def footprint_offsets(self):
        """The circles' centres ahead of base_link (m)."""
        return (-self.chassis_behind + self.chassis_length / 4, -self.chassis_behind - self.chassis_length / 4)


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


class DWA:
    """Samples the velocities reachable within one control period, holds each
    for the horizon, drops those that pass too close to an obstacle, and takes
    the one whose end lies lowest on the potential, facing downhill."""

    def __init__(self, params):
        self.p = params

    def window(self, v0, w0):
        p, dt = self.p, self.p.control_period
        vs = np.linspace(max(0.0, v0 - p.linear_accel * dt), min(p.max_linear, v0 + p.linear_accel * dt),
                         p.linear_samples)
        ws = np.linspace(max(-p.max_angular, w0 - p.angular_accel * dt), min(p.max_angular, w0 + p.angular_accel * dt),
                         p.angular_samples)
        V, W = np.meshgrid(vs, ws)
        return V.ravel(), W.ravel()

    def rollout(self, pose, v, w):
        """Poses (n, k, 3) of each sampled (v, w) held for the horizon, in closed form."""
        p = self.p
        t = p.control_period * np.arange(1, int(round(p.horizon / p.control_period)) + 1)
        x0, y0, th0 = pose
        th = th0 + np.outer(w, t)
        straight = np.abs(w) < 1e-6
        ws = np.where(straight, 1.0, w)[:, None]
        vv = v[:, None]
        x = np.where(straight[:, None], x0 + vv * t * math.cos(th0), x0 + vv / ws * (np.sin(th) - math.sin(th0)))
        y = np.where(straight[:, None], y0 + vv * t * math.sin(th0), y0 - vv / ws * (np.cos(th) - math.cos(th0)))
        return np.stack([x, y, th], axis=-1)

    def choose(self, pose, v0, w0, costmap, potential):
        """(v, w) to command, and whether any sampled trajectory was admissible."""
        p = self.p
        v, w = self.window(v0, w0)
        traj = self.rollout(pose, v, w)
        clearance = costmap.clearance(traj[..., 0], traj[..., 1])
        body = body_clearance(costmap, p, traj[..., 0], traj[..., 1], traj[..., 2])
        here = float(body_clearance(costmap, p, *[np.array([c]) for c in pose])[0])
        # Already closer than the footprint (the map grew a wall next to the robot): moves that
        # do not bring it closer still are allowed, so it can back out of the situation.
        limit = min(p.footprint_radius, here - 1e-3)
        # Admissible (Fox et al.'s DWA): the robot can brake before the first point that comes too
        # close. An arc that would meet the wall only late in the horizon still counts, up to there,
        # so the robot can turn into a door that a whole 2 s arc would overrun.
        blocked = body < limit
        steps = blocked.shape[1]
        first_blocked = np.where(blocked.any(axis=1), blocked.argmax(axis=1), steps)
        free_run = v * p.control_period * first_blocked
        stopping = v ** 2 / (2 * p.linear_accel) + v * p.control_period  # braking, plus a period to react
        ok = (first_blocked == steps) | ((first_blocked > 0) & (free_run >= stopping))
        valid = np.arange(steps)[None, :] < first_blocked[:, None]
        if not ok.any():
            return 0.0, self._turn_downhill(pose, potential), False
        # Each trajectory is judged at its lowest point, so one that passes the goal within the
        # horizon is not taken for one that overshoots it.
        along = potential.estimate(traj[..., 0], traj[..., 1])
        along = np.where(np.isfinite(along) & valid, along, np.inf)
        # The last of the lowest points: where a turn in place ties everywhere, its final heading counts.
        near_lowest = along <= along.min(axis=1, keepdims=True) + 1e-3
        lowest = along.shape[1] - 1 - np.argmax(near_lowest[:, ::-1], axis=1)
        end = traj[np.arange(len(v)), lowest]
        at_end = along[np.arange(len(v)), lowest]
        ahead_x = end[:, 0] + p.lookahead * np.cos(end[:, 2])
        ahead_y = end[:, 1] + p.lookahead * np.sin(end[:, 2])
        at_ahead = potential.estimate(ahead_x, ahead_y)
        at_ahead = np.where(np.isfinite(at_ahead), at_ahead, at_end + 2 * p.lookahead)
        crowding = np.where(valid, costmap.inflation_cost(clearance), 0.0).max(axis=1)
        cost = at_end + at_ahead + p.clearance_weight * crowding \
            + p.speed_weight * (p.max_linear - v)
        # dwa_local_planner's path distance: stay near the next metres of the global plan, which
        # runs down the middle of doors and gaps; the potential alone lets arcs cut in at a jamb.
        path = potential.path(pose)[: int(p.path_window / potential.res)] if potential.reachable_from_robot else ()
        if len(path):
            off_path = np.hypot(end[:, None, 0] - path[None, :, 0], end[:, None, 1] - path[None, :, 1]).min(axis=1)
            cost = cost + p.path_weight * off_path
        # A trajectory that reaches the goal beats every other; the sooner, the better.
        to_goal = np.hypot(traj[..., 0] - potential.goal[0], traj[..., 1] - potential.goal[1])
        reaches = np.where(valid, to_goal, np.inf).min(axis=1) <= p.goal_tolerance
        cost = np.where(reaches, -100.0 + np.argmax(to_goal <= p.goal_tolerance, axis=1), cost)
        cost = np.where(ok & np.isfinite(at_end), cost, np.inf)
        if not np.isfinite(cost).any():
            return 0.0, self._turn_downhill(pose, potential), False
        best = int(np.argmin(cost))
        return float(v[best]), float(w[best]), True

    def _turn_downhill(self, pose, potential):
        """Rotation in place toward the lowest potential around the robot."""
        angles = np.linspace(-math.pi, math.pi, 36, endpoint=False)
        x = pose[0] + 0.5 * np.cos(pose[2] + angles)
        y = pose[1] + 0.5 * np.sin(pose[2] + angles)
        values = potential.estimate(x, y)
        if not np.isfinite(values).any():
            return self.p.max_angular
        turn = angles[int(np.nanargmin(np.where(np.isfinite(values), values, np.nan)))]
        return float(math.copysign(self.p.max_angular, turn)) if abs(turn) > 1e-6 else 0.0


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

    def command(self, pose, v0, w0, occupancy, resolution, origin):
        self.replan_if_due(pose, lambda: (occupancy, resolution, origin))
        if self.recovering:
            w = self._face_the_plan(pose)
            if w is not None:
                return 0.0, w
            self.recovering = False
        p = self.params
        reach = p.max_linear * p.horizon + p.inflation_radius + 0.5
        local = CostMap.around(occupancy, resolution, origin, p, pose, reach)
        v, w, admissible = self.dwa.choose(pose, v0, w0, local, self.potential)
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
        error = math.atan2(math.sin(error), math.cos(error))
        if abs(error) < 0.2:
            return None
        return float(np.clip(2.0 * error, -self.params.max_angular, self.params.max_angular))


def goal_in_map(pose, distance, heading_error):
    """The goal in the map frame, from the pose estimate and the relative goal that the policies see:
    at the start of an episode the goal enters the map frame this way, once."""
    bearing = pose[2] + heading_error
    return pose[0] + distance * math.cos(bearing), pose[1] + distance * math.sin(bearing)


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
        return along, math.atan2(math.sin(heading), math.cos(heading))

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
