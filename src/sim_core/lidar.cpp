#include "drl_nav/sim/lidar.h"

#include "drl_nav/sim/trimesh.h"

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

std::vector<Vec3> RayCaster::ringDirections(double elevation, double az_min, double az_step, int count) {
  std::vector<Vec3> dirs;
  const double ce = std::cos(elevation), se = std::sin(elevation);
  for (int i = 0; i < count; ++i) {
    const double az = az_min + az_step * i;
    dirs.emplace_back(ce * std::cos(az), ce * std::sin(az), se);
  }
  return dirs;
}

void RayCaster::castRing(const Transform& T, double elevation, double az_min, double az_step,
                         const std::vector<Vec3>& dirs, double max_range, bool ground,
                         std::vector<double>& out) const {
  const int count = static_cast<int>(dirs.size());
  out.assign(count, kNoHit);
  for (int i = 0; ground && i < count; ++i) {
    const Vec3 d = T.R * dirs[i];
    if (d.z < -1e-12) {
      const double t = -T.p.z / d.z;
      if (t >= 0 && t <= max_range) out[i] = t;
    }
  }
  const Rot3 Rt = T.R.transposed();
  for (const Obstacle& ob : obstacles_) {
    const double radius = ob.boundingRadius();
    const Vec3 c = Rt * (ob.pose.p - T.p);  // centre in the sensor frame
    const double dist = c.norm();
    if (dist - radius > max_range) continue;
    // A long wall's bounding sphere reaches everywhere: its footprint tells, for a ring cast a short way (the
    // cloud state's tilted rings), that no ray can get there. No ray goes less far in the plane than that.
    // (Upright shapes only: planarDistance is exact for them.)
    if (radius > max_range && ob.pose.R.m[8] > 0.9999 && ob.planarDistance(T.p.x, T.p.y) > max_range) continue;
    const double dxy = std::hypot(c.x, c.y);
    // Elevation cut: the ring's cone must pass through the bounding sphere.
    if (dist > radius) {
      const double half_el = std::asin(radius / dist);
      if (std::abs(elevation - std::atan2(c.z, dxy)) > half_el) continue;
    }
    // Local frame of the obstacle: origin and a rotation from sensor directions.
    const Rot3 obRt = ob.pose.R.transposed();
    const Vec3 o_local = obRt * (T.p - ob.pose.p);
    const Rot3 M = obRt * T.R;
    const Vec3 half = ob.size * 0.5;
    auto hitRange = [&](int lo, int hi) {
      lo = std::max(lo, 0);
      hi = std::min(hi, count - 1);
      // The planar scan over a mesh that spans many of its rays (a wall): the mesh cut by the scan's plane, whose
      // cost grows with the triangles crossing it (about sqrt(N) a closed mesh's band); a small mesh's few rays
      // walk its hierarchy instead (about log N nodes each).
      if (ob.type == ShapeType::Mesh && elevation == 0.0 &&
          hi - lo + 1 > 2.0 * std::sqrt(static_cast<double>(ob.mesh->size()))) {
        ob.mesh->castLevelFan(o_local, M.transposed(), dirs, az_min, az_step, lo, hi, max_range, out);
        return;
      }
      for (int i = lo; i <= hi; ++i) {
        const Vec3 d = M * dirs[i];
        const double t = ob.type == ShapeType::Box      ? intersectBoxLocal(half, o_local, d)
                         : ob.type == ShapeType::Sphere ? intersectSphereLocal(ob.size.x, o_local, d)
                         : ob.type == ShapeType::Mesh   ? ob.mesh->intersect(o_local, d, std::min(out[i], max_range))
                                                        : intersectCylinderLocal(ob.size.x, half.z, o_local, d);
        if (t < out[i] && t <= max_range) out[i] = t;
      }
    };
    if (dxy <= radius) {
      hitRange(0, count - 1);
      continue;
    }
    const double half_az = std::asin(radius / dxy), az = std::atan2(c.y, c.x);
    for (double shift : {-2 * M_PI, 0.0, 2 * M_PI}) {
      const double a = az - half_az + shift - az_min, b = az + half_az + shift - az_min;
      if (b < 0 || a > az_step * (count - 1)) continue;
      hitRange(static_cast<int>(std::ceil(a / az_step)), static_cast<int>(std::floor(b / az_step)));
    }
  }
}

