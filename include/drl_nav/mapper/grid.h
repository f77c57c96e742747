// Log-odds occupancy grid that grows as the robot leaves its bounds, and
// keeps running counts of its known (occupied + free) cells: the SLAM
// information gain of thesis eq. 14 is the change of that count.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace drl_nav {

struct GridConfig {
  double resolution = 0.05;   // m per cell
  double initial_size = 20.0; // m, square, centred on the map origin
  double grow_margin = 5.0;   // m added beyond a point that falls outside
  float hit = 0.85f;          // log-odds added by a return (p = 0.7)
  float miss = -0.4f;         // log-odds added along a beam (p = 0.4)
  float clamp_min = -2.0f;    // clamping keeps cells able to change their mind
  float clamp_max = 3.5f;
  double hit_guard = 0.05;     // m before a return where the beam frees nothing: range noise
                              // would otherwise erode the surface it hit
  float occupied_above = 0.2f;  // log-odds over this: occupied (100)
  float free_below = -0.2f;     // under this: free (0); between: unknown (-1)
  std::vector<std::string> validate() const;
};

class Grid {
 public:
  explicit Grid(const GridConfig& config);

  void clear();
  // Makes sure world point (x, y) is inside, growing the grid if needed;
  // the new cells are unknown, so the known count does not change.
  void include(double x, double y);
  // One scan from sensor position (x0, y0): each beam frees the cells it
  // crosses and marks its end cell occupied when hit[i], else free too (a
  // max-range beam). Each cell changes at most once per scan, and a cell hit
  // by one beam is not freed by a neighbour grazing it.
  void integrate(double x0, double y0, const std::vector<double>& end_x, const std::vector<double>& end_y,
                 const std::vector<char>& hit);

  bool inside(int cx, int cy) const { return cx >= 0 && cy >= 0 && cx < width_ && cy < height_; }
  int cellX(double x) const;
  int cellY(double y) const;
  float logOdds(int cx, int cy) const { return cells_[static_cast<std::size_t>(cy) * width_ + cx]; }
  // -1 unknown, 0 free, 100 occupied (nav_msgs/OccupancyGrid convention).
  std::int8_t value(int cx, int cy) const;

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return config_.resolution; }
  double originX() const { return origin_x_; }  // world position of cell (0, 0)'s corner
  double originY() const { return origin_y_; }
  std::int64_t occupiedCount() const { return occupied_; }
  std::int64_t freeCount() const { return free_; }
  std::int64_t knownCount() const { return occupied_ + free_; }
  const GridConfig& config() const { return config_; }

 private:
  void update(std::size_t index, float delta);
  void grow(int min_cx, int min_cy, int max_cx, int max_cy);
  int classify(float l) const { return l > config_.occupied_above ? 1 : (l < config_.free_below ? -1 : 0); }

  GridConfig config_;
  std::vector<float> cells_;
  std::vector<std::uint32_t> touched_;  // last scan that updated each cell
  std::uint32_t scan_id_ = 0;
  int width_ = 0, height_ = 0;
  double origin_x_ = 0, origin_y_ = 0;
  std::int64_t occupied_ = 0, free_ = 0;
};

}  // namespace drl_nav
