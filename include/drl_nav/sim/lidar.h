// Velodyne-like multi-ring LiDAR by exact ray casting against the world's
// boxes, cylinders and the ground plane.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "drl_nav/sim/geometry.h"

namespace drl_nav {

struct LidarConfig {
  int rings = 16;
  double vertical_fov = 30.0 * M_PI / 180.0;  // rings spread evenly over +-fov/2
  int samples = 360;                          // per ring, across the horizontal fov
  double horizontal_fov = M_PI;               // centred on the sensor's x axis
  double min_range = 0.1;
  double max_range = 10.0;
  double noise_stddev = 0.01;  // Gaussian range noise, metres
  int state_sectors = 21;      // sector minima of the planar scan that form the RL state
  Transform mount = Transform::planar(0.0, 0.0, 0.0, 0.32);  // base_link -> velodyne

  double ringElevation(int ring) const;
  double sampleAzimuth(int sample) const;
};

// A random stream with its own Gaussian: std::normal_distribution caches half
// of each pair it draws, so sharing one between streams would couple them.
struct NoiseStream {
  std::mt19937_64 engine;
  std::normal_distribution<double> gauss{0.0, 1.0};
  void seed(std::seed_seq& seq) {
    engine.seed(seq);
    gauss.reset();
  }
  double operator()() { return gauss(engine); }
};

struct CloudPoint {
  float x, y, z, intensity;  // sensor frame
  std::uint16_t ring;
};

class RayCaster {
 public:
  explicit RayCaster(const std::vector<Obstacle>& obstacles) : obstacles_(obstacles) {}
  // Restricts the following casts to obstacles that can be hit within
  // `max_range` of `origin`; call once per scan.
  void prepare(const Vec3& origin, double max_range);
  // Distance to the first hit of the unit ray, ground plane z = 0 included,
  // or kNoHit beyond max_range.
  double cast(const Vec3& origin, const Vec3& dir, double max_range) const;

 private:
  const std::vector<Obstacle>& obstacles_;
  std::vector<const Obstacle*> candidates_;
};

class Lidar {
 public:
  Lidar(const LidarConfig& config, const std::vector<Obstacle>& obstacles);

  // Horizontal scan in the sensor's plane: `samples` ranges, +inf for no return
  // (REP 117). Noise is drawn from `noise`.
  void planarScan(const Transform& world_T_sensor, NoiseStream& noise, std::vector<float>& ranges);
  // Full multi-ring cloud, returns only.
  void cloud(const Transform& world_T_sensor, NoiseStream& noise, std::vector<CloudPoint>& points);

  // Minimum of each of `state_sectors` consecutive groups of the scan, no-return read as max_range.
  std::vector<float> sectorMinima(const std::vector<float>& ranges) const;
  const LidarConfig& config() const { return config_; }

 private:
  float noisy(double range, NoiseStream& noise) const;

  LidarConfig config_;
  RayCaster caster_;
  std::vector<double> cos_az_, sin_az_;
};

}  // namespace drl_nav
