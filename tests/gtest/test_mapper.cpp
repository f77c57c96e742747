#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <filesystem>
#include <fstream>

#include "drl_nav/mapper/evaluation.h"
#include "drl_nav/mapper/map_io.h"
#include "drl_nav/mapper/mapper.h"
#include "drl_nav/mapper/ndt.h"
#include "drl_nav/mapper/octo.h"

using namespace drl_nav;

namespace {
const std::string kWorlds = std::string(DRL_NAV_SOURCE_DIR) + "/worlds";

GridConfig small() {
  GridConfig g;
  g.initial_size = 4.0;  // +-2 m
  g.grow_margin = 1.0;
  return g;
}

// Recount from the cells, to check the running counters.
std::int64_t countKnown(const Grid& g) {
  std::int64_t n = 0;
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) n += g.value(x, y) != -1;
  return n;
}

PlanarScan scanOf(std::vector<float> ranges) {
  PlanarScan s;
  s.ranges = std::move(ranges);
  s.angle_min = 0.0;
  s.angle_increment = 0.0;  // every beam straight ahead
  s.range_min = 0.1;
  s.range_max = 10.0;
  return s;
}
}  // namespace

TEST(Grid, RayMarksTheWallAndFreesTheWayThere) {
  Grid g(small());
  g.integrate(0.0, 0.0, {1.52}, {0.01}, {1});
  EXPECT_EQ(g.value(g.cellX(1.52), g.cellY(0.01)), 100);
  for (double x = 0.0; x < 1.45; x += 0.05) EXPECT_EQ(g.value(g.cellX(x), g.cellY(0.01)), 0) << x;
  EXPECT_EQ(g.value(g.cellX(1.7), g.cellY(0.01)), -1);  // behind the wall: unknown
  EXPECT_EQ(g.knownCount(), countKnown(g));
  EXPECT_EQ(g.occupiedCount(), 1);
}

TEST(Grid, MaxRangeBeamClearsWithoutMarking) {
  Grid g(small());
  g.integrate(0.0, 0.0, {1.0}, {0.0}, {0});
  EXPECT_EQ(g.occupiedCount(), 0);
  EXPECT_EQ(g.value(g.cellX(1.0), g.cellY(0.0)), 0);
  EXPECT_EQ(g.freeCount(), countKnown(g));
}

TEST(Grid, LogOddsClampBothWays) {
  GridConfig c = small();
  Grid g(c);
  for (int i = 0; i < 50; ++i) g.integrate(0.0, 0.0, {1.0}, {0.0}, {1});
  const int cx = g.cellX(1.0), cy = g.cellY(0.0);
  EXPECT_FLOAT_EQ(g.logOdds(cx, cy), c.clamp_max);
  // Clamped, the cell changes its mind after a bounded number of contrary scans.
  int misses = 0;
  while (g.value(cx, cy) == 100 && misses < 100) g.integrate(0.0, 0.0, {1.5}, {0.0}, {1}), ++misses;
  EXPECT_EQ(misses, static_cast<int>(std::ceil((c.clamp_max - c.occupied_above) / -c.miss)));
  for (int i = 0; i < 50; ++i) g.integrate(0.0, 0.0, {1.5}, {0.0}, {1});
  EXPECT_FLOAT_EQ(g.logOdds(cx, cy), c.clamp_min);
}

TEST(Grid, OneUpdatePerCellPerScanAndHitsWin) {
  Grid g(small());
  // Two beams end in the same cell; a third grazes it on its way further out.
  g.integrate(0.0, 0.0, {1.01, 1.02, 1.6}, {0.01, 0.02, 0.02}, {1, 1, 1});
  EXPECT_FLOAT_EQ(g.logOdds(g.cellX(1.01), g.cellY(0.01)), g.config().hit);
  EXPECT_EQ(g.value(g.cellX(1.01), g.cellY(0.01)), 100);
}

TEST(Grid, GrowingKeepsCellsAndCounts) {
  Grid g(small());
  g.integrate(0.0, 0.0, {1.5, 0.0}, {0.0, 1.5}, {1, 1});
  const std::int64_t known = g.knownCount();
  const int w = g.width();
  g.include(-7.3, 5.2);  // far outside +-2 m
  EXPECT_GT(g.width(), w);
  EXPECT_EQ(g.knownCount(), known);  // growth is neither gain nor loss
  EXPECT_EQ(countKnown(g), known);
  EXPECT_EQ(g.value(g.cellX(1.5), g.cellY(0.0)), 100);
  EXPECT_TRUE(g.inside(g.cellX(-7.3), g.cellY(5.2)));
  // A scan that reaches beyond the bounds grows the grid by itself.
  g.integrate(0.0, 0.0, {9.0}, {-9.0}, {1});
  EXPECT_EQ(g.value(g.cellX(9.0), g.cellY(-9.0)), 100);
  EXPECT_EQ(g.knownCount(), countKnown(g));
}

