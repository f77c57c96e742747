#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <deque>
#include <fstream>
#include <map>
#include <set>

#include "drl_nav/sim/episodes.h"
#include "drl_nav/sim/world.h"

using namespace drl_nav;

namespace {
const std::string kWorlds = std::string(DRL_NAV_SOURCE_DIR) + "/worlds";

std::string sdfWorld(const std::string& body) {
  return "<?xml version='1.0'?><sdf version='1.6'><world name='t'>" + body + "</world></sdf>";
}

std::string boxModel(const std::string& name, const std::string& model_pose, const std::string& link_pose,
                     const std::string& geometry = "<box><size>1 2 0.5</size></box>") {
  return "<model name='" + name + "'><static>true</static><pose>" + model_pose + "</pose><link name='link'><pose>" +
         link_pose + "</pose><collision name='c'><geometry>" + geometry + "</geometry></collision></link></model>";
}

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

// Expects `fn` to throw a WorldError whose message contains every fragment.
template <typename F>
void expectWorldError(F fn, std::initializer_list<std::string> fragments) {
  try {
    fn();
    FAIL() << "no WorldError";
  } catch (const WorldError& e) {
    for (const auto& f : fragments) EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what();
  }
}
}  // namespace

TEST(World, ComposesModelAndLinkPosesAsGazebo) {
  const World w = loadWorldFromString(sdfWorld(boxModel("b", "1 2 0 0 0 1.5707963", "0.5 0 0.25 0 0 0")), "mem");
  ASSERT_EQ(w.obstacles.size(), 1u);
  const Obstacle& o = w.obstacles[0];
  EXPECT_NEAR(o.pose.p.x, 1.0, 1e-6);
  EXPECT_NEAR(o.pose.p.y, 2.5, 1e-6);
  EXPECT_NEAR(o.pose.p.z, 0.25, 1e-6);
  EXPECT_NEAR(o.pose.R.yaw(), M_PI / 2, 1e-6);
  EXPECT_EQ(o.name, "b::link::c");
  EXPECT_EQ(o.model, "b");
}

TEST(World, NestedModelsCompose) {
  const std::string inner = boxModel("inner", "1 0 0 0 0 0", "0 0 0.5 0 0 0");
  const std::string outer = "<model name='outer'><static>true</static><pose>0 0 0 0 0 3.14159265</pose>" + inner +
                            "</model>";
  const World w = loadWorldFromString(sdfWorld(outer), "mem");
  ASSERT_EQ(w.obstacles.size(), 1u);
  EXPECT_NEAR(w.obstacles[0].pose.p.x, -1.0, 1e-6);
  EXPECT_EQ(w.obstacles[0].name, "outer::inner::link::c");
}

TEST(World, CylindersAndIgnoredContent) {
  const std::string body =
      "<light type='directional' name='sun'><direction>0 0 -1</direction></light>" +
      boxModel("pole", "0 0 0 0 0 0", "0 0 1 0 0 0", "<cylinder><radius>0.3</radius><length>2</length></cylinder>") +
      boxModel("statue", "3 0 0 0 0 0", "0 0 0 0 0 0", "<mesh><uri>file:///nowhere.dae</uri></mesh>") +
      boxModel("floor", "0 0 0 0 0 0", "0 0 0 0 0 0", "<plane><normal>0 0 1</normal><size>10 10</size></plane>");
  const World w = loadWorldFromString(sdfWorld(body), "mem");
  ASSERT_EQ(w.obstacles.size(), 1u);
  EXPECT_EQ(w.obstacles[0].type, ShapeType::Cylinder);
  EXPECT_DOUBLE_EQ(w.obstacles[0].size.x, 0.3);
  ASSERT_EQ(w.warnings.size(), 1u);
  EXPECT_NE(w.warnings[0].find("statue"), std::string::npos);
  EXPECT_NE(w.warnings[0].find("mesh"), std::string::npos);
}

