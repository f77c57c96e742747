// Grid SLAM without ROS: each scan is matched against the map built so far
// (a normal-distributions map of the past returns), seeded by the odometry
// increment, and then integrated into the log-odds grid at the estimated
// pose. The map frame is the odometry frame at the first scan.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "drl_nav/mapper/grid.h"
#include "drl_nav/mapper/ndt.h"
#include "drl_nav/sim/geometry.h"

namespace drl_nav {

struct PlanarScan {
  std::vector<float> ranges;
  double angle_min = 0, angle_increment = 0;
  double range_min = 0, range_max = 0;
};

struct MatcherConfig {
  bool enabled = true;          // false: integrate at the odometry pose (mapping without SLAM)
  NdtConfig ndt;
  double max_correction = 0.3;  // m (and rad): larger corrections are rejected as false matches
  int min_points = 30;          // fewer returns matched to the map: keep the odometry prediction
};

struct MapperConfig {
  GridConfig grid;
  MatcherConfig matcher;
  bool no_return_clears = true;  // +inf (REP 117: nothing within range) frees the beam up to range_max
  double max_odom_jump = 1.0;    // m between two scans: more means the robot was re-placed; a new map starts
  std::vector<std::string> validate() const;
};

struct MapperUpdate {
  Pose2D pose;                 // map -> base_link, estimated
  std::int64_t gain = 0;       // change in known cells of the grid caused by this scan (thesis eq. 14)
  std::int64_t known = 0, occupied = 0, free = 0;
  bool matched = false;        // the matcher's correction was accepted
  bool restarted = false;      // the odometry jumped (a simulator reset): this scan began a new map
  int invalid_readings = 0;    // NaN, -inf, below range_min or beyond range_max: dropped
  int returns = 0;             // readings that hit something
};

class Mapper {
 public:
  explicit Mapper(const MapperConfig& config);

  void reset();
  // One scan with the odometry pose (odom -> base_link) at its time and the
  // sensor's planar pose on the base.
  MapperUpdate update(const PlanarScan& scan, const Pose2D& odom_base, const Pose2D& base_sensor);

  const Grid& grid() const { return grid_; }
  Pose2D pose() const { return pose_; }
  // map -> odom: what the mapper publishes on tf.
  Pose2D mapToOdom() const { return pose_ * last_odom_.inverse(); }
  bool initialized() const { return initialized_; }
  const MapperConfig& config() const { return config_; }

 private:
  Pose2D match(const Pose2D& prediction, bool* accepted) const;

  MapperConfig config_;
  Grid grid_;
  NdtMap ndt_;
  Pose2D pose_, last_odom_;
  bool initialized_ = false;
  // Scratch, reused between scans.
  std::vector<double> px_, py_;                 // returns in the base frame
  std::vector<double> end_x_, end_y_;
  std::vector<double> beam_x_, beam_y_;         // every beam's end in the base frame
  std::vector<char> beam_hit_;
};

}  // namespace drl_nav
