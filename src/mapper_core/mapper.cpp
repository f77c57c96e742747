#include "drl_nav/mapper/mapper.h"

#include <cmath>

namespace drl_nav {

std::vector<std::string> MapperConfig::validate() const {
  std::vector<std::string> e = grid.validate();
  const NdtConfig& n = matcher.ndt;
  if (!(n.resolution >= 0.05 && n.resolution <= 5)) e.push_back("matcher/ndt_resolution must be in [0.05, 5] m");
  if (n.min_points < 3) e.push_back("matcher/ndt_min_points must be >= 3");
  if (!(n.min_stddev > 0)) e.push_back("matcher/ndt_min_stddev must be > 0");
  if (n.iterations < 1 || n.iterations > 100) e.push_back("matcher/iterations must be in [1, 100]");
  if (!(matcher.max_correction > 0)) e.push_back("matcher/max_correction must be > 0");
  if (!(max_odom_jump > 0)) e.push_back("max_odom_jump must be > 0 m");
  if (matcher.min_points < 3) e.push_back("matcher/min_points must be >= 3");
  return e;
}

Mapper::Mapper(const MapperConfig& config) : config_(config), grid_(config.grid), ndt_(config.matcher.ndt) {}

void Mapper::reset() {
  grid_.clear();
  ndt_.clear();
  pose_ = last_odom_ = Pose2D{};
  initialized_ = false;
}

Pose2D Mapper::match(const Pose2D& prediction, bool* accepted) const {
  *accepted = false;
  int used = 0;
  const Pose2D est = ndt_.match(px_, py_, prediction, &used);
  const double moved = std::hypot(est.x - prediction.x, est.y - prediction.y);
  if (used < config_.matcher.min_points || !std::isfinite(est.x) || !std::isfinite(est.y) ||
      !std::isfinite(est.yaw) || moved > config_.matcher.max_correction ||
      std::abs(wrapAngle(est.yaw - prediction.yaw)) > config_.matcher.max_correction)
    return prediction;
  *accepted = true;
  return est;
}

MapperUpdate Mapper::update(const PlanarScan& scan, const Pose2D& odom_base, const Pose2D& base_sensor) {
  MapperUpdate out;
  px_.clear(), py_.clear(), beam_x_.clear(), beam_y_.clear(), beam_hit_.clear();
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const float r = scan.ranges[i];
    bool hit;
    double range;
    if (std::isnan(r) || r == -INFINITY || r < scan.range_min) {
      ++out.invalid_readings;
      continue;
    } else if (r == INFINITY) {
      if (!config_.no_return_clears) continue;
      hit = false, range = scan.range_max;
    } else if (r >= scan.range_max) {
      if (r > scan.range_max * (1 + 1e-6)) {
        ++out.invalid_readings;
        continue;
      }
      hit = false, range = scan.range_max;  // a max-range reading clears without marking
    } else {
      hit = true, range = r;
    }
    const double a = scan.angle_min + scan.angle_increment * static_cast<double>(i);
    const Pose2D p = base_sensor * Pose2D{range * std::cos(a), range * std::sin(a), 0.0};
    beam_x_.push_back(p.x), beam_y_.push_back(p.y), beam_hit_.push_back(hit);
    if (hit) px_.push_back(p.x), py_.push_back(p.y), ++out.returns;
  }

  if (initialized_ && std::hypot(odom_base.x - last_odom_.x, odom_base.y - last_odom_.y) > config_.max_odom_jump) {
    reset();
    out.restarted = true;
  }
  if (!initialized_) {
    // The first scan defines the map frame: it coincides with odom there.
    pose_ = odom_base;
    initialized_ = true;
  } else {
    const Pose2D prediction = pose_ * (last_odom_.inverse() * odom_base);
    pose_ = config_.matcher.enabled ? match(prediction, &out.matched) : prediction;
  }
  last_odom_ = odom_base;

  const Pose2D sensor = pose_ * base_sensor;
  const double c = std::cos(pose_.yaw), s = std::sin(pose_.yaw);
  end_x_.resize(beam_x_.size()), end_y_.resize(beam_x_.size());
  for (std::size_t i = 0; i < beam_x_.size(); ++i) {
    end_x_[i] = pose_.x + c * beam_x_[i] - s * beam_y_[i];
    end_y_[i] = pose_.y + s * beam_x_[i] + c * beam_y_[i];
  }
  const std::int64_t known_before = grid_.knownCount();
  grid_.integrate(sensor.x, sensor.y, end_x_, end_y_, beam_hit_);
  for (std::size_t i = 0; i < end_x_.size(); ++i)
    if (beam_hit_[i]) ndt_.add(end_x_[i], end_y_[i]);
  out.pose = pose_;
  out.known = grid().knownCount();
  out.occupied = grid().occupiedCount();
  out.free = grid().freeCount();
  out.gain = out.known - known_before;
  return out;
}

}  // namespace drl_nav