TEST(World, MalformedFilesNameTheFile) {
  const std::string broken = writeTemp("broken.sdf", "<sdf version='1.6'><world name='x'><model name='m'>");
  expectWorldError([&] { loadWorld(broken, 0.3); }, {"broken.sdf"});
  const std::string bad_size = writeTemp(
      "bad_size.sdf", sdfWorld(boxModel("flat", "0 0 0 0 0 0", "0 0 0 0 0 0", "<box><size>1 0 1</size></box>")));
  expectWorldError([&] { loadWorld(bad_size, 0.3); }, {"bad_size.sdf", "flat::link::c"});
  const std::string missing_include =
      writeTemp("include.sdf", sdfWorld("<include><uri>model://no_such_model</uri></include>"));
  expectWorldError([&] { loadWorld(missing_include, 0.3); }, {"include.sdf", "no_such_model"});
  const std::string model_only = writeTemp("model_only.sdf", "<sdf version='1.6'>" + boxModel("m", "0 0 0 0 0 0", "0 0 0 0 0 0") + "</sdf>");
  expectWorldError([&] { loadWorld(model_only, 0.3); }, {"model_only.sdf", "no <world>"});
  expectWorldError([&] { loadWorld("/nonexistent/w.sdf", 0.3); }, {"/nonexistent/w.sdf"});
}

TEST(World, UnknownNameListsShippedWorlds) {
  expectWorldError([&] { resolveWorldPath("nowhere", kWorlds); }, {"nowhere", "cluttered", "sparse", "train"});
  EXPECT_EQ(resolveWorldPath("sparse", kWorlds), kWorlds + "/sparse.sdf");
}

TEST(World, EpisodeInsideObstacleIsRefused) {
  const std::string dir = testing::TempDir();
  writeTemp("boxed.sdf", sdfWorld(boxModel("crate", "2 0 0 0 0 0", "0 0 0.25 0 0 0")));
  writeTemp("boxed.episodes.yaml", "- {start: [-3, 0, 0], goal: [4, 4]}\n- {start: [0, 0, 0], goal: [2.2, 0.1]}\n");
  expectWorldError([&] { loadWorld(dir + "boxed.sdf", 0.3); },
                   {"boxed.episodes.yaml", "episode 1", "goal", "crate::link::c"});
}

TEST(World, MalformedEpisodesNameTheField) {
  const std::string dir = testing::TempDir();
  writeTemp("e.sdf", sdfWorld(boxModel("crate", "2 0 0 0 0 0", "0 0 0.25 0 0 0")));
  writeTemp("e.episodes.yaml", "- {start: [-3, 0], goal: [4, 4]}\n");
  expectWorldError([&] { loadWorld(dir + "e.sdf", 0.3); }, {"e.episodes.yaml", "episode 0", "start"});
  writeTemp("e.episodes.yaml", "- {start: [-3, 0, 0], goal: [four, 4]}\n");
  expectWorldError([&] { loadWorld(dir + "e.sdf", 0.3); }, {"episode 0 goal x"});
  writeTemp("e.episodes.yaml", "- {start: [-3, 0, 0], goal: [4, 4]\n");
  expectWorldError([&] { loadWorld(dir + "e.sdf", 0.3); }, {"e.episodes.yaml", "YAML"});
}

TEST(World, RandomizerPluginIsParsedAndChecked) {
  const std::string plugin =
      "<plugin name='drl_nav_randomizer' filename='x'><model_prefix>rb</model_prefix><region>-5 -5 5 5</region>"
      "</plugin>";
  const World w = loadWorldFromString(
      sdfWorld(plugin + boxModel("rb_1", "1 1 0 0 0 0", "0 0 0.25 0 0 0") + boxModel("wall", "4 0 0 0 0 0", "0 0 0.25 0 0 0")),
      "mem");
  EXPECT_TRUE(w.randomizer.enabled);
  EXPECT_DOUBLE_EQ(w.randomizer.xmax, 5.0);
  EXPECT_TRUE(w.obstacles[0].movable);
  EXPECT_FALSE(w.obstacles[1].movable);
  expectWorldError(
      [&] {
        loadWorldFromString(sdfWorld("<plugin name='drl_nav_randomizer' filename='x'><model_prefix>rb</model_prefix>"
                                     "<region>5 5 -5</region></plugin>" +
                                     boxModel("rb_1", "1 1 0 0 0 0", "0 0 0.25 0 0 0")),
                            "mem");
      },
      {"mem", "region"});
}

