#include <gtest/gtest.h>
#include <ode/ode.h>

#include <random>

#include "drl_nav/sim/geometry.h"
#include "drl_nav/sim/lidar.h"

using namespace drl_nav;

namespace {
Obstacle box(double x, double y, double yaw, double sx, double sy, double sz) {
  Obstacle o;
  o.name = "box";
  o.type = ShapeType::Box;
  o.size = Vec3(sx, sy, sz);
  o.pose = Transform::planar(x, y, yaw, sz / 2);
  return o;
}
Obstacle cylinder(double x, double y, double r, double len) {
  Obstacle o;
  o.name = "cyl";
  o.type = ShapeType::Cylinder;
  o.size = Vec3(r, r, len);
  o.pose = Transform::planar(x, y, 0, len / 2);
  return o;
}
}  // namespace

TEST(Geometry, RayHitsKnownWall) {
  // A wall whose near face is at x = 4.9.
  const Obstacle wall = box(5.0, 0.0, 0.0, 0.2, 10.0, 1.0);
  EXPECT_NEAR(wall.intersect(Vec3(0, 0, 0.3), Vec3(1, 0, 0)), 4.9, 1e-12);
  // 45 degrees: the ray travels 4.9 * sqrt(2).
  const Vec3 d(std::sqrt(0.5), std::sqrt(0.5), 0);
  EXPECT_NEAR(wall.intersect(Vec3(0, 0, 0.3), d), 4.9 * std::sqrt(2.0), 1e-9);
  EXPECT_EQ(wall.intersect(Vec3(0, 0, 0.3), Vec3(-1, 0, 0)), kNoHit);
  // Over the top of a 1 m wall.
  EXPECT_EQ(wall.intersect(Vec3(0, 0, 1.5), Vec3(1, 0, 0)), kNoHit);
}

TEST(Geometry, RotatedBoxAndCylinder) {
  const Obstacle diamond = box(3.0, 0.0, M_PI / 4, 1.0, 1.0, 1.0);
  EXPECT_NEAR(diamond.intersect(Vec3(0, 0, 0.5), Vec3(1, 0, 0)), 3.0 - std::sqrt(0.5), 1e-9);
  const Obstacle pole = cylinder(0.0, 4.0, 0.5, 2.0);
  EXPECT_NEAR(pole.intersect(Vec3(0, 0, 1.0), Vec3(0, 1, 0)), 3.5, 1e-12);
  // Looking down onto the cap from above.
  EXPECT_NEAR(pole.intersect(Vec3(0, 4, 5.0), Vec3(0, 0, -1)), 3.0, 1e-12);
  EXPECT_NEAR(pole.planarDistance(0.0, 2.0), 1.5, 1e-12);
  EXPECT_NEAR(diamond.planarDistance(3.0, 0.0), -0.5, 1e-12);
}

TEST(Geometry, FootprintBoundsOfRotatedBox) {
  const Obstacle b = box(1.0, 2.0, M_PI / 2, 4.0, 1.0, 1.0);
  const auto f = b.footprintBounds();
  EXPECT_NEAR(f[0], 0.5, 1e-9);
  EXPECT_NEAR(f[2], 1.5, 1e-9);
  EXPECT_NEAR(f[1], 0.0, 1e-9);
  EXPECT_NEAR(f[3], 4.0, 1e-9);
}

TEST(Geometry, WrapAngle) {
  EXPECT_NEAR(wrapAngle(3 * M_PI / 2), -M_PI / 2, 1e-12);
  EXPECT_NEAR(wrapAngle(-3 * M_PI / 2), M_PI / 2, 1e-12);
  EXPECT_NEAR(wrapAngle(0.3), 0.3, 1e-12);
}