TEST(Grid, ValidationNamesTheValue) {
  GridConfig c;
  c.resolution = 0;
  c.miss = 0.3f;
  const auto e = c.validate();
  ASSERT_EQ(e.size(), 2u);
  EXPECT_NE(e[0].find("resolution"), std::string::npos);
  EXPECT_NE(e[1].find("miss"), std::string::npos);
}

TEST(Mapper, BadReadingsAreCountedAndNeverWritten) {
  MapperConfig c;
  c.grid = small();
  Mapper m(c);
  const auto u = m.update(scanOf({NAN, -INFINITY, 0.05f, 12.0f}), Pose2D{}, Pose2D{});
  EXPECT_EQ(u.invalid_readings, 4);
  EXPECT_EQ(u.known, 0);
  EXPECT_EQ(u.gain, 0);
  // +inf means nothing within range (REP 117): it frees the beam and marks nothing.
  const auto v = m.update(scanOf({INFINITY}), Pose2D{}, Pose2D{});
  EXPECT_EQ(v.invalid_readings, 0);
  EXPECT_EQ(v.occupied, 0);
  EXPECT_GT(v.gain, 150);  // 10 m of 5 cm cells
  EXPECT_EQ(v.gain, v.known);
}

TEST(Mapper, AnOdometryJumpStartsANewMap) {
  MapperConfig c;
  c.grid = small();
  Mapper m(c);
  m.update(scanOf({1.5f}), Pose2D{}, Pose2D{});
  const auto u = m.update(scanOf({1.5f}), Pose2D{0.05, 0, 0}, Pose2D{});
  EXPECT_FALSE(u.restarted);
  const auto v = m.update(scanOf({1.5f}), Pose2D{-5.0, 3.0, 1.0}, Pose2D{});  // re-placed
  EXPECT_TRUE(v.restarted);
  EXPECT_EQ(v.gain, v.known);  // everything is new again
  EXPECT_DOUBLE_EQ(m.pose().x, -5.0);
}

namespace {
// An L of walls seen from the origin: into the map, and as the scan (px, py) in the base frame.
void lOfWalls(NdtMap& map, std::vector<double>& px, std::vector<double>& py) {
  for (double t = -2.0; t <= 2.0; t += 0.02) {
    map.add(3.0, t), px.push_back(3.0), py.push_back(t);
    map.add(t + 1.0, 2.5), px.push_back(t + 1.0), py.push_back(2.5);
  }
}
}  // namespace

TEST(Ndt, MatchRecoversADisplacedPose) {
  // The matcher starts 8 cm and 3 degrees off.
  NdtMap map(NdtConfig{});
  std::vector<double> px, py;
  lOfWalls(map, px, py);
  int used = 0;
  const Pose2D est = map.match(px, py, Pose2D{0.06, -0.05, 0.05}, &used);
  EXPECT_NEAR(est.x, 0.0, 0.005);
  EXPECT_NEAR(est.y, 0.0, 0.005);
  EXPECT_NEAR(est.yaw, 0.0, 0.002);
  EXPECT_GT(used, 300);
}

TEST(Ndt, AScanSpreadTooWideForTheCellTableMatchesTheSame) {
  // A far return with no distribution of its own adds nothing to the match, but spreads the scan over
  // 300 m, past what the per-match cell table covers: the plain lookups must give the same pose.
  NdtMap map(NdtConfig{});
  std::vector<double> px, py;
  lOfWalls(map, px, py);
  int used = 0, used_wide = 0;
  const Pose2D start{0.06, -0.05, 0.05};
  const Pose2D est = map.match(px, py, start, &used);
  px.push_back(300.0), py.push_back(300.0);
  const Pose2D wide = map.match(px, py, start, &used_wide);
  EXPECT_EQ(est.x, wide.x);
  EXPECT_EQ(est.y, wide.y);
  EXPECT_EQ(est.yaw, wide.yaw);
  EXPECT_EQ(used, used_wide);
}

