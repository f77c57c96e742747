#include "drl_nav/mapper/grid.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace drl_nav {
std::vector<std::string> GridConfig::validate() const {
  std::vector<std::string> e;
  if (!(resolution > 0.001 && resolution <= 1.0)) e.push_back("resolution must be in (0.001, 1] m");
  if (!(initial_size > 0 && initial_size <= 1000)) e.push_back("initial_size must be in (0, 1000] m");
  if (!(grow_margin >= 0 && grow_margin <= 1000)) e.push_back("grow_margin must be in [0, 1000] m");
  if (!(hit > 0)) e.push_back("log_odds/hit must be > 0");
  if (!(miss < 0)) e.push_back("log_odds/miss must be < 0");
  if (!(clamp_min < free_below && free_below <= 0 && 0 <= occupied_above && occupied_above < clamp_max))
    e.push_back("log-odds must satisfy clamp_min < free_below <= 0 <= occupied_above < clamp_max");
  if (!(clamp_min >= -8 && clamp_max <= 8)) e.push_back("log-odds clamps must lie within [-8, 8]");
  return e;
}

Grid::Grid(const GridConfig& config) : config_(config) { clear(); }

void Grid::clear() {
  const int n = static_cast<int>(std::ceil(config_.initial_size / config_.resolution));
  width_ = height_ = n;
  origin_x_ = origin_y_ = -0.5 * n * config_.resolution;
  cells_.assign(static_cast<std::size_t>(n) * n, 0.0f);
  touched_.assign(cells_.size(), 0);
  scan_id_ = 0;
  occupied_ = free_ = 0;
}

int Grid::cellX(double x) const { return static_cast<int>(std::floor((x - origin_x_) / config_.resolution)); }
int Grid::cellY(double y) const { return static_cast<int>(std::floor((y - origin_y_) / config_.resolution)); }

void Grid::grow(int min_cx, int min_cy, int max_cx, int max_cy) {
  const int margin = static_cast<int>(std::ceil(config_.grow_margin / config_.resolution));
  const int add_left = min_cx < 0 ? -min_cx + margin : 0;
  const int add_bottom = min_cy < 0 ? -min_cy + margin : 0;
  const int add_right = max_cx >= width_ ? max_cx - width_ + 1 + margin : 0;
  const int add_top = max_cy >= height_ ? max_cy - height_ + 1 + margin : 0;
  const int w = width_ + add_left + add_right, h = height_ + add_bottom + add_top;
  std::vector<float> cells(static_cast<std::size_t>(w) * h, 0.0f);
  std::vector<std::uint32_t> touched(cells.size(), 0);
  for (int y = 0; y < height_; ++y) {
    const std::size_t from = static_cast<std::size_t>(y) * width_;
    const std::size_t to = static_cast<std::size_t>(y + add_bottom) * w + add_left;
    std::copy(cells_.begin() + from, cells_.begin() + from + width_, cells.begin() + to);
    std::copy(touched_.begin() + from, touched_.begin() + from + width_, touched.begin() + to);
  }
  cells_.swap(cells);
  touched_.swap(touched);
  width_ = w, height_ = h;
  origin_x_ -= add_left * config_.resolution;
  origin_y_ -= add_bottom * config_.resolution;
}

void Grid::include(double x, double y) {
  const int cx = cellX(x), cy = cellY(y);
  if (!inside(cx, cy)) grow(cx, cy, cx, cy);
}

std::int8_t Grid::value(int cx, int cy) const {
  switch (classify(logOdds(cx, cy))) {
    case 1: return 100;
    case -1: return 0;
    default: return -1;
  }
}

void Grid::update(std::size_t i, float delta) {
  const int before = classify(cells_[i]);
  cells_[i] = std::clamp(cells_[i] + delta, config_.clamp_min, config_.clamp_max);
  const int after = classify(cells_[i]);
  if (before == after) return;
  occupied_ += (after == 1) - (before == 1);
  free_ += (after == -1) - (before == -1);
}

void Grid::integrate(double x0, double y0, const std::vector<double>& end_x, const std::vector<double>& end_y,
                     const std::vector<char>& hit) {
  // Grow once for the whole scan, then work in cell coordinates.
  int min_cx = cellX(x0), max_cx = min_cx, min_cy = cellY(y0), max_cy = min_cy;
  for (std::size_t i = 0; i < end_x.size(); ++i) {
    min_cx = std::min(min_cx, cellX(end_x[i])), max_cx = std::max(max_cx, cellX(end_x[i]));
    min_cy = std::min(min_cy, cellY(end_y[i])), max_cy = std::max(max_cy, cellY(end_y[i]));
  }
  if (!inside(min_cx, min_cy) || !inside(max_cx, max_cy)) grow(min_cx, min_cy, max_cx, max_cy);
  if (++scan_id_ == 0) {  // wrapped after 4 billion scans: restart the marks
    std::fill(touched_.begin(), touched_.end(), 0);
    scan_id_ = 1;
  }
  for (std::size_t i = 0; i < end_x.size(); ++i) {
    if (!hit[i]) continue;
    const std::size_t k = static_cast<std::size_t>(cellY(end_y[i])) * width_ + cellX(end_x[i]);
    if (touched_[k] == scan_id_) continue;
    touched_[k] = scan_id_;
    update(k, config_.hit);
  }
  const int sx = cellX(x0), sy = cellY(y0);
  for (std::size_t i = 0; i < end_x.size(); ++i) {
    // Bresenham from the sensor cell to the end cell; a hit beam stops hit_guard short of its end.
    int x = sx, y = sy;
    double fx = end_x[i], fy = end_y[i];
    if (hit[i] && config_.hit_guard > 0) {
      const double len = std::hypot(fx - x0, fy - y0);
      const double keep = len > config_.hit_guard ? (len - config_.hit_guard) / len : 0.0;
      fx = x0 + (fx - x0) * keep, fy = y0 + (fy - y0) * keep;
    }
    const int ex = cellX(fx), ey = cellY(fy);
    const int dx = std::abs(ex - x), dy = -std::abs(ey - y);
    const int stepx = x < ex ? 1 : -1, stepy = y < ey ? 1 : -1;
    int err = dx + dy;
    while (true) {
      const bool at_end = x == ex && y == ey;
      if (at_end && hit[i] && config_.hit_guard <= 0) break;
      const std::size_t k = static_cast<std::size_t>(y) * width_ + x;
      if (touched_[k] != scan_id_) {
        touched_[k] = scan_id_;
        update(k, config_.miss);
      }
      if (at_end) break;
      const int e2 = 2 * err;
      if (e2 >= dy) err += dy, x += stepx;
      if (e2 <= dx) err += dx, y += stepy;
    }
  }
}

}  // namespace drl_nav
