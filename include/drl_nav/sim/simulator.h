// The ROS-free simulator core: an ODE world with the world's static obstacles,
// a wheel-driven Pioneer 3-DX, wheel odometry and the Velodyne-like sensor.
// It owns time and every random draw, so the same seed and the same actions
// give the same trajectory, bit for bit.
#pragma once

#include <cmath>
#include <cstdint>
#include <deque>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "drl_nav/sim/geometry.h"
#include "drl_nav/sim/lidar.h"
#include "drl_nav/sim/movers.h"
#include "drl_nav/sim/world.h"

namespace drl_nav {

// A refused request (NaN command, step before reset, pose inside an obstacle). `kind` names the sort of
// refusal in a word, so that a node can count each sort and log the first of each.
class SimError : public std::runtime_error {
 public:
  explicit SimError(const std::string& what, std::string kind = "request")
      : std::runtime_error(what), kind_(std::move(kind)) {}
  const std::string& kind() const { return kind_; }

 private:
  std::string kind_;
};

struct RobotConfig {
  double max_linear = 1.0;          // m/s, thesis §3.1
  double max_angular = M_PI / 2.0;  // rad/s
  double wheel_radius = 0.0975;     // Pioneer 3-DX: 195 mm wheels
  double wheel_separation = 0.33;   // track width
  double wheel_torque = 2.5;        // N m per motor; bounds acceleration to about 4 m/s^2
  double chassis_length = 0.455, chassis_width = 0.381, chassis_height = 0.2;
  double chassis_mass = 9.0, wheel_mass = 0.5;
  // The Velodyne and its mast, one cylinder from the top plate up to the sensor's top (VLP-16 data sheet: 103 mm
  // across, 72 mm tall, centred on lidar.mount): what the robot hits first under a table top at its height.
  double sensor_radius = 0.0515, sensor_height = 0.0717;
  double radius = 0.3;  // clearance a start or goal needs from any obstacle footprint
};

struct OdomConfig {
  double wheel_noise = 0.02;      // stddev of each wheel's travel per control step, relative
  double wheel_radius_bias = 0.002;  // left/right radius mismatch, relative: systematic heading drift
};

struct ResetConfig {
  double min_goal_distance = 1.5;
  double max_goal_distance = 0.0;  // 0: anywhere in the world
  double margin = 0.2;             // extra free space around drawn starts and goals
  int max_tries = 5000;
};

// Where the state's 21 sectors come from: the planar scan in the sensor's plane (0.32 m up), or the 16-ring
// cloud projected into the plane between `floor` and `top` above the ground, which also sees what lies below or
// above the scan plane (low boxes, table tops).
enum class StateSource { Scan, Cloud };

struct StateConfig {
  StateSource source = StateSource::Scan;
  double floor = 0.12;  // m above the ground: the thesis code keeps cloud points above -0.2 m in the sensor frame
  double top = 0.5;     // m: above the robot's top (its sensor reaches 0.356 m); anything higher it drives under
};

// Domain randomisation (thesis §5.2: transfer through robustness to what differs on a robot): each value drawn
// uniformly from its range at every reset, from a stream of its own that the reset's seed reseeds as it does the
// others, so that fixed episode i is perturbed the same way in every evaluation. A range left at NaN is not drawn
// from: the configured value stands.
struct Range {
  double lo = std::numeric_limits<double>::quiet_NaN(), hi = std::numeric_limits<double>::quiet_NaN();
  bool set() const { return !std::isnan(lo); }
};

struct PerturbConfig {
  bool enabled = false;
  Range lidar_noise;   // m, stddev of every range (scan, cloud, the state's)
  Range dropout;       // share of returns lost, read as no return (scan, cloud, the state's)
  Range latency;       // control periods the state's sectors lag the pose (a whole number drawn uniformly)
  Range wheel_noise;   // odometry's relative wheel noise
  Range friction;      // wheel-ground friction coefficient (1.0 unperturbed)
  Range mass;          // kg, the chassis
  Range torque;        // N m per wheel motor
};

// What this episode drew (the configured values where nothing is randomised).
struct Perturbation {
  double lidar_noise = 0, dropout = 0;
  int latency = 0;
  double wheel_noise = 0, friction = 1.0, mass = 0, torque = 0;
};

struct SimConfig {
  double control_period = 0.1;  // s, one action per period (thesis)
  double physics_step = 0.01;   // s, ODE integration step (100 Hz; 200 Hz moves the robot by < 1 cm per minute differently)
  std::uint64_t seed = 0;
  RobotConfig robot;
  OdomConfig odom;
  LidarConfig lidar;
  ResetConfig reset;
  StateConfig state;
  PerturbConfig perturb;

