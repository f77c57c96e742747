// Normal-distributions map (Biber & Strasser 2003) for scan matching: every
// cell keeps the mean and covariance of the returns that fell in it, so a
// wall is a thin Gaussian at its true position, free of the half-cell bias of
// matching against occupancy cells.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "drl_nav/sim/geometry.h"

namespace drl_nav {

struct NdtConfig {
  double resolution = 0.25;   // m per cell
  int min_points = 5;         // a cell needs this many returns before it takes part
  double min_stddev = 0.015;  // m, floor of a cell's thinnest axis (sensor noise is 0.01 m)
  int iterations = 12;
  double max_mahalanobis = 9.0;  // squared; farther pairs are outliers
};

class NdtMap {
 public:
  explicit NdtMap(const NdtConfig& config) : config_(config) {}
  void clear() { cells_.clear(); }
  void add(double x, double y);
  // Gauss-Newton (iteratively reweighted) from `initial`: the pose that maps the
  // base-frame points (px, py) onto the distributions. `used` counts matched points.
  Pose2D match(const std::vector<double>& px, const std::vector<double>& py, const Pose2D& initial,
               int* used = nullptr) const;
  std::size_t cellCount() const { return cells_.size(); }

 private:
  struct Cell {
    double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
    int n = 0;
    // Derived on demand: mean and inverse covariance.
    mutable bool dirty = true;
    mutable double mx = 0, my = 0, ixx = 0, ixy = 0, iyy = 0;
  };
  static std::int64_t key(int cx, int cy) { return (static_cast<std::int64_t>(cx) << 32) ^ static_cast<std::uint32_t>(cy); }
  const Cell* ready(int cx, int cy) const;
  class CellTable;  // ready()'s answers, kept for one match (ndt.cpp)

  NdtConfig config_;
  std::unordered_map<std::int64_t, Cell> cells_;
};

}  // namespace drl_nav
