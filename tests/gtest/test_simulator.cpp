#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "drl_nav/sim/episodes.h"
#include "drl_nav/sim/simulator.h"

using namespace drl_nav;

namespace {
const std::string kWorlds = std::string(DRL_NAV_SOURCE_DIR) + "/worlds";

// An empty walled square: walls' inner faces at +-5 m.
World arena() {
  World w;
  w.file = "arena";
  auto wall = [&](const char* name, double x, double y, double yaw) {
    Obstacle o;
    o.name = name;
    o.model = name;
    o.size = Vec3(10.2, 0.2, 1.0);
    o.pose = Transform::planar(x, y, yaw, 0.5);
    w.obstacles.push_back(o);
  };
  wall("north", 0, 5.1, 0);
  wall("south", 0, -5.1, 0);
  wall("east", 5.1, 0, M_PI / 2);
  wall("west", -5.1, 0, M_PI / 2);
  return w;
}

ResetOptions at(double x, double y, double yaw, double gx = 3.0, double gy = 3.0) {
  ResetOptions r;
  r.start = Pose2D{x, y, yaw};
  r.goal = std::array<double, 2>{gx, gy};
  return r;
}

SimConfig quiet() {
  SimConfig c;
  c.lidar.noise_stddev = 0.0;
  c.odom.wheel_noise = 0.0;
  return c;
}
}  // namespace

TEST(Simulator, DrivesStraightThroughThePhysics) {
  Simulator sim(arena(), quiet());
  sim.reset(at(-3, 0, 0));
  for (int i = 0; i < 30; ++i) sim.step(0.5, 0.0);
  const Observation& o = sim.observation();
  // 3 s at 0.5 m/s, less the short acceleration the motor torque allows.
  EXPECT_NEAR(o.pose.x, -3 + 1.5, 0.08);
  EXPECT_NEAR(o.pose.y, 0.0, 0.01);
  EXPECT_NEAR(o.pose.yaw, 0.0, 0.01);
  EXPECT_NEAR(o.linear_velocity, 0.5, 0.02);
  EXPECT_NEAR(o.base.p.z, 0.0, 0.01);
  EXPECT_NEAR(o.base.R.m[2], 0.0, 0.01);  // level: no pitch
  EXPECT_FALSE(o.collision);
  // Noise-free encoders agree with ground truth up to wheel slip.
  EXPECT_NEAR(o.odom.x, o.pose.x + 3, 0.02);
  EXPECT_EQ(o.step, 30u);
  EXPECT_EQ(o.time_ns, 31 * 100000000LL);  // the reset takes one period too
}

TEST(Simulator, TurnsInPlace) {
  Simulator sim(arena(), quiet());
  sim.reset(at(0, 0, 0));
  for (int i = 0; i < 10; ++i) sim.step(0.0, 1.0);
  EXPECT_NEAR(sim.observation().pose.yaw, 1.0, 0.1);
  EXPECT_NEAR(sim.observation().angular_velocity, 1.0, 0.05);
  EXPECT_NEAR(std::hypot(sim.observation().pose.x, sim.observation().pose.y), 0.0, 0.02);
}

TEST(Simulator, ClampsAndRefusesCommands) {
  Simulator sim(arena(), quiet());
  EXPECT_THROW(sim.step(0.1, 0.0), SimError);  // before reset
  sim.reset(at(0, 0, 0));
  const Observation& o = sim.step(5.0, -9.0);
  EXPECT_DOUBLE_EQ(o.command_linear, 1.0);
  EXPECT_DOUBLE_EQ(o.command_angular, -M_PI / 2);
  EXPECT_TRUE(o.command_clamped);
  EXPECT_THROW(sim.step(std::nan(""), 0.0), SimError);
  EXPECT_THROW(sim.step(0.0, INFINITY), SimError);
  EXPECT_EQ(sim.observation().step, 1u);  // refused commands do not advance time
}