TEST(World, RandomizerPartitionsAreParsedAndChecked) {
  // A partition is the model's origin (its door) between walls; each refusal names what is wrong.
  auto plugin = [](const std::string& extra) {
    return "<plugin name='drl_nav_randomizer' filename='x'><model_prefix>rb</model_prefix><region>-5 -5 5 5</region>" +
           extra + "</plugin>" + boxModel("rb_1", "1 1 0 0 0 0", "0 0 0.25 0 0 0");
  };
  const std::string partitions = "<partition_prefix>door</partition_prefix><partition_slide>3</partition_slide>"
                                 "<partition_shift>1</partition_shift>";
  const std::string along = boxModel("door_a", "0 2 0 0 0 0", "-3 0 0.25 0 0 0");
  const World w = loadWorldFromString(sdfWorld(plugin(partitions) + along), "mem");
  EXPECT_EQ(w.randomizer.partition_prefix, "door");
  EXPECT_DOUBLE_EQ(w.randomizer.partition_slide, 3.0);
  EXPECT_DOUBLE_EQ(w.randomizer.partition_shift, 1.0);
  ASSERT_EQ(w.obstacles.size(), 2u);
  EXPECT_TRUE(w.obstacles[1].movable);
  EXPECT_DOUBLE_EQ(w.obstacles[1].model_y, 2.0);
  expectWorldError([&] { loadWorldFromString(sdfWorld(plugin(partitions)), "mem"); }, {"mem", "'door'"});
  expectWorldError(
      [&] {
        loadWorldFromString(sdfWorld(plugin("<partition_prefix>door</partition_prefix><partition_slide>3"
                                            "</partition_slide>") + along), "mem");
      },
      {"mem", "partition_shift"});
  expectWorldError(
      [&] {
        loadWorldFromString(sdfWorld(plugin("<partition_prefix>door</partition_prefix><partition_slide>-1"
                                            "</partition_slide><partition_shift>1</partition_shift>") + along),
                            "mem");
      },
      {"partition_slide", ">= 0"});
  expectWorldError(
      [&] {
        loadWorldFromString(sdfWorld(plugin("<partition_prefix>rb_</partition_prefix><partition_slide>3"
                                            "</partition_slide><partition_shift>1</partition_shift>") + along),
                            "mem");
      },
      {"partition_prefix", "prefixes of one another"});
  // Two partitions across each other would cut the world into four parts that two doors cannot all join.
  expectWorldError(
      [&] {
        loadWorldFromString(
            sdfWorld(plugin(partitions) + along + boxModel("door_b", "2 0 0 0 0 1.5707963", "-3 0 0.25 0 0 0")),
            "mem");
      },
      {"door_b", "not parallel"});
}

namespace {
constexpr double kRes = 0.05, kLo = -10.0;
constexpr int kCells = 400;

// Cells whose centre keeps `radius` from every obstacle.
std::vector<char> freeRaster(const World& w, double radius) {
  std::vector<char> free(kCells * kCells);
  for (int r = 0; r < kCells; ++r)
    for (int c = 0; c < kCells; ++c)
      free[r * kCells + c] = w.clearance(kLo + kRes * (c + 0.5), kLo + kRes * (r + 0.5)) >= radius;
  return free;
}

// Breadth-first search from start to goal over the free cells.
bool reachable(const std::vector<char>& free, const Episode& e) {
  const double res = kRes, lo = kLo;
  const int n = kCells;
  auto cell = [&](double x, double y) { return int((y - lo) / res) * n + int((x - lo) / res); };
  const int start = cell(e.start_x, e.start_y), goal = cell(e.goal_x, e.goal_y);
  std::vector<char> seen(n * n, 0);
  std::deque<int> q{start};
  seen[start] = 1;
  while (!q.empty()) {
    const int k = q.front();
    q.pop_front();
    if (k == goal) return true;
    const int r = k / n, c = k % n;
    const int next[4][2] = {{r + 1, c}, {r - 1, c}, {r, c + 1}, {r, c - 1}};
    for (const auto& rc : next) {
      if (rc[0] < 0 || rc[0] >= n || rc[1] < 0 || rc[1] >= n) continue;
      const int j = rc[0] * n + rc[1];
      if (free[j] && !seen[j]) seen[j] = 1, q.push_back(j);
    }
  }
  return false;
}
}  // namespace

