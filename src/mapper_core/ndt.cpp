#include "drl_nav/mapper/ndt.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace drl_nav {

void NdtMap::add(double x, double y) {
  const int cx = static_cast<int>(std::floor(x / config_.resolution));
  const int cy = static_cast<int>(std::floor(y / config_.resolution));
  Cell& c = cells_[key(cx, cy)];
  c.sx += x, c.sy += y, c.sxx += x * x, c.sxy += x * y, c.syy += y * y;
  ++c.n;
  c.dirty = true;
}

const NdtMap::Cell* NdtMap::ready(int cx, int cy) const {
  const auto it = cells_.find(key(cx, cy));
  if (it == cells_.end() || it->second.n < config_.min_points) return nullptr;
  const Cell& c = it->second;
  if (c.dirty) {
    const double n = c.n;
    c.mx = c.sx / n, c.my = c.sy / n;
    double a = c.sxx / n - c.mx * c.mx, b = c.sxy / n - c.mx * c.my, d = c.syy / n - c.my * c.my;
    // Floor the eigenvalues: a wall is thin, but not thinner than the sensor's noise.
    const double tr = 0.5 * (a + d), disc = std::sqrt(std::max(0.0, 0.25 * (a - d) * (a - d) + b * b));
    const double l1 = tr + disc, l2 = tr - disc, floor = config_.min_stddev * config_.min_stddev;
    const double e1 = std::max(l1, floor), e2 = std::max(l2, floor);
    // Eigenvector of l1: (b, l1 - a), or an axis when b is zero.
    double vx = b, vy = l1 - a;
    if (std::abs(vx) + std::abs(vy) < 1e-15) vx = a >= d ? 1 : 0, vy = a >= d ? 0 : 1;
    const double norm = std::hypot(vx, vy);
    vx /= norm, vy /= norm;
    // Inverse covariance = V diag(1/e1, 1/e2) V^T.
    c.ixx = vx * vx / e1 + vy * vy / e2;
    c.ixy = vx * vy / e1 - vx * vy / e2;
    c.iyy = vy * vy / e1 + vx * vx / e2;
    c.dirty = false;
  }
  return &c;
}

// The map does not change during a match, and the iterations and 3 x 3 neighbourhoods ask for the same few
// hundred cells again and again: each is looked up in the hash map once, into a table over the cells around
// the scan at the initial pose. A cell outside it (the pose moved far) is looked up each time, as before.
class NdtMap::CellTable {
 public:
  // An empty box (x1 < x0) makes every lookup a plain one.
  CellTable(const NdtMap& map, int x0, int y0, int x1, int y1)
      : map_(map), x0_(x0), y0_(y0), w_(std::max(x1 - x0 + 1, 0)), h_(std::max(y1 - y0 + 1, 0)),
        cells_(static_cast<std::size_t>(w_) * h_, nullptr), known_(cells_.size(), 0) {}
  const Cell* get(int cx, int cy) {
    const int ix = cx - x0_, iy = cy - y0_;
    if (ix < 0 || iy < 0 || ix >= w_ || iy >= h_) return map_.ready(cx, cy);
    const std::size_t i = static_cast<std::size_t>(iy) * w_ + ix;
    if (!known_[i]) cells_[i] = map_.ready(cx, cy), known_[i] = 1;
    return cells_[i];
  }

 private:
  const NdtMap& map_;
  int x0_, y0_, w_, h_;
  std::vector<const Cell*> cells_;
  std::vector<unsigned char> known_;
};

