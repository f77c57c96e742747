#include "drl_nav/planner/planner_core.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <memory>
#include <queue>
#include <utility>
#include <vector>

// A final distance is the least of dist[u] + w(u, v) over the neighbours u: the same doubles whatever order
// equal keys leave the heap in, so the result matches scipy's Dijkstra to the bit, and a search stopped early
// holds those same doubles wherever it has settled.
struct drl_nav_dijkstra {
  using Entry = std::pair<double, std::size_t>;
  int rows = 0, cols = 0;
  std::vector<unsigned char> free_cells, done;
  std::vector<double> cost;
  double step[8] = {};
  double* distance = nullptr;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;

  // Settles cells in order of distance until stop() holds before the next one, or none is left.
  template <typename Stop>
  void run(Stop stop) {
    // All eight neighbours: each offset of the header's four, and its opposite with the same length.
    static const int dr[8] = {0, 1, 1, 1, 0, -1, -1, -1};
    static const int dc[8] = {1, 0, 1, -1, -1, 0, -1, 1};
    while (!open.empty() && !stop(open.top().first)) {
      const auto [d, u] = open.top();
      open.pop();
      if (done[u]) continue;
      done[u] = 1;
      if (!free_cells[u]) continue;  // a goal on an occupied cell reaches nothing
      const int r = static_cast<int>(u / cols), c = static_cast<int>(u % cols);
      for (int k = 0; k < 8; ++k) {
        const int nr = r + dr[k], nc = c + dc[k];
        if (nr < 0 || nr >= rows || nc < 0 || nc >= cols) continue;
        const std::size_t v = static_cast<std::size_t>(nr) * cols + nc;
        if (done[v] || !free_cells[v]) continue;
        const double weight = step[k] * (1.0 + 0.5 * (cost[u] + cost[v]));
        const double candidate = d + weight;
        if (candidate < distance[v]) {
          distance[v] = candidate;
          open.emplace(candidate, v);
        }
      }
    }
  }
};

drl_nav_dijkstra* drl_nav_dijkstra_new(int rows, int cols, const unsigned char* free_cells, const double* cost,
                                       const double* lengths, int goal_row, int goal_col, double* distance) {
  if (rows <= 0 || cols <= 0 || goal_row < 0 || goal_row >= rows || goal_col < 0 || goal_col >= cols) return nullptr;
  const std::size_t n = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols);
  auto* search = new drl_nav_dijkstra;
  search->rows = rows;
  search->cols = cols;
  search->free_cells.assign(free_cells, free_cells + n);
  search->cost.assign(cost, cost + n);
  search->done.assign(n, 0);
  for (int k = 0; k < 8; ++k) search->step[k] = lengths[k % 4];
  search->distance = distance;
  std::fill(distance, distance + n, std::numeric_limits<double>::infinity());
  const std::size_t goal = static_cast<std::size_t>(goal_row) * cols + goal_col;
  distance[goal] = 0.0;
  search->open.emplace(0.0, goal);
  return search;
}

int drl_nav_dijkstra_settle(drl_nav_dijkstra* search, int row, int col) {
  if (row < 0 || row >= search->rows || col < 0 || col >= search->cols) return -1;
  const std::size_t target = static_cast<std::size_t>(row) * search->cols + col;
  // Keys leave the heap in order: once the target is settled, every cell whose final distance is no larger has
  // left it, or waits in it with that distance as its key, which settling would not change.
  search->run([&](double next) { return search->done[target] && next > search->distance[target]; });
  return 0;
}

void drl_nav_dijkstra_delete(drl_nav_dijkstra* search) { delete search; }

int drl_nav_grid_dijkstra(int rows, int cols, const unsigned char* free_cells, const double* cost,
                          const double* lengths, int goal_row, int goal_col, double* distance) {
  std::unique_ptr<drl_nav_dijkstra> search(
      drl_nav_dijkstra_new(rows, cols, free_cells, cost, lengths, goal_row, goal_col, distance));
  if (!search) return -1;
  search->run([](double) { return false; });
  return 0;
}

