// The planner core's Dijkstra and descent on grids whose distances are known by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "drl_nav/planner/planner_core.h"

namespace {

const double kLengths[4] = {1.0, 1.0, std::sqrt(2.0), std::sqrt(2.0)};

std::vector<double> plan(int rows, int cols, const std::vector<unsigned char>& free_cells,
                         const std::vector<double>& cost, int goal_row, int goal_col) {
  std::vector<double> distance(rows * cols, -1.0);
  EXPECT_EQ(0, drl_nav_grid_dijkstra(rows, cols, free_cells.data(), cost.data(), kLengths, goal_row, goal_col,
                                     distance.data()));
  return distance;
}

TEST(GridDijkstra, OpenGridGivesOctileDistances) {
  const int n = 5;
  std::vector<unsigned char> free_cells(n * n, 1);
  std::vector<double> cost(n * n, 0.0);
  const auto d = plan(n, n, free_cells, cost, 0, 0);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      const int diagonal = std::min(r, c), straight = std::max(r, c) - diagonal;
      EXPECT_NEAR(d[r * n + c], straight + diagonal * std::sqrt(2.0), 1e-12) << r << "," << c;
    }
}

TEST(GridDijkstra, AWallIsWalkedAroundAndAClosedOneCutsOff) {
  // 3 x 5, goal at the left end of the middle row, a wall in column 2 open at the top row.
  const int rows = 3, cols = 5;
  std::vector<unsigned char> free_cells(rows * cols, 1);
  free_cells[1 * cols + 2] = free_cells[2 * cols + 2] = 0;
  std::vector<double> cost(rows * cols, 0.0);
  auto d = plan(rows, cols, free_cells, cost, 1, 0);
  // Up one diagonal, along the top through the gap, down one diagonal: (1,0)->(0,1)->(0,2)->(0,3)->(1,4).
  EXPECT_NEAR(d[1 * cols + 4], 2 * std::sqrt(2.0) + 2.0, 1e-12);
  EXPECT_TRUE(std::isinf(d[1 * cols + 2]));  // occupied cells are never reached
  free_cells[0 * cols + 2] = 0;
  d = plan(rows, cols, free_cells, cost, 1, 0);
  EXPECT_TRUE(std::isinf(d[1 * cols + 4]));
  EXPECT_NEAR(d[0 * cols + 1], std::sqrt(2.0), 1e-12);
}

TEST(GridDijkstra, CostWeighsEachStepByTheMeanOfItsTwoCells) {
  // One row: goal at 0, cell 1 costs 2, so step 0-1 weighs 1 * (1 + 1) and step 1-2 weighs 1 * (1 + 1).
  std::vector<unsigned char> free_cells(3, 1);
  std::vector<double> cost = {0.0, 2.0, 0.0};
  const auto d = plan(1, 3, free_cells, cost, 0, 0);
  EXPECT_DOUBLE_EQ(d[0], 0.0);
  EXPECT_DOUBLE_EQ(d[1], 2.0);
  EXPECT_DOUBLE_EQ(d[2], 4.0);
}

TEST(GridDijkstra, AGoalOnAnOccupiedCellReachesNothingAndABadGoalIsRefused) {
  std::vector<unsigned char> free_cells(4, 1);
  free_cells[0] = 0;
  std::vector<double> cost(4, 0.0);
  const auto d = plan(2, 2, free_cells, cost, 0, 0);
  EXPECT_DOUBLE_EQ(d[0], 0.0);
  EXPECT_TRUE(std::isinf(d[1]) && std::isinf(d[2]) && std::isinf(d[3]));
  std::vector<double> untouched(4, -1.0);
  EXPECT_EQ(-1, drl_nav_grid_dijkstra(2, 2, free_cells.data(), cost.data(), kLengths, 2, 0, untouched.data()));
  EXPECT_EQ(-1, drl_nav_grid_dijkstra(0, 2, free_cells.data(), cost.data(), kLengths, 0, 0, untouched.data()));
  EXPECT_DOUBLE_EQ(untouched[0], -1.0);
}

