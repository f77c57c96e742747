#include "drl_nav/mapper/evaluation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>

namespace drl_nav {

DriveScript clutteredLoop() {
  // Checked against the world's geometry: every leg keeps >= 0.5 m from obstacles
  // (tools/make_worlds.py, cluttered): east, north through the west door, east
  // along the partition, south through the east door, back west, and north
  // again to close the loop over mapped ground.
  DriveScript s;
  s.start = {-7.0, 1.7, 0.0};
  s.waypoints = {{-5.0, 1.7}, {-5.0, 3.15}, {4.0, 3.15}, {4.0, 1.7}, {-5.0, 1.7}, {-5.0, 3.15}, {-1.0, 3.15}};
  return s;
}

MapScore scoreMap(const Grid& grid, const World& world, const Pose2D& world_T_map,
                  const std::vector<std::array<double, 2>>& surface) {
  MapScore score;
  const double res = grid.resolution();
  auto occupiedNear = [&](int x, int y) {
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (grid.inside(x + dx, y + dy) && grid.value(x + dx, y + dy) == 100) return true;
    return false;
  };
  std::int64_t true_positive = 0;
  for (int y = 0; y < grid.height(); ++y)
    for (int x = 0; x < grid.width(); ++x) {
      if (grid.value(x, y) != 100) continue;
      ++score.predicted;
      const Pose2D c = world_T_map * Pose2D{grid.originX() + (x + 0.5) * res, grid.originY() + (y + 0.5) * res, 0};
      if (world.clearance(c.x, c.y) <= res) ++true_positive;  // within one cell of the geometry
    }
  std::set<std::pair<int, int>> cells;
  for (const auto& p : surface) cells.insert({grid.cellX(p[0]), grid.cellY(p[1])});
  std::int64_t found = 0;
  for (const auto& [x, y] : cells) found += occupiedNear(x, y);
  score.surface = static_cast<std::int64_t>(cells.size());
  score.precision = score.predicted ? double(true_positive) / score.predicted : 0.0;
  score.recall = score.surface ? double(found) / score.surface : 0.0;
  const double sum = score.precision + score.recall;
  score.f1 = sum > 0 ? 2 * score.precision * score.recall / sum : 0.0;
  return score;
}

DriveReport scriptedDrive(const World& world, const SimConfig& sim_config, const MapperConfig& mapper_config,
                          const DriveScript& script, int octomap_every) {
  using Clock = std::chrono::steady_clock;
  Simulator sim(world, sim_config);
  Mapper mapper(mapper_config);
  OctoMapper octo(OctoConfig{});
  DriveReport report;
  ResetOptions reset;
  reset.start = script.start;
  reset.goal = script.waypoints.back();
  const Observation* obs = &sim.reset(reset);
  const Pose2D world_T_start{obs->pose.x, obs->pose.y, obs->pose.yaw};
  const Pose2D base_sensor{sim_config.lidar.mount.p.x, sim_config.lidar.mount.p.y, 0.0};
  PlanarScan scan;
  scan.angle_min = sim_config.lidar.sampleAzimuth(0);
  scan.angle_increment = sim_config.lidar.horizontal_fov / (sim_config.lidar.samples - 1);
  scan.range_min = sim_config.lidar.min_range;
  scan.range_max = sim_config.lidar.max_range;
  std::vector<double> update_ms, octo_ms;
  std::vector<CloudPoint> cloud;
  std::vector<Vec3> points;
  std::vector<std::array<double, 2>> surface;  // where beams from the true poses ended, map frame
  double se_slam = 0, se_slam_yaw = 0, se_odom = 0, se_odom_yaw = 0;
  Pose2D last{obs->pose.x, obs->pose.y, obs->pose.yaw};
  std::size_t target = 0;
  const int max_steps = static_cast<int>(script.max_seconds / sim_config.control_period);
  for (int step = 0; step <= max_steps; ++step) {
    scan.ranges = obs->scan;
    const auto t0 = Clock::now();
    const MapperUpdate u = mapper.update(scan, obs->odom, base_sensor);
    update_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    report.gains.push_back(u.gain);
    if (octomap_every > 0 && step % octomap_every == 0) {
      sim.cloud(cloud);
      points.clear();
      for (const auto& p : cloud) points.emplace_back(p.x, p.y, p.z);
      const Pose2D s = u.pose * base_sensor;
      const auto t1 = Clock::now();
      octo.insert(points, Transform::planar(s.x, s.y, s.yaw, sim_config.lidar.mount.p.z));
      octo_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t1).count());
    }
    // Errors in the map frame, which is the odometry frame: the episode start.
    const Pose2D truth = world_T_start.inverse() * Pose2D{obs->pose.x, obs->pose.y, obs->pose.yaw};
    const Pose2D true_sensor = truth * base_sensor;
    for (std::size_t i = 0; i < obs->scan.size(); ++i) {
      if (!std::isfinite(obs->scan[i])) continue;
      const double a = scan.angle_min + scan.angle_increment * i;
      const Pose2D end = true_sensor * Pose2D{obs->scan[i] * std::cos(a), obs->scan[i] * std::sin(a), 0};
      // Among movers the map is scored against the static geometry alone: a beam that ended on a mover is not
      // part of the surface the map should hold.
      if (world.hasMovers()) {
        const Pose2D w = world_T_start * end;
        if (world.clearance(w.x, w.y) > 2 * mapper_config.grid.resolution) continue;
      }
      surface.push_back({end.x, end.y});
    }
    report.slam_error_m.push_back(std::hypot(u.pose.x - truth.x, u.pose.y - truth.y));
    report.odom_error_m.push_back(std::hypot(obs->odom.x - truth.x, obs->odom.y - truth.y));
    se_slam += std::pow(u.pose.x - truth.x, 2) + std::pow(u.pose.y - truth.y, 2);
    se_slam_yaw += std::pow(wrapAngle(u.pose.yaw - truth.yaw), 2);
    se_odom += std::pow(obs->odom.x - truth.x, 2) + std::pow(obs->odom.y - truth.y, 2);
    se_odom_yaw += std::pow(wrapAngle(obs->odom.yaw - truth.yaw), 2);
    ++report.steps;
    if (target >= script.waypoints.size() || step == max_steps) break;

