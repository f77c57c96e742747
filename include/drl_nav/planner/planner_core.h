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

// The same search, settled only as far as it is asked: the path guide needs the cells from the robot down to
// the goal (a third of the grid, on average, in the validation world's episodes), where the classical
// baseline's controller reads the whole neighbourhood of the robot. drl_nav_dijkstra_new copies free_cells and
// cost, fills distance (rows x cols, the caller's, which must outlive the search) with +inf and the goal's 0,
// and returns NULL for a size or goal outside the grid. drl_nav_dijkstra_settle(search, row, col) goes on until
// that cell's distance is final, and so is that of every cell no farther from the goal; its distance is then
// drl_nav_grid_dijkstra's, to the bit (+inf where unreachable, after the whole reachable part is settled).
// Every farther cell holds +inf or an upper bound of its distance, and so more than the asked cell.
// Returns 0, or -1 for a cell outside the grid.
typedef struct drl_nav_dijkstra drl_nav_dijkstra;
drl_nav_dijkstra* drl_nav_dijkstra_new(int rows, int cols, const unsigned char* free_cells, const double* cost,
                                       const double* lengths, int goal_row, int goal_col, double* distance);
int drl_nav_dijkstra_settle(drl_nav_dijkstra* search, int row, int col);
void drl_nav_dijkstra_delete(drl_nav_dijkstra* search);

// Steepest descent on distance from (row, col) over the 8 neighbours (the first least value of the 3 x 3
// window in row-major order) until the goal cell, a cell no neighbour improves on, or max_steps moves: the
// cells visited, start first, as (row, col) pairs into cells (room for max_steps + 1 pairs). Returns their
// number: 0 where the start's distance is not finite, -1 for a start or goal outside the grid.
int drl_nav_descend(int rows, int cols, const double* distance, int row, int col, int goal_row, int goal_col,
                    int max_steps, int* cells);

// The Euclidean distance (in cells) from each cell's centre to the nearest occupied cell's, exact: the square
// root of the least integer sum of squares, as scipy.ndimage.distance_transform_edt gives it. Occupied cells
// get 0. Returns 0, or -1 for an empty grid or one without an occupied cell (distance is then left untouched).
int drl_nav_distance_transform(int rows, int cols, const unsigned char* occupied, double* distance);

#ifdef __cplusplus
}
#endif