// The analytic casts must agree with ODE's own ray colliders on the same geometry.
TEST(Geometry, AgreesWithOdeRays) {
  dInitODE2(0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Obstacle shapes[] = {box(2.0, 1.0, 0.7, 1.0, 0.6, 0.8), cylinder(-1.5, 2.0, 0.4, 1.2)};
  int hits = 0;
  for (const Obstacle& ob : shapes) {
    dSpaceID space = dSimpleSpaceCreate(nullptr);
    dGeomID g = ob.type == ShapeType::Box ? dCreateBox(space, ob.size.x, ob.size.y, ob.size.z)
                                          : dCreateCylinder(space, ob.size.x, ob.size.z);
    const auto& m = ob.pose.R.m;
    dMatrix3 R = {m[0], m[1], m[2], 0, m[3], m[4], m[5], 0, m[6], m[7], m[8], 0};
    dGeomSetPosition(g, ob.pose.p.x, ob.pose.p.y, ob.pose.p.z);
    dGeomSetRotation(g, R);
    dGeomID ray = dCreateRay(space, 10.0);
    for (int i = 0; i < 2000; ++i) {
      const Vec3 o(u(rng) * 0.5, u(rng) * 0.5, 0.3 + 0.2 * u(rng));
      Vec3 d(u(rng), u(rng), 0.3 * u(rng));
      d = d * (1.0 / d.norm());
      dGeomRaySet(ray, o.x, o.y, o.z, d.x, d.y, d.z);
      dContactGeom c;
      const int n = dCollide(ray, g, 1, &c, sizeof(c));
      const double mine = ob.intersect(o, d);
      if (n > 0) {
        ++hits;
        ASSERT_NEAR(mine, c.depth, 1e-6) << ob.name << " ray " << i;
      } else {
        ASSERT_TRUE(mine > 10.0) << ob.name << " ray " << i << " hit at " << mine;
      }
    }
    dSpaceDestroy(space);
  }
  EXPECT_GT(hits, 100);  // the comparison is not vacuous
}

TEST(Lidar, ScanOfAWallAheadAndSectors) {
  LidarConfig cfg;
  cfg.noise_stddev = 0.0;
  std::vector<Obstacle> obs = {box(3.0, 0.0, 0.0, 0.2, 40.0, 2.0)};
  Lidar lidar(cfg, obs);
  NoiseStream rng;
  std::vector<float> ranges;
  lidar.planarScan(Transform::planar(0, 0, 0, 0.32), rng, ranges);
  ASSERT_EQ(ranges.size(), 360u);
  EXPECT_NEAR(ranges[180], 2.9 / std::cos(cfg.sampleAzimuth(180)), 1e-5);
  // Sideways rays run parallel to the wall and see nothing within 10 m.
  EXPECT_TRUE(std::isinf(ranges[0]));
  EXPECT_TRUE(std::isinf(ranges[359]));
  const auto sectors = lidar.sectorMinima(ranges);
  ASSERT_EQ(sectors.size(), 21u);
  EXPECT_NEAR(sectors[10], 2.9, 1e-3);
  EXPECT_FLOAT_EQ(sectors[0], 10.0f);
}

TEST(Lidar, CloudRingsHitGroundAndWall) {
  LidarConfig cfg;
  cfg.noise_stddev = 0.0;
  std::vector<Obstacle> obs = {box(3.0, 0.0, 0.0, 0.2, 40.0, 2.0)};
  Lidar lidar(cfg, obs);
  NoiseStream rng;
  std::vector<CloudPoint> pts;
  lidar.cloud(Transform::planar(0, 0, 0, 0.32), rng, pts);
  int ground = 0, wall = 0;
  for (const auto& p : pts) {
    ASSERT_LT(p.ring, 16);
    if (std::abs(p.z + 0.32) < 1e-3) ++ground;
    if (std::abs(p.x - 2.9) < 1e-3) ++wall;
  }
  EXPECT_GT(ground, 100);
  EXPECT_GT(wall, 1000);
  EXPECT_LE(pts.size(), 16u * 360u);
}

TEST(Lidar, NoiseHasConfiguredSpread) {
  LidarConfig cfg;
  cfg.noise_stddev = 0.05;
  std::vector<Obstacle> obs = {box(3.0, 0.0, 0.0, 0.2, 40.0, 2.0)};
  Lidar lidar(cfg, obs);
  NoiseStream rng;
  std::vector<float> ranges;
  double sum = 0, sum2 = 0;
  int n = 0;
  for (int k = 0; k < 50; ++k) {
    lidar.planarScan(Transform::planar(0, 0, 0, 0.32), rng, ranges);
    const double err = ranges[180] - 2.9 / std::cos(cfg.sampleAzimuth(180));
    sum += err, sum2 += err * err, ++n;
  }
  const double sd = std::sqrt(sum2 / n - (sum / n) * (sum / n));
  EXPECT_NEAR(sd, 0.05, 0.02);
}
