#include "drl_nav/sim/lidar.h"

#include <algorithm>

namespace drl_nav {

double LidarConfig::ringElevation(int ring) const {
  if (rings <= 1) return 0.0;
  return -0.5 * vertical_fov + vertical_fov * ring / (rings - 1);
}

double LidarConfig::sampleAzimuth(int sample) const {
  if (samples <= 1) return 0.0;
  return -0.5 * horizontal_fov + horizontal_fov * sample / (samples - 1);
}

void RayCaster::prepare(const Vec3& origin, double max_range) {
  candidates_.clear();
  for (const auto& ob : obstacles_)
    if ((ob.pose.p - origin).norm() - ob.boundingRadius() <= max_range) candidates_.push_back(&ob);
}

double RayCaster::cast(const Vec3& o, const Vec3& d, double max_range) const {
  double best = max_range;
  bool hit = false;
  if (d.z < -1e-12) {
    const double t = -o.z / d.z;
    if (t >= 0 && t < best) best = t, hit = true;
  }
  for (const Obstacle* ob : candidates_) {
    // Bounding-sphere rejection first: most obstacles are far off the ray.
    const Vec3 oc = ob->pose.p - o;
    const double along = oc.dot(d);
    const double r = ob->boundingRadius();
    if (along + r < 0 || along - r > best) continue;
    if (oc.dot(oc) - along * along > r * r) continue;
    const double t = ob->intersect(o, d);
    if (t < best) best = t, hit = true;
  }
  return hit ? best : kNoHit;
}

Lidar::Lidar(const LidarConfig& config, const std::vector<Obstacle>& obstacles)
    : config_(config), caster_(obstacles) {
  for (int s = 0; s < config_.samples; ++s) {
    cos_az_.push_back(std::cos(config_.sampleAzimuth(s)));
    sin_az_.push_back(std::sin(config_.sampleAzimuth(s)));
  }
}

float Lidar::noisy(double range, NoiseStream& noise) const {
  if (!std::isfinite(range)) return std::numeric_limits<float>::infinity();
  double r = range;
  if (config_.noise_stddev > 0) r += config_.noise_stddev * noise();
  if (r > config_.max_range) return std::numeric_limits<float>::infinity();
  return static_cast<float>(std::max(r, config_.min_range));
}

void Lidar::planarScan(const Transform& T, NoiseStream& noise, std::vector<float>& ranges) {
  ranges.resize(config_.samples);
  caster_.prepare(T.p, config_.max_range);
  for (int s = 0; s < config_.samples; ++s) {
    const Vec3 dir = T.R * Vec3(cos_az_[s], sin_az_[s], 0.0);
    ranges[s] = noisy(caster_.cast(T.p, dir, config_.max_range), noise);
  }
}

void Lidar::cloud(const Transform& T, NoiseStream& noise, std::vector<CloudPoint>& points) {
  points.clear();
  caster_.prepare(T.p, config_.max_range);
  for (int ring = 0; ring < config_.rings; ++ring) {
    const double el = config_.ringElevation(ring);
    const double ce = std::cos(el), se = std::sin(el);
    for (int s = 0; s < config_.samples; ++s) {
      const Vec3 local(ce * cos_az_[s], ce * sin_az_[s], se);
      const float r = noisy(caster_.cast(T.p, T.R * local, config_.max_range), noise);
      if (!std::isfinite(r)) continue;
      const Vec3 p = local * r;
      // Ground returns are dimmer than obstacle returns, as on a real Velodyne.
      const Vec3 world = T.apply(p);
      const float intensity = world.z < 0.01 ? 10.0f : 100.0f;
      points.push_back({static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z), intensity,
                        static_cast<std::uint16_t>(ring)});
    }
  }
}

std::vector<float> Lidar::sectorMinima(const std::vector<float>& ranges) const {
  const int n = static_cast<int>(ranges.size());
  const int k = config_.state_sectors;
  std::vector<float> out(k, static_cast<float>(config_.max_range));
  // Split as numpy.array_split does: the first n % k sectors take one extra sample.
  int begin = 0;
  for (int i = 0; i < k; ++i) {
    const int len = n / k + (i < n % k ? 1 : 0);
    for (int j = begin; j < begin + len; ++j)
      if (ranges[j] < out[i]) out[i] = ranges[j];
    begin += len;
  }
  return out;
}

}  // namespace drl_nav