TEST(World, ShippedWorldsLoadWithReachableEpisodes) {
  for (const char* name : {"sparse", "cluttered", "validation", "validation_open", "validation_dynamic",
                           "validation_crowd", "sparse_dynamic", "crowd", "corridors", "validation_corridors",
                           "validation_traps", "low_obstacles", "validation_low", "validation_cluttered"}) {
    const World w = loadWorld(resolveWorldPath(name, kWorlds), 0.3);
    const bool test_world = std::string(name).rfind("validation", 0) != 0;
    EXPECT_EQ(w.episodes.size(), test_world ? 64u : 32u) << name;
    EXPECT_TRUE(w.warnings.empty()) << name;
    const auto b = w.bounds();
    EXPECT_NEAR(b[0], -10.2, 1e-3);
    EXPECT_NEAR(b[3], 10.2, 1e-3);
    const auto free = freeRaster(w, 0.3);
    for (std::size_t i = 0; i < w.episodes.size(); ++i) EXPECT_TRUE(reachable(free, w.episodes[i])) << name << " " << i;
  }
  const World sparse = loadWorld(kWorlds + "/sparse.sdf", 0.3);
  const World cluttered = loadWorld(kWorlds + "/cluttered.sdf", 0.3);
  EXPECT_GT(cluttered.obstacles.size(), 3 * sparse.obstacles.size());
  auto movables = [](const World& w) {
    return std::count_if(w.obstacles.begin(), w.obstacles.end(), [](const Obstacle& o) { return o.movable; });
  };
  const World train = loadWorld(kWorlds + "/train.sdf", 0.3);
  EXPECT_TRUE(train.randomizer.enabled);
  EXPECT_GE(movables(train), 8);
  // The cluttered training world re-places walls as well as boxes, and more of them than train does.
  const World train_clutter = loadWorld(resolveWorldPath("train_clutter", kWorlds), 0.3);
  EXPECT_TRUE(train_clutter.randomizer.enabled);
  EXPECT_TRUE(train_clutter.warnings.empty());
  EXPECT_EQ(train_clutter.episodes.size(), 32u);
  EXPECT_GE(movables(train_clutter), 2 * movables(train));
  EXPECT_TRUE(std::any_of(train_clutter.obstacles.begin(), train_clutter.obstacles.end(), [](const Obstacle& o) {
    return o.movable && o.model.rfind("random_box_wall", 0) == 0;
  }));
  // The training world with doors: train's random boxes, and a fixed partition of three walls with
  // the two 1 m doors between them.
  const World train_doors = loadWorld(resolveWorldPath("train_doors", kWorlds), 0.3);
  EXPECT_TRUE(train_doors.randomizer.enabled);
  EXPECT_TRUE(train_doors.warnings.empty());
  EXPECT_EQ(train_doors.episodes.size(), 32u);
  EXPECT_EQ(movables(train_doors), movables(train));
  EXPECT_EQ(std::count_if(train_doors.obstacles.begin(), train_doors.obstacles.end(), [](const Obstacle& o) {
              return !o.movable && o.model.rfind("partition", 0) == 0;
            }), 3);
  // train_doors_near is train_doors with its boxes let nearer the starts and goals: the same obstacles,
  // a smaller randomizer clearance.
  const World near = loadWorld(resolveWorldPath("train_doors_near", kWorlds), 0.3);
  EXPECT_TRUE(near.warnings.empty());
  EXPECT_EQ(near.episodes.size(), 32u);
  ASSERT_EQ(near.obstacles.size(), train_doors.obstacles.size());
  for (std::size_t i = 0; i < near.obstacles.size(); ++i) {
    EXPECT_EQ(near.obstacles[i].model, train_doors.obstacles[i].model);
    EXPECT_EQ(near.obstacles[i].movable, train_doors.obstacles[i].movable);
  }
  ASSERT_TRUE(near.randomizer.enabled);
  EXPECT_DOUBLE_EQ(near.randomizer.clearance, 0.15);
  EXPECT_DOUBLE_EQ(train_doors.randomizer.clearance, 0.6);
  // In the older training worlds a re-placed model's origin is its first collision's centre (a box's, a table
  // top's) to the last bit: the randomiser measures its room about that origin, so every one of them is drawn
  // where it always was, and the grids trained there stay reproducible.
  for (const char* name : {"train", "train_clutter", "train_doors", "train_doors_near", "train_dynamic", "train_low"}) {
    const World w = loadWorld(resolveWorldPath(name, kWorlds), 0.3);
    std::set<std::string> seen;
    for (const Obstacle& o : w.obstacles) {
      if (!o.movable || !seen.insert(o.model).second) continue;
      EXPECT_EQ(o.model_x, o.pose.p.x) << name << " " << o.name;
      EXPECT_EQ(o.model_y, o.pose.p.y) << name << " " << o.name;
    }
    EXPECT_FALSE(seen.empty()) << name;
  }
  // train_structures: the corridor worlds' traps, pockets and corridors as re-placed models of two or three
  // walls each, whose origin lies between the walls, none of which stands on it.
  const World structures = loadWorld(resolveWorldPath("train_structures", kWorlds), 0.3);
  EXPECT_TRUE(structures.randomizer.enabled);
  EXPECT_TRUE(structures.warnings.empty());
  EXPECT_EQ(structures.episodes.size(), 32u);
  std::map<std::string, int> walls;
  for (const Obstacle& o : structures.obstacles) {
    if (!o.movable || o.model.rfind("random_box_structure", 0) != 0) continue;
    ++walls[o.model];
    EXPECT_GT(std::hypot(o.pose.p.x - o.model_x, o.pose.p.y - o.model_y), 0.5) << o.name;
  }
  EXPECT_EQ(walls.size(), 6u);
  for (const auto& [model, count] : walls) EXPECT_GE(count, 2) << model;
  // train_partitions: train_structures' kinds and two partitions, each two walls in line with a 1.0-1.3 m door at
  // the model's origin between them.
  const World partitions = loadWorld(resolveWorldPath("train_partitions", kWorlds), 0.3);
  EXPECT_TRUE(partitions.warnings.empty());
  EXPECT_EQ(partitions.episodes.size(), 32u);
  EXPECT_EQ(partitions.randomizer.partition_prefix, "random_partition");
  std::map<std::string, std::vector<const Obstacle*>> doors;
  for (const Obstacle& o : partitions.obstacles)
    if (o.model.rfind("random_partition", 0) == 0) doors[o.model].push_back(&o);
  ASSERT_EQ(doors.size(), 2u);
  for (const auto& [model, parts] : doors) {
    ASSERT_EQ(parts.size(), 2u) << model;
    for (const Obstacle* o : parts) {
      EXPECT_TRUE(o->movable) << o->name;
      EXPECT_GE(2 * o->planarDistance(o->model_x, o->model_y), 1.0 - 1e-9) << o->name;
      EXPECT_LE(2 * o->planarDistance(o->model_x, o->model_y), 1.3 + 1e-9) << o->name;
    }
  }
}

