"""The binding of the C++ planner core (src/planner_core, libdrl_nav_planner_core.so) through ctypes: the
distance transform, Dijkstra's search (whole or settled lazily) and steepest descent, on numpy grids."""
import ctypes
import functools
import math

import numpy as np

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