TEST(Simulator, RefusesPosesInsideObstacles) {
  Simulator sim(arena(), quiet());
  try {
    sim.reset(at(4.9, 0, 0));
    FAIL();
  } catch (const SimError& e) {
    EXPECT_NE(std::string(e.what()).find("east"), std::string::npos) << e.what();
  }
  EXPECT_THROW(sim.reset(at(0, 0, 0, -4.95, 0)), SimError);
  EXPECT_FALSE(sim.ready());
  auto why = [&](const ResetOptions& r) {
    try {
      sim.reset(r);
    } catch (const SimError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  // Beyond the walls is no free space: a reset there would drop the robot outside the world.
  EXPECT_NE(why(at(1e6, 1e6, 0)).find("lies outside the world"), std::string::npos);
  ResetOptions negative;
  negative.max_goal_distance = -2.0;
  EXPECT_NE(why(negative).find("max_goal_distance must be >= 0 m"), std::string::npos);
  EXPECT_FALSE(sim.ready());
}

TEST(Simulator, DetectsCollisionWithTheWall) {
  Simulator sim(arena(), quiet());
  sim.reset(at(3.5, 0, 0, -3, 0));
  bool hit = false;
  for (int i = 0; i < 40 && !hit; ++i) hit = sim.step(1.0, 0.0).collision;
  ASSERT_TRUE(hit);
  EXPECT_EQ(sim.observation().collision_with, "east");
  // The chassis front (0.1775 m ahead of the axle) stops at the wall face at x = 5.
  EXPECT_NEAR(sim.observation().pose.x, 5.0 - 0.1775, 0.05);
  EXPECT_NEAR(std::abs(sim.observation().base.R.m[2]), 0.0, 0.05);  // still level
  // The scan sees the wall right ahead.
  EXPECT_LT(sim.observation().sectors[10], 0.3);
}

namespace {
std::vector<Observation> rollout(std::uint64_t seed, bool with_cloud) {
  SimConfig c;  // default noise on: determinism must hold with it
  c.seed = seed;
  Simulator sim(loadWorld(kWorlds + "/train.sdf", c.robot.radius), c);
  std::vector<Observation> out;
  std::vector<CloudPoint> cloud;
  std::mt19937 actions(99);
  std::uniform_real_distribution<double> v(0, 1), w(-1.5, 1.5);
  sim.reset({});
  for (int i = 0; i < 200; ++i) {
    out.push_back(sim.step(v(actions), w(actions)));
    if (with_cloud) sim.cloud(cloud);
    if (out.back().collision) sim.reset({});
  }
  return out;
}
}  // namespace

TEST(Simulator, SameSeedSameTrajectoryBitForBit) {
  const auto a = rollout(5, false), b = rollout(5, true), c = rollout(6, false);
  ASSERT_EQ(a.size(), b.size());
  bool differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].pose.x, b[i].pose.x) << i;
    ASSERT_EQ(a[i].pose.y, b[i].pose.y) << i;
    ASSERT_EQ(a[i].pose.yaw, b[i].pose.yaw) << i;
    ASSERT_EQ(a[i].odom.x, b[i].odom.x) << i;
    ASSERT_EQ(a[i].scan, b[i].scan) << i;
    ASSERT_EQ(a[i].goal_x, b[i].goal_x) << i;
    differs = differs || a[i].pose.x != c[i].pose.x;
  }
  EXPECT_TRUE(differs);
}

TEST(Simulator, TrainingBoxesMoveOnResetAndKeepClear) {
  SimConfig c;
  Simulator sim(loadWorld(kWorlds + "/train.sdf", c.robot.radius), c);
  std::vector<Vec3> first;
  for (int episode = 0; episode < 20; ++episode) {
    const Observation& o = sim.reset({});
    const World& w = sim.world();
    std::vector<Vec3> now;
    for (const auto& ob : w.obstacles) {
      if (!ob.movable) continue;
      now.push_back(ob.pose.p);
      EXPECT_GE(ob.planarDistance(o.pose.x, o.pose.y), c.robot.radius + w.randomizer.clearance - 1e-9);
      EXPECT_GE(ob.planarDistance(o.goal_x, o.goal_y), c.robot.radius + w.randomizer.clearance - 1e-9);
    }
    if (episode == 0) first = now;
    else EXPECT_NE(first[0].x, now[0].x);
    EXPECT_GE(o.goal_distance, c.reset.min_goal_distance);
  }
}