TEST(World, ShippedWorldsWithMovers) {
  auto groups = [](const char* name) { return loadWorld(resolveWorldPath(name, kWorlds), 0.3); };
  // sparse_dynamic is sparse with movers: the same obstacles and the same 64 episodes.
  const World sparse = groups("sparse"), dynamic = groups("sparse_dynamic");
  EXPECT_FALSE(sparse.hasMovers());
  ASSERT_EQ(dynamic.obstacles.size(), sparse.obstacles.size());
  ASSERT_EQ(dynamic.episodes.size(), 64u);
  for (std::size_t i = 0; i < 64; ++i) {
    EXPECT_EQ(dynamic.episodes[i].start_x, sparse.episodes[i].start_x);
    EXPECT_EQ(dynamic.episodes[i].goal_y, sparse.episodes[i].goal_y);
  }
  ASSERT_EQ(dynamic.mover_groups.size(), 1u);
  EXPECT_EQ(dynamic.mover_groups[0].count_max, 8);
  EXPECT_EQ(dynamic.mover_groups[0].behaviours.size(), 3u);
  // crowd: 10 to 20 pedestrians up to 1 m/s, and two actors crossing.
  const World crowd = groups("crowd");
  ASSERT_EQ(crowd.mover_groups.size(), 1u);
  const MoverGroup& g = crowd.mover_groups[0];
  EXPECT_EQ(g.count_min, 10);
  EXPECT_EQ(g.count_max, 20);
  EXPECT_DOUBLE_EQ(g.speed_max, 1.0);
  EXPECT_EQ(g.behaviours, std::vector<MoverBehaviour>{MoverBehaviour::Pedestrian});
  EXPECT_EQ(crowd.actors.size(), 2u);
  EXPECT_EQ(crowd.episodes.size(), 64u);
  // The training world: train_doors_near's obstacles and boxes, movers of every behaviour, and an actor.
  const World train = groups("train_dynamic"), near = groups("train_doors_near");
  EXPECT_TRUE(train.warnings.empty());
  EXPECT_EQ(train.obstacles.size(), near.obstacles.size());
  EXPECT_TRUE(train.randomizer.enabled);
  EXPECT_EQ(train.actors.size(), 1u);
  EXPECT_EQ(train.mover_groups[0].behaviours.size(), 3u);
  for (const char* name : {"validation_dynamic", "validation_crowd"}) EXPECT_TRUE(groups(name).hasMovers()) << name;
}

