// Triangle meshes for the static world: a bounding-volume hierarchy for exact ray casts (the lidar) and for
// planar distances (clearance checks, spawns, the movers' keep-out grid). ROS-free and file-format-free: the
// world loader fills one from assimp (mesh_io.h) or from an extruded polyline.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "drl_nav/sim/geometry.h"

namespace drl_nav {

class TriMesh {
 public:
  struct Node {
    Vec3 lo, hi;
    std::uint32_t first = 0;  // a leaf: its first triangle in order_; else its right child (the left follows it)
    std::uint32_t count = 0;  // triangles of a leaf, 0 for an inner node
  };

  TriMesh() = default;
  // Builds the hierarchy; a triangle naming a vertex out of range is refused (std::invalid_argument).
  TriMesh(std::vector<Vec3> vertices, std::vector<std::array<std::uint32_t, 3>> triangles);

  // Distance along the unit ray (o, d) to the nearest triangle, either side, at most t_max; kNoHit for none.
  double intersect(const Vec3& o, const Vec3& d, double t_max = kNoHit) const;
  // A level fan, as the planar scan casts it: unit rays dirs[i] (i in [lo, hi]) in the sensor frame, all in its
  // z = 0 plane, from its origin, which lies at o in the mesh's frame (to_sensor: mesh frame -> sensor frame).
  // out[i] is lowered to each hit no farther than max_range. The triangles that cross the plane are found
  // through the hierarchy and cut by it into segments, and each segment is met only by the rays whose azimuths
  // it spans: no ray walks the tree. The same answers as intersect() ray by ray (an edge-on triangle, which a
  // ray in the plane grazes, aside).
  void castLevelFan(const Vec3& o, const Rot3& to_sensor, const std::vector<Vec3>& dirs, double az_min,
                    double az_step, int lo, int hi, double max_range, std::vector<double>& out) const;
  // Distance in the xy plane from (x, y) to the nearest triangle's projection onto that plane (0 on or inside
  // one). Meant for a mesh whose vertices are in the world frame: see Obstacle::planarDistance.
  double planarDistance(double x, double y) const;

  const std::vector<Vec3>& vertices() const { return vertices_; }
  const std::vector<std::array<std::uint32_t, 3>>& triangles() const { return triangles_; }
  std::size_t size() const { return triangles_.size(); }
  Vec3 lo() const { return nodes_.empty() ? Vec3() : nodes_[0].lo; }
  Vec3 hi() const { return nodes_.empty() ? Vec3() : nodes_[0].hi; }
  // Radius of the sphere about the local origin that holds every vertex.
  double radius() const { return radius_; }

 private:
  std::uint32_t build(std::uint32_t begin, std::uint32_t end, std::vector<Vec3>& centroids);
  double intersectFrom(std::uint32_t node, const Vec3& o, const Vec3& d, double t_max) const;

  std::vector<Vec3> vertices_;
  std::vector<std::array<std::uint32_t, 3>> triangles_;
  std::vector<std::uint32_t> order_;  // triangle indices, each leaf's contiguous
  struct Edges {
    Vec3 a, e1, e2;  // a corner and the two edges from it: what a ray test reads, in leaf order
  };
  std::vector<Edges> edges_;
  std::vector<Node> nodes_;
  double radius_ = 0;
};

// The mesh moved by T (vertices T.apply(v)), keeping only the triangles with some vertex above `min_z`.
std::shared_ptr<const TriMesh> transformed(const TriMesh& mesh, const Transform& T, double min_z);

// A prism: the polygon `points` (x, y, closed or not, either winding, simple) extruded from z = 0 to `height`.
// Its caps are ear-clipped, so a concave outline keeps its shape. Throws std::invalid_argument for fewer than
// three distinct points, a zero area or a non-positive height.
TriMesh extrudePolygon(const std::vector<std::array<double, 2>>& points, double height);

// An ellipsoid of semi-axes `radii` (length 0), or a capsule along z (radii all its radius, `length` between
// the centres of its caps): `slices` around, `stacks` from pole to pole (even).
TriMesh roundMesh(const Vec3& radii, double length, int slices, int stacks);

// A box as a mesh: each face a grid of quads about `cell` on a side (at least one a face), for tests and the
// bench.
TriMesh boxMesh(const Vec3& size, double cell);

}  // namespace drl_nav