TEST(Simulator, TrainingTablesMoveAsOneInsideTheWorld) {
  // train_low re-places its tables (a top and four legs each) on every reset: each leg keeps its place under its
  // top, and every table finds room in the world rather than being parked outside it.
  SimConfig c;
  Simulator sim(loadWorld(kWorlds + "/train_low.sdf", c.robot.radius), c);
  for (int episode = 0; episode < 10; ++episode) {
    sim.reset({});
    std::map<std::string, std::vector<const Obstacle*>> tables;
    for (const auto& ob : sim.world().obstacles)
      if (ob.model.rfind("random_box_table", 0) == 0) tables[ob.model].push_back(&ob);
    ASSERT_EQ(tables.size(), 4u);
    for (const auto& [model, parts] : tables) {
      ASSERT_EQ(parts.size(), 5u) << model;
      const Obstacle* top = parts.front();
      ASSERT_EQ(top->type, ShapeType::Box) << model;
      EXPECT_LT(std::abs(top->pose.p.x), 9.5) << model;
      EXPECT_LT(std::abs(top->pose.p.y), 9.5) << model;
      for (std::size_t i = 1; i < parts.size(); ++i)  // a leg's centre lies inside the top's footprint
        EXPECT_LT(top->planarDistance(parts[i]->pose.p.x, parts[i]->pose.p.y), 0.0) << model;
    }
  }
}

namespace {
// The collisions of each model whose name starts with `prefix`, in the world's order.
std::map<std::string, std::vector<const Obstacle*>> collisionsByModel(const World& w, const std::string& prefix) {
  std::map<std::string, std::vector<const Obstacle*>> m;
  for (const auto& ob : w.obstacles)
    if (ob.model.rfind(prefix, 0) == 0) m[ob.model].push_back(&ob);
  return m;
}
}  // namespace

TEST(Simulator, TrainingTrapsAndCorridorsMoveAsOneAndFindRoom) {
  // train_structures re-places U-shaped traps, pockets and corridors, three walls each or two, none of them at
  // the model's middle. Each keeps its shape; each finds room in the world, measured about the model's origin
  // (measured about its first wall, a 4 m corridor asks for a circle of 3.6 m, and a third of them were parked
  // outside the world); and none comes nearer the start or the goal than the randomiser's clearance.
  SimConfig c;
  const World file = loadWorld(kWorlds + "/train_structures.sdf", c.robot.radius);
  Simulator sim(file, c);
  auto walls_of = [](const World& w) { return collisionsByModel(w, "random_box_structure"); };
  const auto in_file = walls_of(file);
  ASSERT_EQ(in_file.size(), 6u);
  const double keep = c.robot.radius + file.randomizer.clearance;
  int placed = 0, drawn = 0;
  for (int episode = 0; episode < 20; ++episode) {
    sim.reset({});
    const Observation& o = sim.observation();
    for (const auto& [model, parts] : walls_of(sim.world())) {
      const auto& before = in_file.at(model);
      ASSERT_EQ(parts.size(), before.size()) << model;
      ASSERT_GE(parts.size(), 2u) << model;
      for (std::size_t i = 1; i < parts.size(); ++i) {
        EXPECT_NEAR(std::hypot(parts[i]->pose.p.x - parts[0]->pose.p.x, parts[i]->pose.p.y - parts[0]->pose.p.y),
                    std::hypot(before[i]->pose.p.x - before[0]->pose.p.x, before[i]->pose.p.y - before[0]->pose.p.y),
                    1e-9) << model;
        EXPECT_NEAR(wrapAngle(parts[i]->pose.R.yaw() - parts[0]->pose.R.yaw()),
                    wrapAngle(before[i]->pose.R.yaw() - before[0]->pose.R.yaw()), 1e-9) << model;
      }
      ++drawn;
      const bool inside = std::all_of(parts.begin(), parts.end(), [](const Obstacle* p) {
        return std::abs(p->pose.p.x) < 9.5 && std::abs(p->pose.p.y) < 9.5;
      });
      if (!inside) continue;
      ++placed;
      for (const Obstacle* p : parts) {
        EXPECT_GE(p->planarDistance(o.pose.x, o.pose.y), keep - 1e-9) << model << " episode " << episode;
        EXPECT_GE(p->planarDistance(o.goal_x, o.goal_y), keep - 1e-9) << model << " episode " << episode;
      }
    }
  }
  EXPECT_GE(placed, drawn * 8 / 10) << placed << " of " << drawn << " structures found room";
}

