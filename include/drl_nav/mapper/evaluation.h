// How good the mapper is, measured without ROS: a scripted drive of the
// simulator core with the mapper fed its scans and wheel odometry, scored
// against ground truth and the world's true geometry.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "drl_nav/mapper/mapper.h"
#include "drl_nav/mapper/octo.h"
#include "drl_nav/sim/simulator.h"

namespace drl_nav {

struct MapScore {
  double precision = 0, recall = 0, f1 = 0;
  std::int64_t predicted = 0, surface = 0;
};

// Occupied cells against the true geometry (`world_T_map` places the map):
// precision is the share of occupied cells within one cell of an obstacle; recall
// the share of the surface the sensor hit (`surface`: map-frame points where beams
// cast from the true poses ended) that has an occupied cell within one cell.
MapScore scoreMap(const Grid& grid, const World& world, const Pose2D& world_T_map,
                  const std::vector<std::array<double, 2>>& surface);

struct DriveReport {
  int steps = 0, collisions = 0, waypoints_reached = 0;
  double path_m = 0;
  double slam_rmse_m = 0, slam_rmse_deg = 0, odom_rmse_m = 0, odom_rmse_deg = 0;
  double update_ms_mean = 0, update_ms_p99 = 0, octomap_insert_ms_mean = 0;
  MapScore map;
  std::vector<std::int64_t> gains;
  std::vector<double> slam_error_m, odom_error_m;  // per step, for plots
};

struct DriveScript {
  Pose2D start;
  std::vector<std::array<double, 2>> waypoints;
  double max_seconds = 90.0;
};

// A loop through both doors of the cluttered world and half of it again, about 60 s.
DriveScript clutteredLoop();

// Drives the script with a pure-pursuit controller on ground truth; `octomap_every`
// > 0 also inserts every n-th full cloud into an OctoMap and times it.
DriveReport scriptedDrive(const World& world, const SimConfig& sim_config, const MapperConfig& mapper_config,
                          const DriveScript& script, int octomap_every = 0);

}  // namespace drl_nav