TEST(World, ShippedWorldsWithObstaclesBelowTheScanPlane) {
  // The scan plane lies 0.32 m up; the chassis' underside 0.07 m: these obstacles are hit but not scanned.
  auto low = [](const World& w) {
    return std::count_if(w.obstacles.begin(), w.obstacles.end(), [](const Obstacle& o) {
      return o.pose.p.z + 0.5 * o.size.z < 0.32 && o.pose.p.z + 0.5 * o.size.z >= 0.12;
    });
  };
  for (const char* name : {"low_obstacles", "validation_low"}) EXPECT_EQ(low(loadWorld(resolveWorldPath(name, kWorlds), 0.3)), 14) << name;
  const World train = loadWorld(resolveWorldPath("train_low", kWorlds), 0.3);
  EXPECT_TRUE(train.randomizer.enabled);
  EXPECT_EQ(low(train), 8);
  EXPECT_TRUE(std::all_of(train.obstacles.begin(), train.obstacles.end(), [](const Obstacle& o) {
    return o.model.rfind("random_box_low", 0) != 0 || o.movable;
  }));
  // And tables whose top lies above the scan plane and below the sensor's top (0.356 m): the scan passes under
  // it, the robot does not. Each model is a top and four legs, the training world's re-placed as one.
  auto tops = [](const World& w) {
    return std::count_if(w.obstacles.begin(), w.obstacles.end(), [](const Obstacle& o) {
      const double under = o.pose.p.z - 0.5 * o.size.z;
      return o.name.size() > 5 && o.name.compare(o.name.size() - 5, 5, "::top") == 0 && under > 0.32 && under < 0.356;
    });
  };
  for (const char* name : {"low_obstacles", "validation_low"}) EXPECT_EQ(tops(loadWorld(resolveWorldPath(name, kWorlds), 0.3)), 6) << name;
  EXPECT_EQ(tops(train), 4);
  const auto legs = std::count_if(train.obstacles.begin(), train.obstacles.end(), [](const Obstacle& o) {
    return o.model.rfind("random_box_table", 0) == 0 && o.type == ShapeType::Cylinder && o.movable;
  });
  EXPECT_EQ(legs, 16);
}

// make_episodes on two rooms 5 m x 6 m, side by side, the partition between them at x = 0 with a door of
// `door` m (0: none) centred at y = 0.
namespace {
World twoRooms(double door) {
  std::string body = boxModel("north", "0 3.1 0 0 0 0", "0 0 0.5 0 0 0", "<box><size>10.4 0.2 1</size></box>") +
                     boxModel("south", "0 -3.1 0 0 0 0", "0 0 0.5 0 0 0", "<box><size>10.4 0.2 1</size></box>") +
                     boxModel("west", "-5.1 0 0 0 0 0", "0 0 0.5 0 0 0", "<box><size>0.2 6.4 1</size></box>") +
                     boxModel("east", "5.1 0 0 0 0 0", "0 0 0.5 0 0 0", "<box><size>0.2 6.4 1</size></box>");
  const double half = (6.0 - door) / 2.0;  // each leaf of the partition
  body += boxModel("leaf_n", "0 " + std::to_string(3.0 - half / 2) + " 0 0 0 0", "0 0 0.5 0 0 0",
                   "<box><size>0.2 " + std::to_string(half) + " 1</size></box>");
  body += boxModel("leaf_s", "0 " + std::to_string(-3.0 + half / 2) + " 0 0 0 0", "0 0 0.5 0 0 0",
                   "<box><size>0.2 " + std::to_string(half) + " 1</size></box>");
  return loadWorldFromString(sdfWorld(body), "two_rooms");
}

int crossings(const std::vector<Episode>& eps) {
  int n = 0;
  for (const auto& e : eps) n += (e.start_x < 0) != (e.goal_x < 0);
  return n;
}
}  // namespace