TEST(Simulator, TrainingPartitionsSlideTurnAndKeepTheGoalReachable) {
  // train_partitions' two partitions run from wall to wall with one door each. On every reset each keeps its
  // shape, stays parallel to the other and far enough from it to drive between, keeps its walls clear of the start
  // and the goal, and its door inside the world; the doors move along the partitions and the partitions turn, so
  // no door is where it was; and every goal is reachable from its start with every re-placed model in the way.
  SimConfig c;
  const World file = loadWorld(kWorlds + "/train_partitions.sdf", c.robot.radius);
  auto partitions_of = [](const World& w) { return collisionsByModel(w, "random_partition"); };
  const auto in_file = partitions_of(file);
  ASSERT_EQ(in_file.size(), 2u);
  const double keep = c.robot.radius + file.randomizer.clearance;
  Simulator sim(file, c);
  Simulator twin(file, c);
  std::set<long> headings;
  double door_min = kNoHit, door_max = -kNoHit;
  int placed = 0, drawn = 0, reachable = 0, parked_models = 0;
  const int episodes = 40;
  for (int episode = 0; episode < episodes; ++episode) {
    ResetOptions r;
    r.seed = 100 + episode;
    sim.reset(r);
    twin.reset(r);
    const Observation& o = sim.observation();
    const auto now = partitions_of(sim.world());
    const auto twin_now = partitions_of(twin.world());
    std::vector<std::array<double, 3>> doors;  // x, y, heading
    for (const auto& [model, parts] : now) {
      const auto& before = in_file.at(model);
      ASSERT_EQ(parts.size(), 2u) << model;
      EXPECT_NEAR(std::hypot(parts[1]->pose.p.x - parts[0]->pose.p.x, parts[1]->pose.p.y - parts[0]->pose.p.y),
                  std::hypot(before[1]->pose.p.x - before[0]->pose.p.x, before[1]->pose.p.y - before[0]->pose.p.y),
                  1e-9) << model;
      EXPECT_NEAR(wrapAngle(parts[1]->pose.R.yaw() - parts[0]->pose.R.yaw()), 0.0, 1e-9) << model;
      for (std::size_t i = 0; i < parts.size(); ++i) {
        // The same seed places it to the last bit.
        EXPECT_EQ(parts[i]->pose.p.x, twin_now.at(model)[i]->pose.p.x) << model;
        EXPECT_EQ(parts[i]->pose.p.y, twin_now.at(model)[i]->pose.p.y) << model;
      }
      ++drawn;
      const double dx = parts[0]->model_x, dy = parts[0]->model_y;
      if (std::abs(dx) > 9.2 || std::abs(dy) > 9.2) continue;  // parked: found no place
      ++placed;
      for (const Obstacle* p : parts) {
        EXPECT_GE(p->planarDistance(o.pose.x, o.pose.y), keep - 1e-9) << model << " episode " << episode;
        EXPECT_GE(p->planarDistance(o.goal_x, o.goal_y), keep - 1e-9) << model << " episode " << episode;
      }
      const double heading = parts[0]->pose.R.yaw();
      headings.insert(std::lround(std::fmod(heading + 2 * M_PI, M_PI) / (0.5 * M_PI)) % 2);
      const double along = std::cos(heading) * dx + std::sin(heading) * dy;
      door_min = std::min(door_min, along), door_max = std::max(door_max, along);
      doors.push_back({dx, dy, heading});
    }
    if (doors.size() == 2) {
      EXPECT_NEAR(std::sin(doors[0][2] - doors[1][2]), 0.0, 1e-9);
      const double across = -std::sin(doors[0][2]) * (doors[1][0] - doors[0][0]) +
                            std::cos(doors[0][2]) * (doors[1][1] - doors[0][1]);
      EXPECT_GE(std::abs(across), 2 * keep) << "episode " << episode;
    }
    // Every model where this reset put it, as a fixed obstacle: the way a disc of the robot's radius can drive.
    // (A model that found no place is parked far outside, where it would only stretch the grid.)
    World frozen = sim.world();
    frozen.obstacles.clear();
    for (Obstacle ob : sim.world().obstacles)
      if (std::abs(ob.pose.p.x) < 1e3) ob.movable = false, frozen.obstacles.push_back(ob);
      else ++parked_models;
    const ReachGrid grid(frozen, c.robot.radius, 0.1);
    const auto dist = grid.distancesFrom(grid.cell(o.pose.x, o.pose.y));
    const int goal = grid.cell(o.goal_x, o.goal_y);
    if (goal >= 0 && std::isfinite(dist[goal])) ++reachable;
  }
  EXPECT_GE(placed, drawn * 9 / 10) << placed << " of " << drawn << " partitions found a place";
  EXPECT_EQ(headings.size(), 2u) << "the partitions never turned";
  EXPECT_GT(door_max - door_min, 8.0) << "the doors stayed between " << door_min << " and " << door_max;
  // A model that keeps a lane beside the partitions and blocks finds no place more often than in
  // train_structures; most still do (200 resets parked 12 % of the re-placed collisions).
  const auto movable = std::count_if(file.obstacles.begin(), file.obstacles.end(),
                                     [](const Obstacle& ob) { return ob.movable; });
  EXPECT_LE(parked_models, episodes * movable / 5) << parked_models << " collisions parked in " << episodes << " resets";
  EXPECT_GE(reachable, episodes - 1) << reachable << " of " << episodes << " goals reachable";
}

