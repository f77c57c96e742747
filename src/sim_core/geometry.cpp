#include "drl_nav/sim/geometry.h"

#include "drl_nav/sim/trimesh.h"

#include <algorithm>

namespace drl_nav {

Rot3 Rot3::fromRPY(double roll, double pitch, double yaw) {
  const double cr = std::cos(roll), sr = std::sin(roll);
  const double cp = std::cos(pitch), sp = std::sin(pitch);
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  Rot3 r;
  r.m = {cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,
         sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,
         -sp,     cp * sr,                cp * cr};
  return r;
}

Rot3 Rot3::fromQuaternion(double w, double x, double y, double z) {
  Rot3 r;
  r.m = {1 - 2 * (y * y + z * z), 2 * (x * y - z * w),     2 * (x * z + y * w),
         2 * (x * y + z * w),     1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
         2 * (x * z - y * w),     2 * (y * z + x * w),     1 - 2 * (x * x + y * y)};
  return r;
}

Rot3 Rot3::operator*(const Rot3& o) const {
  Rot3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      r.m[3 * i + j] = m[3 * i] * o.m[j] + m[3 * i + 1] * o.m[3 + j] + m[3 * i + 2] * o.m[6 + j];
  return r;
}

Rot3 Rot3::transposed() const {
  Rot3 r;
  r.m = {m[0], m[3], m[6], m[1], m[4], m[7], m[2], m[5], m[8]};
  return r;
}

Transform Transform::planar(double x, double y, double yaw, double z) {
  return {Vec3(x, y, z), Rot3::fromRPY(0, 0, yaw)};
}

double wrapAngle(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a < 0) a += 2.0 * M_PI;
  return a - M_PI;
}

double intersectBoxLocal(const Vec3& half, const Vec3& o, const Vec3& d) {
  double t_near = -kNoHit, t_far = kNoHit;
  const double oc[3] = {o.x, o.y, o.z}, dc[3] = {d.x, d.y, d.z}, hc[3] = {half.x, half.y, half.z};
  for (int i = 0; i < 3; ++i) {
    if (std::abs(dc[i]) < 1e-12) {
      if (oc[i] < -hc[i] || oc[i] > hc[i]) return kNoHit;
      continue;
    }
    double t1 = (-hc[i] - oc[i]) / dc[i], t2 = (hc[i] - oc[i]) / dc[i];
    if (t1 > t2) std::swap(t1, t2);
    t_near = std::max(t_near, t1);
    t_far = std::min(t_far, t2);
    if (t_near > t_far || t_far < 0) return kNoHit;
  }
  // A sensor inside a shape sees its inside wall, as a real one would see nothing useful;
  // reporting zero keeps "inside an obstacle" visible in the scan.
  return t_near >= 0 ? t_near : 0.0;
}

double intersectCylinderLocal(double radius, double half_length, const Vec3& o, const Vec3& d) {
  double best = kNoHit;
  const double a = d.x * d.x + d.y * d.y;
  const double r2 = radius * radius;
  const bool inside_xy = o.x * o.x + o.y * o.y <= r2;
  if (inside_xy && std::abs(o.z) <= half_length) return 0.0;
  if (a > 1e-18) {
    const double b = 2 * (o.x * d.x + o.y * d.y);
    const double c = o.x * o.x + o.y * o.y - r2;
    const double disc = b * b - 4 * a * c;
    if (disc >= 0) {
      const double t = (-b - std::sqrt(disc)) / (2 * a);
      if (t >= 0 && std::abs(o.z + t * d.z) <= half_length) best = t;
    }
  }
  if (std::abs(d.z) > 1e-12) {
    for (double cap : {-half_length, half_length}) {
      const double t = (cap - o.z) / d.z;
      if (t < 0 || t >= best) continue;
      const double x = o.x + t * d.x, y = o.y + t * d.y;
      if (x * x + y * y <= r2) best = t;
    }
  }
  return best;
}

double intersectSphereLocal(double radius, const Vec3& o, const Vec3& d) {
  const double c = o.dot(o) - radius * radius;
  if (c <= 0) return 0.0;  // inside: as for the other shapes
  const double b = o.dot(d), disc = b * b - c;  // d is a unit vector
  if (disc < 0) return kNoHit;
  const double t = -b - std::sqrt(disc);
  return t >= 0 ? t : kNoHit;
}

namespace {
// The pose's yaw about the world's z (of its x axis), and the rest: pose = planar(x, y, yaw) * tilt.
double poseYaw(const Transform& pose) { return std::atan2(pose.R.m[3], pose.R.m[0]); }
Transform tiltOf(const Transform& pose) {
  return {Vec3(0, 0, pose.p.z), Rot3::fromRPY(0, 0, -poseYaw(pose)) * pose.R};
}
}  // namespace