Pose2D NdtMap::match(const std::vector<double>& px, const std::vector<double>& py, const Pose2D& initial,
                     int* used) const {
  Pose2D est = initial;
  int matched = 0;
  // The table spans the scan at the initial pose, its neighbourhoods, and a metre of correction.
  const int margin = 2 + static_cast<int>(std::ceil(1.0 / config_.resolution));
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;
  {
    const double c = std::cos(est.yaw), s = std::sin(est.yaw);
    for (std::size_t i = 0; i < px.size(); ++i) {
      const double wx = est.x + c * px[i] - s * py[i], wy = est.y + s * px[i] + c * py[i];
      if (!std::isfinite(wx) || !std::isfinite(wy)) continue;
      const int cx = static_cast<int>(std::floor(wx / config_.resolution));
      const int cy = static_cast<int>(std::floor(wy / config_.resolution));
      if (x1 < x0) x0 = x1 = cx, y0 = y1 = cy;
      x0 = std::min(x0, cx), x1 = std::max(x1, cx), y0 = std::min(y0, cy), y1 = std::max(y1, cy);
    }
  }
  // Returns scattered over a huge area (a table not worth its memory) keep the plain lookups.
  const bool tabled = x1 >= x0 && (static_cast<double>(x1 - x0 + 2 * margin) * (y1 - y0 + 2 * margin) < 1e5);
  CellTable table = tabled ? CellTable(*this, x0 - margin, y0 - margin, x1 + margin, y1 + margin)
                           : CellTable(*this, 0, 0, -1, -1);
  for (int it = 0; it < config_.iterations; ++it) {
    const double c = std::cos(est.yaw), s = std::sin(est.yaw);
    double H[6] = {0, 0, 0, 0, 0, 0}, g[3] = {0, 0, 0};
    matched = 0;
    for (std::size_t i = 0; i < px.size(); ++i) {
      const double wx = est.x + c * px[i] - s * py[i], wy = est.y + s * px[i] + c * py[i];
      // d(world point)/d(yaw)
      const double jx = -s * px[i] - c * py[i], jy = c * px[i] - s * py[i];
      const int cx = static_cast<int>(std::floor(wx / config_.resolution));
      const int cy = static_cast<int>(std::floor(wy / config_.resolution));
      bool any = false;
      // The cell of the point and its neighbours: smooths the score across cell borders.
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const Cell* cell = table.get(cx + dx, cy + dy);
          if (!cell) continue;
          const double qx = wx - cell->mx, qy = wy - cell->my;
          const double m = qx * (cell->ixx * qx + cell->ixy * qy) + qy * (cell->ixy * qx + cell->iyy * qy);
          if (m > config_.max_mahalanobis) continue;
          const double w = std::exp(-0.5 * m);
          any = true;
          // Rows of J: [1 0 jx; 0 1 jy]; A = C^-1.
          const double Ax0 = cell->ixx, Ax1 = cell->ixy, Ay1 = cell->iyy;
          const double Aj0 = Ax0 * jx + Ax1 * jy, Aj1 = Ax1 * jx + Ay1 * jy;
          H[0] += w * Ax0, H[1] += w * Ax1, H[2] += w * Aj0;
          H[3] += w * Ay1, H[4] += w * Aj1, H[5] += w * (jx * Aj0 + jy * Aj1);
          const double Aq0 = Ax0 * qx + Ax1 * qy, Aq1 = Ax1 * qx + Ay1 * qy;
          g[0] += w * Aq0, g[1] += w * Aq1, g[2] += w * (jx * Aq0 + jy * Aq1);
        }
      matched += any;
    }
    const double a = H[0], b = H[1], cc = H[2], d = H[3], e = H[4], f = H[5];
    const double det = a * (d * f - e * e) - b * (b * f - e * cc) + cc * (b * e - d * cc);
    if (!(std::abs(det) > 1e-12)) break;
    const double i0 = (d * f - e * e) / det, i1 = (cc * e - b * f) / det, i2 = (b * e - cc * d) / det;
    const double i3 = (a * f - cc * cc) / det, i4 = (b * cc - a * e) / det, i5 = (a * d - b * b) / det;
    const double sx = -(i0 * g[0] + i1 * g[1] + i2 * g[2]);
    const double sy = -(i1 * g[0] + i3 * g[1] + i4 * g[2]);
    const double syaw = -(i2 * g[0] + i4 * g[1] + i5 * g[2]);
    est.x += sx, est.y += sy, est.yaw = wrapAngle(est.yaw + syaw);
    if (std::abs(sx) + std::abs(sy) < 1e-5 && std::abs(syaw) < 1e-5) break;
  }
  if (used) *used = matched;
  return est;
}

}  // namespace drl_nav
