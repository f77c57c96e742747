// The global planner's costmap and potential (drl_nav.planner.CostMap and Potential), which the classical
// baseline and the path guide recompute every second of every episode. The Python side calls them through
// ctypes; they are plain C at the boundary so that no binding library is needed.
#pragma once

#ifdef __cplusplus
extern "C" {
#endif

// rows x cols cells, row-major. free_cells: nonzero where the robot may stand. cost: the inflation cost of
// each cell. lengths: the step lengths (m) for the neighbour offsets (0, 1), (1, 0), (1, 1), (1, -1), in that
// order. An edge between free neighbours a and b weighs length * (1 + (cost[a] + cost[b]) / 2), evaluated as
// length * (1.0 + 0.5 * (cost[a] + cost[b])) in doubles, as the numpy code it replaces did. distance receives
// the least summed weight from the goal cell to each cell, +inf where none leads there.
// Returns 0, or -1 for a size or goal outside the grid (distance is then left untouched).
int drl_nav_grid_dijkstra(int rows, int cols, const unsigned char* free_cells, const double* cost,
                          const double* lengths, int goal_row, int goal_col, double* distance);

// The Euclidean distance (in cells) from each cell's centre to the nearest occupied cell's, exact: the square
// root of the least integer sum of squares, as scipy.ndimage.distance_transform_edt gives it. Occupied cells
// get 0. Returns 0, or -1 for an empty grid or one without an occupied cell (distance is then left untouched).
int drl_nav_distance_transform(int rows, int cols, const unsigned char* occupied, double* distance);

#ifdef __cplusplus
}
#endif
