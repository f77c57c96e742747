// Velodyne-like multi-ring LiDAR by exact ray casting against the world's
// boxes, cylinders, spheres, meshes (through their hierarchy) and the ground plane.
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

// Exact casting of a fan of rays that share one origin, as a LiDAR ring does.
// Obstacle-major: each obstacle is tested only against the rays whose azimuth
// falls inside the angle its bounding sphere subtends, which keeps a 360-ray
// scan among dozens of obstacles in the tens of microseconds.
class RayCaster {
 public:
  explicit RayCaster(const std::vector<Obstacle>& obstacles) : obstacles_(obstacles) {}
  // Distances along the unit sensor-frame rays dirs[i] = (cos(el)cos(az), cos(el)sin(az), sin(el)),
  // az = az_min + i * az_step, from the sensor pose T; ground plane z = 0 included;
  // kNoHit past max_range. `ground` false ignores the ground plane.
  void castRing(const Transform& T, double elevation, double az_min, double az_step, const std::vector<Vec3>& dirs,
                double max_range, bool ground, std::vector<double>& out) const;
  static std::vector<Vec3> ringDirections(double elevation, double az_min, double az_step, int count);

 private:
  const std::vector<Obstacle>& obstacles_;
};

class Lidar {
 public:
  Lidar(const LidarConfig& config, const std::vector<Obstacle>& obstacles);

  // Horizontal scan in the sensor's plane: `samples` ranges, +inf for no return
  // (REP 117). Noise is drawn from `noise`. Ground returns are dropped, as a
  // Velodyne-to-scan conversion drops them (the thesis keeps points above -0.2 m):
  // a robot pitching as it brakes would otherwise see the floor as an obstacle.
  void planarScan(const Transform& world_T_sensor, NoiseStream& noise, std::vector<float>& ranges);
  // Full multi-ring cloud, returns only.
  void cloud(const Transform& world_T_sensor, NoiseStream& noise, std::vector<CloudPoint>& points);
  // The cloud projected into the plane: per column of the scan, the nearest horizontal distance of a return of
  // any ring whose height above the ground lies in [floor, top] (+inf: none), the DRL-robot-navigation code's
  // rule for its state (the nearest cloud point above a floor threshold, per sector). Each ring is cast only as
  // far as it stays inside the band, which keeps this near the planar scan's cost.
  void projectedScan(const Transform& world_T_sensor, NoiseStream& noise, double floor, double top,
                     std::vector<float>& ranges);

  // Minimum of each of `state_sectors` consecutive groups of the scan, no-return read as max_range.
  std::vector<float> sectorMinima(const std::vector<float>& ranges) const;
  const LidarConfig& config() const { return config_; }
  // The episode's perturbation (SimConfig::perturb): range noise, and the share of returns lost. A dropout is
  // drawn from the noise stream of the range it hits, and only when the share is above 0.
  void perturb(double noise_stddev, double dropout) {
    config_.noise_stddev = noise_stddev;
    dropout_ = dropout;
  }

 private:
  float noisy(double range, NoiseStream& noise) const;

  LidarConfig config_;
  double dropout_ = 0;
  RayCaster caster_;
  std::vector<Vec3> planar_dirs_;
  std::vector<std::vector<Vec3>> ring_dirs_;
  std::vector<double> ring_;  // scratch: one ring's exact ranges
  std::vector<double> nearest_;  // scratch: the projected scan's exact ranges
};

}  // namespace drl_nav
