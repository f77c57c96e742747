// Rigid transforms, static obstacle shapes and exact ray casting against them.
// ROS-free: the simulator core, the mapper tests and the world tools share it.
#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace drl_nav {

struct Vec3 {
  double x = 0, y = 0, z = 0;
  Vec3() = default;
  Vec3(double x_, double y_, double z_) : x(x_), y(y_), z(z_) {}
  Vec3 operator+(const Vec3& o) const { return {x + o.x, y + o.y, z + o.z}; }
  Vec3 operator-(const Vec3& o) const { return {x - o.x, y - o.y, z - o.z}; }
  Vec3 operator*(double s) const { return {x * s, y * s, z * s}; }
  double dot(const Vec3& o) const { return x * o.x + y * o.y + z * o.z; }
  double norm() const { return std::sqrt(dot(*this)); }
};

// Row-major 3x3 rotation.
struct Rot3 {
  std::array<double, 9> m{{1, 0, 0, 0, 1, 0, 0, 0, 1}};
  static Rot3 fromRPY(double roll, double pitch, double yaw);
  static Rot3 fromQuaternion(double w, double x, double y, double z);
  Vec3 operator*(const Vec3& v) const {
    return {m[0] * v.x + m[1] * v.y + m[2] * v.z, m[3] * v.x + m[4] * v.y + m[5] * v.z,
            m[6] * v.x + m[7] * v.y + m[8] * v.z};
  }
  Rot3 operator*(const Rot3& o) const;
  Rot3 transposed() const;
  double yaw() const { return std::atan2(m[3], m[0]); }
};

struct Transform {
  Vec3 p;
  Rot3 R;
  Vec3 apply(const Vec3& v) const { return R * v + p; }
  Vec3 applyInverse(const Vec3& v) const { return R.transposed() * (v - p); }
  Transform operator*(const Transform& o) const { return {R * o.p + p, R * o.R}; }
  Transform inverse() const {
    const Rot3 Rt = R.transposed();
    return {Rt * (Vec3() - p), Rt};
  }
  static Transform planar(double x, double y, double yaw, double z = 0.0);
};

double wrapAngle(double a);

// A planar pose, composed as SE(2).
struct Pose2D {
  double x = 0, y = 0, yaw = 0;
  Pose2D operator*(const Pose2D& o) const {
    const double c = std::cos(yaw), s = std::sin(yaw);
    return {x + c * o.x - s * o.y, y + s * o.x + c * o.y, wrapAngle(yaw + o.yaw)};
  }
  Pose2D inverse() const {
    const double c = std::cos(yaw), s = std::sin(yaw);
    return {-c * x - s * y, s * x - c * y, wrapAngle(-yaw)};
  }
};

enum class ShapeType { Box, Cylinder, Sphere, Mesh };

class TriMesh;

// A static collision shape placed in the world. `size` is the full box
// extent, (radius, radius, length) for a cylinder whose axis is local z,
// (radius, radius, diameter) for a sphere, or a mesh's bounding box about the
// local origin (its centre).
struct Obstacle {
  std::string name;  // "model::link::collision", as Gazebo scopes it
  std::string model;
  // Where the model's own frame lies in the plane: the centre about which a re-placed model keeps its room (a
  // trap of three walls has none of them at its middle). NaN where no file said (a world built in code): the
  // model's first collision stands for it.
  double model_x = std::numeric_limits<double>::quiet_NaN(), model_y = std::numeric_limits<double>::quiet_NaN();
  ShapeType type = ShapeType::Box;
  Vec3 size;
  Transform pose;
  bool movable = false;  // re-placed on reset (training world boxes)
  bool moving = false;   // a mover (movers.h): moved every physics step, never part of the static world
  std::shared_ptr<const TriMesh> mesh;  // ShapeType::Mesh: the triangles in the obstacle's own frame

  // Radius of a sphere around pose.p that encloses the shape.
  double boundingRadius() const;
  // Radius of a vertical cylinder around pose.p enclosing the footprint.
  double footprintRadius() const;
  // Distance along the unit ray (o, d) to the first surface hit, or +inf.
  double intersect(const Vec3& origin, const Vec3& dir) const;
  // Signed planar distance from (x, y) to the shape's footprint at height z
  // (negative inside). Exact for upright shapes, which all our worlds use.
  double planarDistance(double x, double y) const;
  // Axis-aligned footprint bounds: {xmin, ymin, xmax, ymax}.
  std::array<double, 4> footprintBounds() const;

  // A mesh's planar queries run on its triangles turned by the pose's roll and pitch and raised by its height
  // (exact for any orientation, which a mesh from a file often needs), with the query point brought into the
  // pose's planar frame. That copy is kept until the tilt changes: moving a training box in the plane on a reset
  // costs nothing. Triangles that lie at floor level (every vertex below kFloorLevel) are left out of the
  // footprint: a floor or a mat in a mesh is driven over, not around. One thread at a time, as the simulator runs.
  static constexpr double kFloorLevel = 0.02;

 private:
  const TriMesh& tilted() const;
  mutable std::shared_ptr<const TriMesh> tilted_;
  mutable Transform tilt_;
};

constexpr double kNoHit = std::numeric_limits<double>::infinity();

// Exact ray casts for shapes given in their own frame.
double intersectBoxLocal(const Vec3& half, const Vec3& o, const Vec3& d);
double intersectCylinderLocal(double radius, double half_length, const Vec3& o, const Vec3& d);
double intersectSphereLocal(double radius, const Vec3& o, const Vec3& d);

}  // namespace drl_nav