TEST(MapIo, SavesMapSaverFilesAndRefusesUnwritablePaths) {
  Grid g(small());
  g.integrate(0.0, 0.0, {1.5}, {0.0}, {1});
  const std::string prefix = testing::TempDir() + "drl_nav_map";
  std::string error;
  ASSERT_TRUE(saveMapPgm(g, prefix, &error)) << error;
  std::ifstream pgm(prefix + ".pgm", std::ios::binary);
  std::string magic;
  pgm >> magic;
  EXPECT_EQ(magic, "P5");
  std::ifstream yaml(prefix + ".yaml");
  std::string text((std::istreambuf_iterator<char>(yaml)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("image: drl_nav_map.pgm"), std::string::npos);
  EXPECT_NE(text.find("resolution: 0.05"), std::string::npos);
  EXPECT_FALSE(saveMapPgm(g, "/nonexistent/dir/map", &error));
  EXPECT_NE(error.find("/nonexistent/dir/map"), std::string::npos);
  EXPECT_EQ(g.occupiedCount(), 1);  // the map is intact
}

TEST(MapIo, SavesOnlyInsideTheSaveFolderAndNeverOverAFileUnlessAsked) {
  namespace fs = std::filesystem;
  const fs::path root = fs::path(testing::TempDir()) / "drl_nav_saves";
  fs::remove_all(root);
  fs::create_directories(root / "sub");
  EXPECT_EQ(savePathInside(root.string(), "map", {".pgm"}, false), (root / "map").string());
  EXPECT_EQ(savePathInside(root.string(), (root / "sub/x.bt").string(), {""}, false), (root / "sub/x.bt").string());
  std::ofstream((root / "map.pgm").string()) << "P5";
  auto refusal = [&](const std::string& path, bool overwrite) {
    try {
      savePathInside(root.string(), path, {".pgm", ".yaml"}, overwrite);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(refusal("map", false).find("map.pgm exists"), std::string::npos);
  EXPECT_EQ(refusal("map", true), "");
  for (const std::string path : {"../escape", "/etc/passwd", "sub/../../escape", ""})
    EXPECT_NE(refusal(path, true), "") << path;
  EXPECT_NE(refusal("/etc/passwd", true).find("lies outside save_dir"), std::string::npos);
  fs::create_directory_symlink("/tmp", root / "link");  // a link out of the folder is outside it too
  EXPECT_NE(refusal("link/x", true).find("lies outside"), std::string::npos);
  fs::remove_all(root);
}

TEST(OctoMap, InsertSaveAndReadBack) {
  OctoMapper octo(OctoConfig{});
  std::vector<Vec3> wall;
  for (double y = -1.0; y <= 1.0; y += 0.05)
    for (double z = -0.3; z <= 0.5; z += 0.05) wall.emplace_back(2.0, y, z);
  octo.insert(wall, Transform::planar(0, 0, 0, 0.32));
  EXPECT_GT(octo.leafCount(), 100u);
  const auto proj = octo.project();
  int occupied = 0;
  for (auto c : proj.cells) occupied += c == 100;
  EXPECT_GT(occupied, 15);  // the wall's footprint, 2 m long at 0.1 m
  const std::string path = testing::TempDir() + "drl_nav_test.bt";
  std::string error;
  ASSERT_TRUE(octo.saveBinary(path, &error)) << error;
  octomap::OcTree back(0.1);
  ASSERT_TRUE(back.readBinary(path));
  EXPECT_GT(back.getNumLeafNodes(), 0u);
  EXPECT_FALSE(octo.saveBinary("/nonexistent/dir/x.bt", &error));
  EXPECT_NE(error.find("/nonexistent/dir/x.bt"), std::string::npos);
  EXPECT_EQ(octo.leafCount() > 100u, true);
}

// The accuracy goals, on the scripted drive through the cluttered world
// with the simulator's default odometry noise.
TEST(MapperAccuracy, ScriptedClutteredDrive) {
  SimConfig sim;
  const World world = loadWorld(kWorlds + "/cluttered.sdf", sim.robot.radius);
  const DriveReport r = scriptedDrive(world, sim, MapperConfig{}, clutteredLoop());
  EXPECT_EQ(r.waypoints_reached, static_cast<int>(clutteredLoop().waypoints.size()));
  EXPECT_EQ(r.collisions, 0);
  EXPECT_GT(r.steps * sim.control_period, 50.0);
  EXPECT_LE(r.slam_rmse_m, 0.05);
  EXPECT_LE(r.slam_rmse_deg, 1.0);
  EXPECT_GE(r.odom_rmse_m, 5 * r.slam_rmse_m);
  EXPECT_GE(r.map.f1, 0.9);
  // Without the matcher the same drive maps at the odometry pose: clearly worse.
  MapperConfig blind;
  blind.matcher.enabled = false;
  const DriveReport b = scriptedDrive(world, sim, blind, clutteredLoop());
  EXPECT_NEAR(b.slam_rmse_m, b.odom_rmse_m, 1e-9);
  EXPECT_LT(b.map.f1, r.map.f1);
  // Same seed, same actions: the same gain sequence.
  const DriveReport again = scriptedDrive(world, sim, MapperConfig{}, clutteredLoop());
  EXPECT_EQ(again.gains, r.gains);
}