TEST(MakeEpisodes, GoalsAreReachableFromTheirStartsByTheRobotsDisc) {
  EpisodeDrawConfig c;
  c.count = 40;
  const World closed = twoRooms(0.0), open = twoRooms(1.2);
  const auto shut = drawEpisodes(closed, c);
  ASSERT_EQ(shut.size(), 40u);
  EXPECT_EQ(crossings(shut), 0);  // no way from one room to the other
  EXPECT_GT(crossings(drawEpisodes(open, c)), 5);  // a 1.2 m door lets a 0.6 m disc through
  c.radius = 0.65;
  c.margin = 0.05;
  EXPECT_EQ(crossings(drawEpisodes(open, c)), 0);  // but not a 1.3 m one
  World check = open;
  check.episodes = shut;
  EXPECT_NO_THROW(validateEpisodes(check, 0.3));
}

TEST(MakeEpisodes, TheSeedFixesTheEpisodesAndTheLimitsHold) {
  EpisodeDrawConfig c;
  c.count = 20;
  c.max_path = 6.0;
  c.min_distance = 2.0;
  const World w = twoRooms(1.2);
  const auto a = drawEpisodes(w, c), b = drawEpisodes(w, c);
  c.seed = 1;
  const auto other = drawEpisodes(w, c);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].start_x, b[i].start_x) << i;
  EXPECT_NE(a[0].start_x, other[0].start_x);
  const ReachGrid grid(w, c.radius, c.resolution);
  for (const auto& e : a) {
    EXPECT_GE(std::hypot(e.goal_x - e.start_x, e.goal_y - e.start_y), 2.0 - 0.1);
    const auto d = grid.distancesFrom(grid.cell(e.start_x, e.start_y));
    EXPECT_LE(d[grid.cell(e.goal_x, e.goal_y)], 6.0 + 0.1);
  }
  // What cannot be met is said, naming the world.
  c.min_distance = 30.0;
  c.max_tries = 50;
  expectWorldError([&] { drawEpisodes(w, c); }, {"two_rooms", "0 of 20 episodes"});
  c.count = 0;
  expectWorldError([&] { drawEpisodes(w, c); }, {"count must be >= 1"});
}

TEST(World, IncludesResolveFromGazebosOwnModelFolder) {
  // A model in ~/.gazebo/models, as Gazebo's model database leaves it: found by model:// with no path set.
  const std::string home = testing::TempDir() + "gazebo_home";
  const std::string model = home + "/.gazebo/models/crate";
  ASSERT_EQ(std::system(("mkdir -p " + model).c_str()), 0);
  std::ofstream(model + "/model.config")
      << "<?xml version='1.0'?><model><name>crate</name><version>1.0</version><sdf version='1.6'>model.sdf</sdf>"
         "</model>";
  std::ofstream(model + "/model.sdf") << "<?xml version='1.0'?><sdf version='1.6'>" +
                                             boxModel("crate", "0 0 0 0 0 0", "0 0 0.25 0 0 0") + "</sdf>";
  const std::string world = writeTemp("uses_crate.sdf", sdfWorld("<include><uri>model://crate</uri><name>crate_1</name>"
                                                                 "<pose>2 1 0 0 0 0</pose></include>"));
  const char* saved = std::getenv("HOME");
  const std::string saved_home = saved ? saved : "";
  setenv("HOME", home.c_str(), 1);
  unsetenv("GAZEBO_MODEL_PATH");
  World w;
  EXPECT_NO_THROW(w = loadWorld(world, 0.3));
  if (saved) setenv("HOME", saved_home.c_str(), 1);
  ASSERT_EQ(w.obstacles.size(), 1u);
  EXPECT_NEAR(w.obstacles[0].pose.p.x, 2.0, 1e-9);
  EXPECT_NEAR(w.obstacles[0].pose.p.y, 1.0, 1e-9);
}