  // Every problem with the values, each naming the parameter; empty when valid.
  std::vector<std::string> validate() const;
};

struct Observation {
  std::uint64_t step = 0;      // control steps since the last reset
  std::int64_t time_ns = 0;    // sim time, monotonic across resets
  Transform base;              // ground-truth world -> base_link
  Pose2D pose;                 // its planar part
  double linear_velocity = 0, angular_velocity = 0;  // ground truth, body frame
  Pose2D odom;                 // wheel odometry in the odom frame (origin: the episode start)
  double odom_linear = 0, odom_angular = 0;
  double wheel_angle_left = 0, wheel_angle_right = 0;
  double command_linear = 0, command_angular = 0;  // after clamping
  bool command_clamped = false;
  bool collision = false;      // chassis touched an obstacle during the last period
  std::string collision_with;  // that obstacle's scoped name
  bool collision_moving = false;  // one it touched was a mover
  double mover_distance = kNoHit;  // gap from the robot's footprint (a disc of robot/radius) to the nearest mover
  double goal_x = 0, goal_y = 0;
  double goal_distance = 0;
  double heading_error = 0;    // eq. 2 wrapped to [-pi, pi]
  std::vector<float> scan;     // planar scan, +inf for no return
  std::vector<float> sectors;  // sector minima of `scan`, the state's laser part
};

struct ResetOptions {
  std::optional<Pose2D> start;  // drawn when empty
  std::optional<std::array<double, 2>> goal;
  std::optional<std::uint64_t> seed;  // reseeds every random stream
  double max_goal_distance = 0;       // > 0 overrides reset/max_goal_distance for this draw
  std::optional<StateSource> state_source;  // from this reset on: a run's state, whatever the node started with
};

class Simulator {
 public:
  Simulator(World world, const SimConfig& config);
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  const Observation& reset(const ResetOptions& request);
  const Observation& step(double linear, double angular);

  bool ready() const { return ready_; }
  const Observation& observation() const { return obs_; }
  // What the state's sectors were taken from: the planar scan, or with state/source cloud the projected cloud.
  const std::vector<float>& stateScan() const {
    return config_.state.source == StateSource::Cloud ? projected_ : obs_.scan;
  }
  const World& world() const { return world_; }  // movable boxes and movers at their current placement
  const Perturbation& perturbation() const { return episode_; }
  const Movers* movers() const { return movers_.get(); }  // null in a world without any
  const SimConfig& config() const { return config_; }
  Transform sensorPose() const { return obs_.base * config_.lidar.mount; }
  // The full multi-ring cloud at the current pose; its noise has its own stream,
  // so whether anyone asks for it does not change the trajectory.
  void cloud(std::vector<CloudPoint>& points);

 private:
  struct Ode;
  void buildRobot(const Pose2D& start);
  void destroyRobot();
  void reseed(std::uint64_t seed);
  std::array<double, 4> drawRegion() const;
  Pose2D drawStart();
  std::array<double, 2> drawGoal(const Pose2D& start, double max_distance);
  void placeMovables(const Pose2D& start, const std::array<double, 2>& goal);
  // The randomiser's partitions (world.h), each model's collisions by index; adds each door to `placed` (centre,
  // radius), which the boxes placed after them keep off.
  void placePartitions(const std::map<std::string, std::vector<std::size_t>>& partitions, const Pose2D& start,
                       const std::array<double, 2>& goal, std::vector<std::pair<Vec3, double>>& placed);
  // Moves a model's collisions rigidly by `delta`; (ox, oy): the model's origin in the file.
  void moveModel(const std::vector<std::size_t>& idx, const Transform& delta, double ox, double oy);
  void checkFree(const char* what, double x, double y, bool include_movable = true) const;
  // Clear of the actors where they stand at t = 0, by `need` m.
  bool clearOfActors(double x, double y, double need) const;
  void placeMovers(const Pose2D& start, const std::array<double, 2>& goal);
  void syncMovers(bool resized);
  void observe();
  void drawPerturbation();
  Perturbation configured() const;
  std::int64_t periodNs() const { return std::llround(config_.control_period * 1e9); }

  World world_;
  std::vector<Obstacle> file_poses_;  // movables as the file places them
  SimConfig config_;
  std::unique_ptr<Ode> ode_;
  std::unique_ptr<Lidar> lidar_;
  std::mt19937_64 placement_rng_;
  std::mt19937_64 mover_rng_;      // its own stream: a world without movers draws as it did before they existed
  std::unique_ptr<Movers> movers_;
  std::size_t mover_offset_ = 0;   // the movers' obstacles follow the world's own
  NoiseStream scan_noise_, cloud_noise_, odom_noise_, state_noise_;
  std::vector<float> projected_;  // the cloud state's projected scan
  std::mt19937_64 perturb_rng_;     // its own stream: randomisation off, every other draw is as it was
  Perturbation episode_;
  std::deque<std::vector<float>> sector_history_;  // the last latency + 1 sectors, the newest last
  Observation obs_;
  bool ready_ = false;
  std::int64_t time_ns_ = 0;
};

}  // namespace drl_nav