int drl_nav_descend(int rows, int cols, const double* distance, int row, int col, int goal_row, int goal_col,
                    int max_steps, int* cells) {
  if (row < 0 || row >= rows || col < 0 || col >= cols || goal_row < 0 || goal_row >= rows || goal_col < 0 ||
      goal_col >= cols)
    return -1;
  const auto at = [&](int r, int c) { return distance[static_cast<std::size_t>(r) * cols + c]; };
  if (!std::isfinite(at(row, col))) return 0;
  int count = 0;
  cells[2 * count] = row;
  cells[2 * count + 1] = col;
  ++count;
  for (int moves = 0; moves < max_steps && !(row == goal_row && col == goal_col); ++moves) {
    int best_r = -1, best_c = -1;
    double best = std::numeric_limits<double>::infinity();
    for (int r = std::max(row - 1, 0); r < std::min(row + 2, rows); ++r)
      for (int c = std::max(col - 1, 0); c < std::min(col + 2, cols); ++c)
        if (best_r < 0 || at(r, c) < best) best = at(r, c), best_r = r, best_c = c;
    if (best >= at(row, col)) break;
    row = best_r;
    col = best_c;
    cells[2 * count] = row;
    cells[2 * count + 1] = col;
    ++count;
  }
  return count;
}

namespace {

// Felzenszwalb and Huttenlocher's squared distance transform of one line: d[q] = min_p (q - p)^2 + f[p].
// Every value is an integer below 2^53, so the lower envelope is exact: a crossing s = a / b that is not an
// integer lies at least 1 / |b| from one, far beyond the division's rounding.
void squaredDistance1d(const double* f, int n, double* d, std::vector<int>& v, std::vector<double>& z) {
  const double inf = std::numeric_limits<double>::infinity();
  int k = 0;
  v[0] = 0;
  z[0] = -inf;
  z[1] = inf;
  // Every s is finite (so is f), so the loop stops at k = 0 at the latest, where z[0] = -inf.
  const auto crossing = [&](int q, int p) {
    return ((f[q] + static_cast<double>(q) * q) - (f[p] + static_cast<double>(p) * p)) /
           (2.0 * (q - p));
  };
  for (int q = 1; q < n; ++q) {
    double s = crossing(q, v[k]);
    while (s <= z[k]) s = crossing(q, v[--k]);
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = inf;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double offset = q - v[k];
    d[q] = offset * offset + f[v[k]];
  }
}

}  // namespace

int drl_nav_distance_transform(int rows, int cols, const unsigned char* occupied, double* distance) {
  if (rows <= 0 || cols <= 0) return -1;
  const std::size_t n = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols);
  bool any = false;
  for (std::size_t i = 0; i < n && !any; ++i) any = occupied[i] != 0;
  if (!any) return -1;
  // Larger than any squared distance on the grid and still exact in doubles.
  const double far = static_cast<double>(rows + cols) * (rows + cols);
  // Along the columns the input is binary, so each cell's squared distance there is that of the nearest
  // occupied cell above or below it: two sweeps over whole rows, in memory order.
  std::vector<int> above(n), below(n);
  const int none = rows + cols;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * cols + c;
      above[i] = occupied[i] ? 0 : (r > 0 && above[i - cols] < none ? above[i - cols] + 1 : none);
    }
  for (int r = rows - 1; r >= 0; --r)
    for (int c = 0; c < cols; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * cols + c;
      below[i] = occupied[i] ? 0 : (r + 1 < rows && below[i + cols] < none ? below[i + cols] + 1 : none);
    }
  std::vector<double> columns(n);
  for (std::size_t i = 0; i < n; ++i) {
    const int nearest = std::min(above[i], below[i]);
    columns[i] = nearest < none ? static_cast<double>(nearest) * nearest : far;
  }
  std::vector<int> v(cols);
  std::vector<double> z(cols + 1);
  for (int r = 0; r < rows; ++r) {
    squaredDistance1d(columns.data() + static_cast<std::size_t>(r) * cols, cols,
                      distance + static_cast<std::size_t>(r) * cols, v, z);
  }
  for (std::size_t i = 0; i < n; ++i) distance[i] = std::sqrt(distance[i]);
  return 0;
}