TEST(Simulator, OdometryDriftsWithNoise) {
  SimConfig c = quiet();
  c.odom.wheel_noise = 0.05;
  c.odom.wheel_radius_bias = 0.01;
  Simulator sim(arena(), c);
  sim.reset(at(-4, -4, 0.785));
  for (int i = 0; i < 100; ++i) sim.step(0.8, 0.0);
  const Observation& o = sim.observation();
  // Odometry is expressed from the start pose; compare travelled distance and heading change.
  const double truth = std::hypot(o.pose.x + 4, o.pose.y + 4);
  EXPECT_GT(truth, 7.0);
  EXPECT_GT(std::abs(wrapAngle(o.odom.yaw - (o.pose.yaw - 0.785))), 0.05);
  EXPECT_NEAR(std::hypot(o.odom.x, o.odom.y), truth, 0.5);
}

TEST(SimConfig, ValidationNamesTheParameter) {
  SimConfig c;
  c.lidar.max_range = -1;
  c.physics_step = 0.03;
  const auto errors = c.validate();
  ASSERT_EQ(errors.size(), 3u);  // max_range, min_range >= max_range, step does not divide the period
  EXPECT_NE(errors[0].find("physics/step_size"), std::string::npos);
  EXPECT_THROW(Simulator(arena(), c), SimError);
}

namespace {
Range range(double lo, double hi) {
  Range r;
  r.lo = lo, r.hi = hi;
  return r;
}

SimConfig perturbed() {
  SimConfig c;
  c.perturb.enabled = true;
  c.perturb.lidar_noise = range(0.0, 0.05);
  c.perturb.dropout = range(0.0, 0.1);
  c.perturb.latency = range(0, 2);
  c.perturb.wheel_noise = range(0.01, 0.05);
  c.perturb.friction = range(0.6, 1.2);
  c.perturb.mass = range(8.0, 12.0);
  c.perturb.torque = range(2.0, 3.0);
  return c;
}

ResetOptions seeded(std::uint64_t seed) {
  ResetOptions r = at(-3, 0, 0);
  r.seed = seed;
  return r;
}
}  // namespace