    const auto& wp = script.waypoints[target];
    const double dx = wp[0] - obs->pose.x, dy = wp[1] - obs->pose.y;
    if (std::hypot(dx, dy) < 0.25) {
      ++target;
      report.waypoints_reached = static_cast<int>(target);
      continue;
    }
    const double err = wrapAngle(std::atan2(dy, dx) - obs->pose.yaw);
    const double v = 0.5 * std::pow(std::max(0.0, std::cos(err)), 2);
    obs = &sim.step(v, std::clamp(2.0 * err, -1.5, 1.5));
    report.collisions += obs->collision;
    report.path_m += std::hypot(obs->pose.x - last.x, obs->pose.y - last.y);
    last = {obs->pose.x, obs->pose.y, obs->pose.yaw};
  }
  const double n = report.steps;
  report.slam_rmse_m = std::sqrt(se_slam / n);
  report.slam_rmse_deg = std::sqrt(se_slam_yaw / n) * 180.0 / M_PI;
  report.odom_rmse_m = std::sqrt(se_odom / n);
  report.odom_rmse_deg = std::sqrt(se_odom_yaw / n) * 180.0 / M_PI;
  std::sort(update_ms.begin(), update_ms.end());
  double sum = 0;
  for (double t : update_ms) sum += t;
  report.update_ms_mean = sum / update_ms.size();
  report.update_ms_p99 = update_ms[std::min(update_ms.size() - 1, static_cast<std::size_t>(0.99 * update_ms.size()))];
  sum = 0;
  for (double t : octo_ms) sum += t;
  report.octomap_insert_ms_mean = octo_ms.empty() ? 0.0 : sum / octo_ms.size();
  report.map = scoreMap(mapper.grid(), world, world_T_start, surface);
  return report;
}

}  // namespace drl_nav