const TriMesh& Obstacle::tilted() const {
  const Transform tilt = tiltOf(pose);
  bool same = tilted_ && std::abs(tilt.p.z - tilt_.p.z) < 1e-12;
  for (int k = 0; same && k < 9; ++k) same = std::abs(tilt.R.m[k] - tilt_.R.m[k]) < 1e-12;
  if (!same) {
    static const auto empty = std::make_shared<const TriMesh>();
    // A new object, not an update in place: a copy of this obstacle (the simulator keeps the file's poses) may
    // share the old one.
    tilted_ = mesh ? transformed(*mesh, tilt, kFloorLevel) : empty;
    tilt_ = tilt;
  }
  return *tilted_;
}

double Obstacle::boundingRadius() const {
  if (type == ShapeType::Mesh) return mesh ? mesh->radius() : 0.0;
  if (type == ShapeType::Box) return 0.5 * size.norm();
  if (type == ShapeType::Sphere) return size.x;
  return std::sqrt(size.x * size.x + 0.25 * size.z * size.z);
}

double Obstacle::footprintRadius() const {
  if (type == ShapeType::Mesh) return boundingRadius();
  if (type == ShapeType::Box) return 0.5 * std::hypot(size.x, size.y);
  return size.x;
}

double Obstacle::intersect(const Vec3& origin, const Vec3& dir) const {
  const Vec3 o = pose.applyInverse(origin);
  const Vec3 d = pose.R.transposed() * dir;
  if (type == ShapeType::Box) return intersectBoxLocal(size * 0.5, o, d);
  if (type == ShapeType::Sphere) return intersectSphereLocal(size.x, o, d);
  if (type == ShapeType::Mesh) return mesh ? mesh->intersect(o, d) : kNoHit;
  return intersectCylinderLocal(size.x, 0.5 * size.z, o, d);
}

double Obstacle::planarDistance(double x, double y) const {
  if (type == ShapeType::Mesh) {
    const double yaw = poseYaw(pose), c = std::cos(yaw), s = std::sin(yaw), dx = x - pose.p.x, dy = y - pose.p.y;
    return tilted().planarDistance(c * dx + s * dy, -s * dx + c * dy);
  }
  const Vec3 local = pose.applyInverse(Vec3(x, y, pose.p.z));
  // A sphere's footprint, as a cylinder's, is the disc of its radius.
  if (type == ShapeType::Cylinder || type == ShapeType::Sphere) return std::hypot(local.x, local.y) - size.x;
  const double dx = std::abs(local.x) - 0.5 * size.x;
  const double dy = std::abs(local.y) - 0.5 * size.y;
  const double outside = std::hypot(std::max(dx, 0.0), std::max(dy, 0.0));
  return outside > 0 ? outside : std::max(dx, dy);
}

std::array<double, 4> Obstacle::footprintBounds() const {
  if (type == ShapeType::Mesh) {
    // Nothing above the floor bounds nothing; else the footprint's box in the pose's planar frame, turned by the
    // yaw: exact at a yaw of a quarter turn's multiple, a little wider between, in constant time (a reset asks
    // for the world's bounds).
    const TriMesh& t = tilted();
    if (t.size() == 0) return {kNoHit, kNoHit, -kNoHit, -kNoHit};
    const double yaw = poseYaw(pose), c = std::cos(yaw), s = std::sin(yaw);
    std::array<double, 4> b{{kNoHit, kNoHit, -kNoHit, -kNoHit}};
    for (double vx : {t.lo().x, t.hi().x})
      for (double vy : {t.lo().y, t.hi().y}) {
        const double x = pose.p.x + c * vx - s * vy, y = pose.p.y + s * vx + c * vy;
        b[0] = std::min(b[0], x), b[1] = std::min(b[1], y), b[2] = std::max(b[2], x), b[3] = std::max(b[3], y);
      }
    return b;
  }
  if (type == ShapeType::Cylinder || type == ShapeType::Sphere)
    return {pose.p.x - size.x, pose.p.y - size.x, pose.p.x + size.x, pose.p.y + size.x};
  double ex = 0, ey = 0;
  const Vec3 half = size * 0.5;
  // Extent of the rotated box projected on the world x and y axes.
  for (int j = 0; j < 3; ++j) {
    const double h = j == 0 ? half.x : (j == 1 ? half.y : half.z);
    ex += std::abs(pose.R.m[j]) * h;
    ey += std::abs(pose.R.m[3 + j]) * h;
  }
  return {pose.p.x - ex, pose.p.y - ey, pose.p.x + ex, pose.p.y + ey};
}

}  // namespace drl_nav