TEST(Perturbation, DrawnPerEpisodeFromItsSeedWithinTheRanges) {
  Simulator a(arena(), perturbed()), b(arena(), perturbed());
  std::set<int> latencies;
  std::set<double> masses;
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    a.reset(seeded(seed));
    b.reset(seeded(seed));
    const Perturbation& p = a.perturbation();
    EXPECT_EQ(p.mass, b.perturbation().mass);
    EXPECT_EQ(p.latency, b.perturbation().latency);
    EXPECT_GE(p.lidar_noise, 0.0);
    EXPECT_LE(p.lidar_noise, 0.05);
    EXPECT_GE(p.dropout, 0.0);
    EXPECT_LE(p.dropout, 0.1);
    EXPECT_GE(p.friction, 0.6);
    EXPECT_LE(p.friction, 1.2);
    EXPECT_GE(p.mass, 8.0);
    EXPECT_LE(p.mass, 12.0);
    EXPECT_GE(p.torque, 2.0);
    EXPECT_LE(p.torque, 3.0);
    latencies.insert(p.latency);
    masses.insert(p.mass);
    // The same episode's trajectory, perturbed alike, bit for bit.
    for (int i = 0; i < 20; ++i) {
      const Observation& oa = a.step(0.8, 0.2);
      const Observation& ob = b.step(0.8, 0.2);
      ASSERT_EQ(oa.pose.x, ob.pose.x);
      ASSERT_EQ(oa.odom.x, ob.odom.x);
      ASSERT_EQ(oa.sectors, ob.sectors);
    }
  }
  EXPECT_EQ(latencies, (std::set<int>{0, 1, 2}));  // whole periods, each drawn
  EXPECT_EQ(masses.size(), 30u);
  // Off, nothing is drawn: the configured robot and sensor.
  Simulator plain(arena(), SimConfig{});
  plain.reset(seeded(3));
  EXPECT_EQ(plain.perturbation().mass, SimConfig{}.robot.chassis_mass);
  EXPECT_EQ(plain.perturbation().latency, 0);
  EXPECT_EQ(plain.perturbation().dropout, 0.0);
}

TEST(Perturbation, TheStateLagsByTheLatencyAndDropoutsReadAsNoReturn) {
  SimConfig late = quiet(), now = quiet();
  late.perturb.enabled = now.perturb.enabled = true;
  late.perturb.latency = range(2, 2);
  Simulator a(arena(), late), b(arena(), now);
  a.reset(seeded(1));
  b.reset(seeded(1));
  std::vector<std::vector<float>> on_time{b.observation().sectors};
  for (int i = 0; i < 15; ++i) {
    const Observation& oa = a.step(0.7, 0.4);
    on_time.push_back(b.step(0.7, 0.4).sectors);
    ASSERT_EQ(oa.pose.x, b.observation().pose.x);  // the latency lags the state, not the robot
    EXPECT_EQ(oa.sectors, on_time[std::max(0, static_cast<int>(on_time.size()) - 3)]) << i;
  }
  SimConfig lost = quiet();
  lost.perturb.enabled = true;
  lost.perturb.dropout = range(1.0, 1.0);
  Simulator c(arena(), lost);
  c.reset(seeded(1));
  for (float s : c.step(0.2, 0).sectors) EXPECT_EQ(s, static_cast<float>(lost.lidar.max_range));
}

TEST(Perturbation, AWeakerMotorAndAHeavierChassisAccelerateLess) {
  SimConfig strong = quiet(), weak = quiet();
  strong.perturb.enabled = weak.perturb.enabled = true;
  strong.perturb.torque = range(3.0, 3.0);
  weak.perturb.torque = range(1.0, 1.0);
  weak.perturb.mass = range(14.0, 14.0);
  Simulator a(arena(), strong), b(arena(), weak);
  a.reset(at(-3, 0, 0));
  b.reset(at(-3, 0, 0));
  for (int i = 0; i < 2; ++i) {
    a.step(1.0, 0);
    b.step(1.0, 0);
  }
  EXPECT_GT(a.observation().linear_velocity, b.observation().linear_velocity + 0.1);
  SimConfig bad;
  bad.perturb.mass = range(5.0, 2.0);
  bad.perturb.dropout = range(-0.1, 0.5);
  const auto errors = bad.validate();
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_NE(errors[0].find("perturb/dropout"), std::string::npos) << errors[0];
  EXPECT_NE(errors[1].find("perturb/mass"), std::string::npos) << errors[1];
}