TEST(LazyDijkstra, SettlesUpToTheAskedCellWithTheFullSearchsValues) {
  // One row of 6 open cells, goal at 0: distances 0..5. Settling cell 2 leaves cells 4 and 5 unsettled.
  const int cols = 6;
  std::vector<unsigned char> free_cells(cols, 1);
  std::vector<double> cost(cols, 0.0), d(cols, -1.0);
  drl_nav_dijkstra* search =
      drl_nav_dijkstra_new(1, cols, free_cells.data(), cost.data(), kLengths, 0, 0, d.data());
  ASSERT_NE(nullptr, search);
  EXPECT_TRUE(std::isinf(d[3]));
  ASSERT_EQ(0, drl_nav_dijkstra_settle(search, 0, 2));
  for (int c = 0; c <= 2; ++c) EXPECT_DOUBLE_EQ(d[c], c);
  EXPECT_DOUBLE_EQ(d[3], 3.0);  // pushed by cell 2: an upper bound, here already the distance
  EXPECT_TRUE(std::isinf(d[5]));
  ASSERT_EQ(0, drl_nav_dijkstra_settle(search, 0, 5));
  const auto full = plan(1, cols, free_cells, cost, 0, 0);
  for (int c = 0; c < cols; ++c) EXPECT_EQ(d[c], full[c]);
  EXPECT_EQ(-1, drl_nav_dijkstra_settle(search, 1, 0));
  drl_nav_dijkstra_delete(search);
  EXPECT_EQ(nullptr, drl_nav_dijkstra_new(1, cols, free_cells.data(), cost.data(), kLengths, 0, cols, d.data()));
}

TEST(Descend, FollowsTheSteepestNeighbourToTheGoalAndStopsWhereNoneImproves) {
  // Distances from the goal at (0, 0) on an open 3 x 3 grid; the descent from (2, 2) goes diagonally.
  const int n = 3;
  std::vector<unsigned char> free_cells(n * n, 1);
  std::vector<double> cost(n * n, 0.0);
  auto d = plan(n, n, free_cells, cost, 0, 0);
  std::vector<int> cells(2 * 10, -1);
  ASSERT_EQ(3, drl_nav_descend(n, n, d.data(), 2, 2, 0, 0, 9, cells.data()));
  const int expected[6] = {2, 2, 1, 1, 0, 0};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(expected[i], cells[i]);
  EXPECT_EQ(2, drl_nav_descend(n, n, d.data(), 2, 2, 0, 0, 1, cells.data()));  // max_steps moves at most
  d[1 * n + 1] = d[2 * n + 2] = d[1 * n + 2] = d[2 * n + 1] = 5.0;          // a plateau: no neighbour improves
  EXPECT_EQ(1, drl_nav_descend(n, n, d.data(), 2, 2, 0, 0, 9, cells.data()));
  d[2 * n + 2] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(0, drl_nav_descend(n, n, d.data(), 2, 2, 0, 0, 9, cells.data()));
  EXPECT_EQ(-1, drl_nav_descend(n, n, d.data(), 3, 0, 0, 0, 9, cells.data()));
}

}  // namespace

namespace {

TEST(DistanceTransform, GivesTheEuclideanDistanceToTheNearestOccupiedCell) {
  // 4 x 6, occupied at (0, 0) and (3, 5).
  const int rows = 4, cols = 6;
  std::vector<unsigned char> occupied(rows * cols, 0);
  occupied[0] = occupied[3 * cols + 5] = 1;
  std::vector<double> d(rows * cols, -1.0);
  ASSERT_EQ(0, drl_nav_distance_transform(rows, cols, occupied.data(), d.data()));
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const double expected = std::min(std::hypot(r, c), std::hypot(r - 3, c - 5));
      EXPECT_DOUBLE_EQ(d[r * cols + c], expected) << r << "," << c;
    }
}

TEST(DistanceTransform, AGridWithoutAnOccupiedCellIsRefused) {
  std::vector<unsigned char> occupied(6, 0);
  std::vector<double> d(6, -1.0);
  EXPECT_EQ(-1, drl_nav_distance_transform(2, 3, occupied.data(), d.data()));
  EXPECT_EQ(-1, drl_nav_distance_transform(0, 3, occupied.data(), d.data()));
  EXPECT_DOUBLE_EQ(d[0], -1.0);
}

}  // namespace