Lidar::Lidar(const LidarConfig& config, const std::vector<Obstacle>& obstacles)
    : config_(config), caster_(obstacles) {
  const double step = config_.horizontal_fov / (config_.samples - 1), az_min = -0.5 * config_.horizontal_fov;
  planar_dirs_ = RayCaster::ringDirections(0.0, az_min, step, config_.samples);
  for (int ring = 0; ring < config_.rings; ++ring)
    ring_dirs_.push_back(RayCaster::ringDirections(config_.ringElevation(ring), az_min, step, config_.samples));
}

float Lidar::noisy(double range, NoiseStream& noise) const {
  if (!std::isfinite(range)) return std::numeric_limits<float>::infinity();
  if (dropout_ > 0 && std::uniform_real_distribution<double>(0.0, 1.0)(noise.engine) < dropout_)
    return std::numeric_limits<float>::infinity();
  double r = range;
  if (config_.noise_stddev > 0) r += config_.noise_stddev * noise();
  if (r > config_.max_range) return std::numeric_limits<float>::infinity();
  return static_cast<float>(std::max(r, config_.min_range));
}

void Lidar::planarScan(const Transform& T, NoiseStream& noise, std::vector<float>& ranges) {
  const double step = config_.horizontal_fov / (config_.samples - 1);
  caster_.castRing(T, 0.0, -0.5 * config_.horizontal_fov, step, planar_dirs_, config_.max_range, false, ring_);
  ranges.resize(config_.samples);
  for (int s = 0; s < config_.samples; ++s) ranges[s] = noisy(ring_[s], noise);
}

void Lidar::cloud(const Transform& T, NoiseStream& noise, std::vector<CloudPoint>& points) {
  points.clear();
  const double step = config_.horizontal_fov / (config_.samples - 1);
  for (int ring = 0; ring < config_.rings; ++ring) {
    const double el = config_.ringElevation(ring);
    caster_.castRing(T, el, -0.5 * config_.horizontal_fov, step, ring_dirs_[ring], config_.max_range, true, ring_);
    for (int s = 0; s < config_.samples; ++s) {
      const float r = noisy(ring_[s], noise);
      if (!std::isfinite(r)) continue;
      const Vec3 p = ring_dirs_[ring][s] * r;
      // Ground returns are dimmer than obstacle returns, as on a real Velodyne.
      const float intensity = T.apply(p).z < 0.01 ? 10.0f : 100.0f;
      points.push_back({static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z), intensity,
                        static_cast<std::uint16_t>(ring)});
    }
  }
}

void Lidar::projectedScan(const Transform& T, NoiseStream& noise, double floor, double top,
                          std::vector<float>& ranges) {
  // The nearest in-band return per column, exact; then one noise draw per column, as the planar scan has: a
  // draw per return of every ring cost more than all the casting.
  nearest_.assign(config_.samples, kNoHit);
  const double step = config_.horizontal_fov / (config_.samples - 1), h = T.p.z;
  const Vec3 up(T.R.m[6], T.R.m[7], T.R.m[8]);  // the world's z in the sensor frame: a return's height is h + up.(t d)
  for (int ring = 0; ring < config_.rings; ++ring) {
    const double el = config_.ringElevation(ring), slope = std::sin(el), across = std::cos(el);
    // How far the ring stays in the band, for a level sensor (5 % more for the chassis' pitch when it brakes).
    double reach = config_.max_range;
    if (slope > 1e-9) reach = std::min(reach, 1.05 * (top - h) / slope);
    if (slope < -1e-9) reach = std::min(reach, 1.05 * (floor - h) / slope);
    if (reach <= config_.min_range || (std::abs(slope) <= 1e-9 && (h < floor || h > top))) continue;
    caster_.castRing(T, el, -0.5 * config_.horizontal_fov, step, ring_dirs_[ring], reach, false, ring_);
    for (int s = 0; s < config_.samples; ++s) {
      const double t = ring_[s];
      if (!std::isfinite(t)) continue;
      const double z = h + up.dot(ring_dirs_[ring][s]) * t;
      if (z >= floor && z <= top && t * across < nearest_[s]) nearest_[s] = t * across;  // horizontal distance
    }
  }
  ranges.resize(config_.samples);
  for (int s = 0; s < config_.samples; ++s) ranges[s] = noisy(nearest_[s], noise);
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
