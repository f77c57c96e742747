#include <gtest/gtest.h>

#include "drl_nav/sim/simulator.h"

using namespace drl_nav;

namespace {

// A walled 10 x 10 m square (inner faces at +-5 m) with one pillar, and whatever `extra` adds to the world.
std::string arenaSdf(const std::string& extra) {
  std::string walls;
  const char* rows[][4] = {{"north", "0 5.1", "10.2 0.2", "0"}, {"south", "0 -5.1", "10.2 0.2", "0"},
                           {"east", "5.1 0", "10.2 0.2", "1.5708"}, {"west", "-5.1 0", "10.2 0.2", "1.5708"},
                           {"pillar", "2 2", "0.6 0.6", "0"}};
  for (auto& r : rows)
    walls += std::string("<model name='") + r[0] + "'><static>true</static><pose>" + r[1] + " 0 0 0 " + r[3] +
             "</pose><link name='link'><pose>0 0 0.5 0 0 0</pose><collision name='collision'><geometry><box><size>" +
             r[2] + " 1</size></box></geometry></collision></link></model>";
  return "<?xml version='1.0'?><sdf version='1.6'><world name='arena'>" + walls + extra + "</world></sdf>";
}

// One static model with one collision of `geometry`, its link at `link_pose` in the model.
std::string staticModel(const std::string& name, const std::string& pose, const std::string& link_pose,
                        const std::string& geometry) {
  return "<model name='" + name + "'><static>true</static><pose>" + pose + "</pose><link name='link'><pose>" +
         link_pose + "</pose><collision name='collision'><geometry>" + geometry + "</geometry></collision></link>"
         "</model>";
}

std::string actor(const std::string& name, const std::string& waypoints, const std::string& inside = "") {
  return "<actor name='" + name + "'>" + inside + "<script><loop>true</loop><delay_start>0</delay_start>" +
         "<auto_start>true</auto_start><trajectory id='0' type='walk'>" + waypoints + "</trajectory></script></actor>";
}

std::string waypoint(double t, double x, double y, double yaw = 0) {
  return "<waypoint><time>" + std::to_string(t) + "</time><pose>" + std::to_string(x) + " " + std::to_string(y) +
         " 0 0 0 " + std::to_string(yaw) + "</pose></waypoint>";
}

std::string movers(const std::string& count, const std::string& behaviour, const std::string& speed = "0.3 1.2",
                   const std::string& size = "0.15 0.3") {
  return "<plugin name='drl_nav_movers' filename='drl_nav_movers'><count>" + count +
         "</count><region>-4.8 -4.8 4.8 4.8</region><shape>mixed</shape><size>" + size + "</size><speed>" + speed +
         "</speed><behaviour>" + behaviour + "</behaviour><clearance>0.8</clearance></plugin>";
}

SimConfig quiet() {
  SimConfig c;
  c.lidar.noise_stddev = 0.0;
  c.odom.wheel_noise = 0.0;
  return c;
}

ResetOptions at(double x, double y, double yaw, double gx, double gy, std::uint64_t seed) {
  ResetOptions r;
  r.start = Pose2D{x, y, yaw};
  r.goal = std::array<double, 2>{gx, gy};
  r.seed = seed;
  return r;
}

std::string loadError(const std::string& extra) {
  try {
    loadWorldFromString(arenaSdf(extra), "bad.sdf");
  } catch (const WorldError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Movers, AnActorFollowsItsWaypointsInTime) {
  World w = loadWorldFromString(
      arenaSdf(actor("walker", waypoint(0, -3, -3) + waypoint(4, 1, -3) + waypoint(6, 1, -1, M_PI / 2))), "a.sdf");
  ASSERT_EQ(w.actors.size(), 1u);
  const ActorSpec& a = w.actors[0];
  EXPECT_EQ(a.collision, "walker::collision");  // no collision of its own: the stated cylinder
  EXPECT_DOUBLE_EQ(a.size.x, kActorRadius);
  double x, y, yaw, vx, vy;
  a.at(2.0, x, y, yaw, vx, vy);
  EXPECT_NEAR(x, -1.0, 1e-9);
  EXPECT_NEAR(vx, 1.0, 1e-9);
  a.at(5.0, x, y, yaw, vx, vy);
  EXPECT_NEAR(y, -2.0, 1e-9);
  EXPECT_NEAR(yaw, M_PI / 4, 1e-6);  // the file's yaw has six decimals
  a.at(7.0, x, y, yaw, vx, vy);  // looped: one second into the first leg
  EXPECT_NEAR(x, -2.0, 1e-9);

  Simulator sim(w, quiet());
  sim.reset(at(3, 3.5, 0, 3.5, -3.5, 1));
  for (int i = 0; i < 20; ++i) sim.step(0.0, 0.0);
  const Obstacle& ob = sim.world().obstacles.back();
  EXPECT_TRUE(ob.moving);
  EXPECT_EQ(ob.name, "walker::collision");
  EXPECT_NEAR(ob.pose.p.x, -1.0, 1e-6);  // 2 s of sim time
  EXPECT_NEAR(sim.movers()->states()[0].vx, 1.0, 1e-9);
}

TEST(Movers, BadActorsAndPluginsAreRefusedByFileModelAndElement) {
  EXPECT_NE(loadError("<actor name='lost'><pose>0 0 0 0 0 0</pose></actor>")
                .find("bad.sdf: actor 'lost' has no <script><trajectory>"),
            std::string::npos);
  const std::string through = loadError(actor("ghost", waypoint(0, 0, 2) + waypoint(5, 4, 2)));
  EXPECT_NE(through.find("actor 'ghost': its trajectory from waypoint 0 (0, 2) to 1 (4, 2) passes through obstacle "
                         "'pillar::link::collision'"), std::string::npos) << through;
  for (const char* speed : {"0", "nan", "1 0.5", "fast"}) {
    const std::string e = loadError(movers("3", "bounce", speed));
    EXPECT_NE(e.find("<plugin name=\"drl_nav_movers\"> #0 <speed>'" + std::string(speed) + "'"), std::string::npos)
        << e;
  }
  EXPECT_NE(loadError(movers("3", "dance")).find("<behaviour>'dance': expected bounce, patrol or pedestrian"),
            std::string::npos);
  const std::string crowded = loadError(movers("200", "bounce", "0.5", "0.5"));
  EXPECT_NE(crowded.find("movers of <size> 0.5 m fit in <region>"), std::string::npos) << crowded;
  EXPECT_NE(loadError(movers("2 x", "bounce")).find("<count>'2 x'"), std::string::npos);
}

TEST(Movers, SameSeedSameMoversAndRobotBitForBit) {
  World w = loadWorldFromString(arenaSdf(movers("6 10", "bounce patrol pedestrian")), "m.sdf");
  auto run = [&](std::uint64_t seed) {
    Simulator sim(w, quiet());
    std::vector<double> trace;
    for (int episode = 0; episode < 3; ++episode) {
      sim.reset(at(-4, -4, 0.7, 4, 4, seed + episode));
      for (int i = 0; i < 150; ++i) {
        const Observation& o = sim.step(0.6, 0.3 * std::sin(0.1 * i));
        trace.insert(trace.end(), {o.pose.x, o.pose.y, o.mover_distance});
        for (const auto& m : sim.movers()->states()) trace.insert(trace.end(), {m.x, m.y, m.vx, double(m.active)});
        if (o.collision) break;
      }
    }
    return trace;
  };
  const auto a = run(3), b = run(3), c = run(4);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(Movers, KeepOutOfWallsAndEachOtherAndAwayFromStartAndGoal) {
  World w = loadWorldFromString(arenaSdf(movers("12", "bounce patrol pedestrian")), "m.sdf");
  Simulator sim(w, quiet());
  int moved = 0;
  for (std::uint64_t seed = 0; seed < 4; ++seed) {
    sim.reset(at(-4, -4, 0, 4, 4, seed));
    for (const auto& m : sim.movers()->states()) {
      ASSERT_TRUE(m.active);
      EXPECT_GE(std::hypot(m.x + 4, m.y + 4), m.radius + 0.3 + 0.8);
      EXPECT_GE(std::hypot(m.x - 4, m.y - 4), m.radius + 0.3 + 0.8);
    }
    std::vector<std::array<double, 2>> first;
    for (const auto& m : sim.movers()->states()) first.push_back({m.x, m.y});
    for (int i = 0; i < 300; ++i) {  // 30 s; the robot stays put
      sim.step(0.0, 0.0);
      const auto& s = sim.movers()->states();
      for (std::size_t k = 0; k < s.size(); ++k) {
        // The footprint's bounding circle stays out of the walls and the pillar.
        EXPECT_GE(sim.world().clearance(s[k].x, s[k].y, nullptr, false), s[k].radius) << s[k].name;
        for (std::size_t j = k + 1; j < s.size(); ++j)
          EXPECT_GE(std::hypot(s[k].x - s[j].x, s[k].y - s[j].y), s[k].radius + s[j].radius) << s[k].name;
      }
    }
    for (std::size_t k = 0; k < first.size(); ++k) {
      const auto& m = sim.movers()->states()[k];
      moved += std::hypot(m.x - first[k][0], m.y - first[k][1]) > 0.5;
    }
  }
  EXPECT_GT(moved, 40);  // of 48: nearly all of them get somewhere
}

TEST(Movers, AreSeenByTheScanAndTheirContactIsAMovingCollision) {
  // One actor stands 2 m ahead of the robot for 3 s, then walks through where the robot waits.
  World w = loadWorldFromString(
      arenaSdf(actor("walker", waypoint(0, 0, 2) + waypoint(3, 0, 2) + waypoint(6, 0, -3),
                     "<link name='body'><collision name='torso'><geometry><cylinder><radius>0.3</radius>"
                     "<length>1.6</length></cylinder></geometry></collision></link>")),
      "a.sdf");
  ASSERT_EQ(w.actors[0].collision, "walker::body::torso");
  Simulator sim(w, quiet());
  const Observation& o0 = sim.reset(at(0, 0, M_PI / 2, -4, -4, 0));
  const auto& scan = o0.scan;
  EXPECT_NEAR(scan[scan.size() / 2], 2.0 - 0.3, 0.02);  // straight ahead: the actor's surface
  EXPECT_NEAR(o0.mover_distance, 2.0 - 0.3 - 0.3, 1e-6);
  bool hit = false;
  for (int i = 0; i < 60 && !hit; ++i) {
    const Observation& o = sim.step(0.0, 0.0);
    if (o.collision) {
      hit = true;
      EXPECT_TRUE(o.collision_moving);
      EXPECT_EQ(o.collision_with, "walker::body::torso");
    }
  }
  EXPECT_TRUE(hit);
  // A start on an actor's first position is refused by name.
  try {
    sim.reset(at(0, 2.2, 0, -4, -4, 0));
    FAIL() << "a start on the actor was accepted";
  } catch (const SimError& e) {
    EXPECT_NE(std::string(e.what()).find("of actor 'walker' where it stands at t = 0"), std::string::npos);
  }
}

TEST(CloudState, SeesALowBoxTheScanPlanePassesOver) {
  // A 0.2 m high box 2 m ahead: under the 0.32 m scan plane, inside the cloud state's 0.12-0.5 m band.
  World w = loadWorldFromString(
      arenaSdf(staticModel("low", "0 2 0 0 0 0", "0 0 0.1 0 0 0", "<box><size>1 0.4 0.2</size></box>")), "low.sdf");
  SimConfig scan = quiet(), cloud = quiet();
  cloud.state.source = StateSource::Cloud;
  Simulator a(w, scan), b(w, cloud);
  const Observation &sa = a.reset(at(0, 0, M_PI / 2, -4, -4, 0)), &sb = b.reset(at(0, 0, M_PI / 2, -4, -4, 0));
  const std::size_t ahead = sa.sectors.size() / 2;
  EXPECT_GT(sa.sectors[ahead], 3.0f);                 // the scan sees the north wall beyond it
  EXPECT_NEAR(sb.sectors[ahead], 2.0 - 0.2, 0.05);    // the cloud sees the box's near face
  EXPECT_EQ(sa.scan, sb.scan);                        // the published scan is the same either way
  // Walls read the same in both, within the lowest ring's reach of their foot.
  EXPECT_NEAR(sa.sectors.front(), sb.sectors.front(), 0.05);
  // The floor itself is never an obstacle, whatever the band.
  SimConfig low = cloud;
  low.state.floor = 0.0;
  Simulator c(w, low);
  EXPECT_NEAR(c.reset(at(0, 0, M_PI / 2, -4, -4, 0)).sectors[ahead], 1.8, 0.05);
  low.state.floor = 0.6;
  try {
    Simulator bad(w, low);
    FAIL() << "a floor above the top was accepted";
  } catch (const SimError& e) {
    EXPECT_NE(std::string(e.what()).find("state/floor must be below state/top"), std::string::npos);
  }
}

TEST(CloudState, SeesATableTopTheScanPassesUnderAndTheSensorHitsIt) {
  // A table 2 m ahead, its top from 0.335 to 0.375 m over four legs 0.9 m apart across the robot's way: the
  // chassis (up to 0.27 m) fits under it, the Velodyne (0.32 m, up to 0.356 m on its mast) does not.
  std::string table = "<model name='table'><static>true</static><pose>0 2.2 0 0 0 0</pose><link name='link'>"
                      "<collision name='top'><pose>0 0 0.355 0 0 0</pose><geometry><box><size>1 1 0.04</size></box>"
                      "</geometry></collision>";
  int n = 0;
  for (const char* leg : {"0.45 0.45", "0.45 -0.45", "-0.45 0.45", "-0.45 -0.45"})
    table += "<collision name='leg_" + std::to_string(n++) + "'><pose>" + leg + " 0.1675 0 0 0</pose><geometry><cylinder><radius>"
             "0.025</radius><length>0.335</length></cylinder></geometry></collision>";
  World w = loadWorldFromString(arenaSdf(table + "</link></model>"), "table.sdf");
  SimConfig scan = quiet(), cloud = quiet();
  cloud.state.source = StateSource::Cloud;
  Simulator a(w, scan), b(w, cloud);
  const Observation &sa = a.reset(at(0, 0, M_PI / 2, -4, -4, 0)), &sb = b.reset(at(0, 0, M_PI / 2, -4, -4, 0));
  const std::size_t ahead = sa.sectors.size() / 2;
  EXPECT_GT(sa.sectors[ahead], 3.0f);               // between the legs, under the top: the north wall
  EXPECT_NEAR(sb.sectors[ahead], 1.7, 0.05);        // the top's near edge
  bool hit = false;
  for (int i = 0; i < 60 && !hit; ++i) hit = a.step(0.5, 0.0).collision;
  ASSERT_TRUE(hit);
  EXPECT_EQ(a.observation().collision_with, "table::link::top");
  // The sensor (0.0515 m in radius, above the axle) stops at the edge, with the chassis' front under the top.
  EXPECT_NEAR(a.observation().pose.y, 1.7 - 0.0515, 0.05);
}

TEST(Spheres, AreReadSeenAndTouched) {
  // A ball of 0.4 m radius, its centre at the scan plane's height, 2 m ahead of the robot.
  World w = loadWorldFromString(
      arenaSdf(staticModel("ball", "0 2 0.32 0 0 0", "0 0 0 0 0 0", "<sphere><radius>0.4</radius></sphere>")),
      "ball.sdf");
  const Obstacle& ball = w.obstacles.back();
  ASSERT_EQ(ball.type, ShapeType::Sphere);
  EXPECT_EQ(ball.name, "ball::link::collision");
  EXPECT_DOUBLE_EQ(ball.size.x, 0.4);
  EXPECT_DOUBLE_EQ(ball.size.z, 0.8);
  EXPECT_NEAR(ball.planarDistance(0, 1), 0.6, 1e-9);
  EXPECT_TRUE(w.warnings.empty());
  Simulator sim(w, quiet());
  const Observation& o = sim.reset(at(0, 0, M_PI / 2, -4, -4, 0));
  EXPECT_NEAR(o.scan[o.scan.size() / 2], 2.0 - 0.4, 0.01);  // straight ahead, through its centre
  bool hit = false;
  for (int i = 0; i < 40 && !hit; ++i) hit = sim.step(0.6, 0.0).collision;
  EXPECT_TRUE(hit);
  EXPECT_EQ(sim.observation().collision_with, "ball::link::collision");
  EXPECT_FALSE(sim.observation().collision_moving);
}
