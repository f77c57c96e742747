#include "drl_nav/sim/trimesh.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>

namespace drl_nav {
namespace {

// Few triangles a leaf: a ray test against a triangle costs about what a box test costs.
constexpr std::uint32_t kLeafSize = 4;

Vec3 vmin(const Vec3& a, const Vec3& b) { return {std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)}; }
Vec3 vmax(const Vec3& a, const Vec3& b) { return {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)}; }
Vec3 cross(const Vec3& a, const Vec3& b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
double axis(const Vec3& v, int k) { return k == 0 ? v.x : (k == 1 ? v.y : v.z); }

// Where the ray enters the box, or kNoHit when it misses it before t_max (slabs). `inv` is 1 / d with every
// zero component of d made tiny first (see intersectFrom), so no 0 * inf arises and the test has no branch.
inline double enterBox(const Vec3& lo, const Vec3& hi, const Vec3& o, const Vec3& inv, double t_max) {
  const double ax = (lo.x - o.x) * inv.x, bx = (hi.x - o.x) * inv.x;
  const double ay = (lo.y - o.y) * inv.y, by = (hi.y - o.y) * inv.y;
  const double az = (lo.z - o.z) * inv.z, bz = (hi.z - o.z) * inv.z;
  const double t0 = std::max({std::min(ax, bx), std::min(ay, by), std::min(az, bz), 0.0});
  const double t1 = std::min({std::max(ax, bx), std::max(ay, by), std::max(az, bz), t_max});
  return t0 <= t1 ? t0 : kNoHit;
}

// Möller–Trumbore, both faces: a mesh from a file need not be closed nor consistently wound.
inline double hitTriangle(const Vec3& a, const Vec3& e1, const Vec3& e2, const Vec3& o, const Vec3& d) {
  const Vec3 p = cross(d, e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-14) return kNoHit;
  const double inv = 1.0 / det;
  const Vec3 s = o - a;
  const double u = s.dot(p) * inv;
  if (u < 0 || u > 1) return kNoHit;
  const Vec3 q = cross(s, e1);
  const double v = d.dot(q) * inv;
  if (v < 0 || u + v > 1) return kNoHit;
  const double t = e2.dot(q) * inv;
  return t >= 0 ? t : kNoHit;
}

double segmentDistance2D(double px, double py, double ax, double ay, double bx, double by) {
  const double dx = bx - ax, dy = by - ay, len2 = dx * dx + dy * dy;
  double t = len2 > 0 ? ((px - ax) * dx + (py - ay) * dy) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(px - ax - t * dx, py - ay - t * dy);
}

// The planar distance to a triangle's projection: 0 inside, else to its nearest edge. A triangle seen edge-on
// (a vertical wall's) projects to a segment, which the edges cover.
double triangleDistance2D(double x, double y, const Vec3& a, const Vec3& b, const Vec3& c) {
  const double d1 = (b.x - a.x) * (y - a.y) - (b.y - a.y) * (x - a.x);
  const double d2 = (c.x - b.x) * (y - b.y) - (c.y - b.y) * (x - b.x);
  const double d3 = (a.x - c.x) * (y - c.y) - (a.y - c.y) * (x - c.x);
  const bool neg = d1 < 0 || d2 < 0 || d3 < 0, pos = d1 > 0 || d2 > 0 || d3 > 0;
  if (!(neg && pos) && (neg || pos)) return 0.0;
  return std::min({segmentDistance2D(x, y, a.x, a.y, b.x, b.y), segmentDistance2D(x, y, b.x, b.y, c.x, c.y),
                   segmentDistance2D(x, y, c.x, c.y, a.x, a.y)});
}

double boxDistance2D(const TriMesh::Node& n, double x, double y) {
  const double dx = std::max({n.lo.x - x, 0.0, x - n.hi.x}), dy = std::max({n.lo.y - y, 0.0, y - n.hi.y});
  return std::hypot(dx, dy);
}

}  // namespace

TriMesh::TriMesh(std::vector<Vec3> vertices, std::vector<std::array<std::uint32_t, 3>> triangles)
    : vertices_(std::move(vertices)), triangles_(std::move(triangles)) {
  for (std::size_t t = 0; t < triangles_.size(); ++t)
    for (std::uint32_t v : triangles_[t])
      if (v >= vertices_.size())
        throw std::invalid_argument("triangle " + std::to_string(t) + " names vertex " + std::to_string(v) +
                                    " of " + std::to_string(vertices_.size()));
  for (const Vec3& v : vertices_) radius_ = std::max(radius_, v.norm());
  if (triangles_.empty()) return;
  order_.resize(triangles_.size());
  std::iota(order_.begin(), order_.end(), 0u);
  std::vector<Vec3> centroids;
  centroids.reserve(triangles_.size());
  for (const auto& t : triangles_)
    centroids.push_back((vertices_[t[0]] + vertices_[t[1]] + vertices_[t[2]]) * (1.0 / 3.0));
  nodes_.reserve(2 * triangles_.size() / kLeafSize + 1);
  build(0, static_cast<std::uint32_t>(triangles_.size()), centroids);
  edges_.reserve(order_.size());
  for (std::uint32_t k : order_) {
    const auto& t = triangles_[k];
    const Vec3& a = vertices_[t[0]];
    edges_.push_back({a, vertices_[t[1]] - a, vertices_[t[2]] - a});
  }
}

// Binned surface-area heuristic (Wald 2007): of 16 candidate planes an axis, the one that minimises the
// children's areas times their triangle counts, which is what a ray entering the node expects to pay. A thin
// wall's two faces are parted at once (their boxes have next to no area), where a median split along its
// length keeps them together to the leaves and a ray tests the far face too. Falls back to the median when
// the centroids do not spread or no plane parts them.
std::uint32_t TriMesh::build(std::uint32_t begin, std::uint32_t end, std::vector<Vec3>& centroids) {
  const std::uint32_t index = static_cast<std::uint32_t>(nodes_.size());
  nodes_.emplace_back();
  Vec3 lo(kNoHit, kNoHit, kNoHit), hi(-kNoHit, -kNoHit, -kNoHit), clo = lo, chi = hi;
  for (std::uint32_t i = begin; i < end; ++i) {
    for (std::uint32_t v : triangles_[order_[i]]) lo = vmin(lo, vertices_[v]), hi = vmax(hi, vertices_[v]);
    clo = vmin(clo, centroids[order_[i]]), chi = vmax(chi, centroids[order_[i]]);
  }
  nodes_[index].lo = lo, nodes_[index].hi = hi;
  if (end - begin <= kLeafSize) {
    nodes_[index].first = begin, nodes_[index].count = end - begin;
    return index;
  }
  constexpr int kBins = 16;
  auto area = [](const Vec3& a, const Vec3& b) {
    const Vec3 e = b - a;
    return e.x < 0 ? 0.0 : 2 * (e.x * e.y + e.y * e.z + e.z * e.x);
  };
  int best_axis = -1, best_plane = 0;
  double best_cost = kNoHit;
  for (int k = 0; k < 3; ++k) {
    const double c0 = axis(clo, k), extent = axis(chi, k) - c0;
    if (!(extent > 1e-12)) continue;
    Vec3 blo[kBins], bhi[kBins];
    int count[kBins] = {};
    for (int b = 0; b < kBins; ++b) blo[b] = Vec3(kNoHit, kNoHit, kNoHit), bhi[b] = Vec3(-kNoHit, -kNoHit, -kNoHit);
    for (std::uint32_t i = begin; i < end; ++i) {
      const int b = std::min(kBins - 1, static_cast<int>(kBins * (axis(centroids[order_[i]], k) - c0) / extent));
      ++count[b];
      for (std::uint32_t v : triangles_[order_[i]]) blo[b] = vmin(blo[b], vertices_[v]), bhi[b] = vmax(bhi[b], vertices_[v]);
    }
    // Sweeps from either end: the areas and counts left and right of each plane.
    double right_area[kBins];
    int right_count[kBins];
    Vec3 rlo(kNoHit, kNoHit, kNoHit), rhi(-kNoHit, -kNoHit, -kNoHit);
    int rc = 0;
    for (int b = kBins - 1; b > 0; --b) {
      rlo = vmin(rlo, blo[b]), rhi = vmax(rhi, bhi[b]), rc += count[b];
      right_area[b] = area(rlo, rhi), right_count[b] = rc;
    }
    Vec3 llo(kNoHit, kNoHit, kNoHit), lhi(-kNoHit, -kNoHit, -kNoHit);
    int lc = 0;
    for (int b = 0; b < kBins - 1; ++b) {
      llo = vmin(llo, blo[b]), lhi = vmax(lhi, bhi[b]), lc += count[b];
      if (lc == 0 || right_count[b + 1] == 0) continue;
      const double cost = area(llo, lhi) * lc + right_area[b + 1] * right_count[b + 1];
      if (cost < best_cost) best_cost = cost, best_axis = k, best_plane = b + 1;
    }
  }
  std::uint32_t mid = begin + (end - begin) / 2;
  if (best_axis >= 0) {
    const double c0 = axis(clo, best_axis), extent = axis(chi, best_axis) - c0;
    const auto split = std::partition(order_.begin() + begin, order_.begin() + end, [&](std::uint32_t t) {
      return std::min(kBins - 1, static_cast<int>(kBins * (axis(centroids[t], best_axis) - c0) / extent)) < best_plane;
    });
    mid = static_cast<std::uint32_t>(split - order_.begin());
  }
  if (best_axis < 0 || mid == begin || mid == end) {
    const Vec3 ext = chi - clo;
    const int k = ext.x >= ext.y && ext.x >= ext.z ? 0 : (ext.y >= ext.z ? 1 : 2);
    mid = begin + (end - begin) / 2;
    std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                     [&](std::uint32_t a, std::uint32_t b) { return axis(centroids[a], k) < axis(centroids[b], k); });
  }
  build(begin, mid, centroids);
  const std::uint32_t right = build(mid, end, centroids);
  nodes_[index].first = right;
  return index;
}

double TriMesh::intersect(const Vec3& o, const Vec3& d, double t_max) const {
  return nodes_.empty() ? kNoHit : intersectFrom(0, o, d, t_max);
}

double TriMesh::intersectFrom(std::uint32_t start, const Vec3& o, const Vec3& d, double t_max) const {
  // A direction component of exactly 0 (a level ray's z) would give 0 * inf in the slab test: 1e-300 instead
  // leaves every product finite or +-inf and changes no answer.
  auto nonzero = [](double v) { return v == 0.0 ? 1e-300 : v; };
  const Vec3 inv(1.0 / nonzero(d.x), 1.0 / nonzero(d.y), 1.0 / nonzero(d.z));
  double best = t_max;
  bool hit = false;
  // Each node is pushed with where the ray enters it, so a node is box-tested once, and one that a nearer hit
  // has put out of reach meanwhile is dropped on popping.
  struct Item {
    std::uint32_t node;
    double enter;
  };
  Item stack[64];
  int top = 0;
  const double t_root = enterBox(nodes_[start].lo, nodes_[start].hi, o, inv, best);
  if (t_root == kNoHit) return kNoHit;
  stack[top++] = {start, t_root};
  while (top > 0) {
    const Item it = stack[--top];
    if (it.enter > best) continue;
    const Node& n = nodes_[it.node];
    if (n.count > 0) {
      for (std::uint32_t i = n.first; i < n.first + n.count; ++i) {
        const Edges& t = edges_[i];
        const double r = hitTriangle(t.a, t.e1, t.e2, o, d);
        if (r <= best) best = r, hit = true;
      }
      continue;
    }
    const std::uint32_t left = it.node + 1, right = n.first;
    const double tl = enterBox(nodes_[left].lo, nodes_[left].hi, o, inv, best);
    const double tr = enterBox(nodes_[right].lo, nodes_[right].hi, o, inv, best);
    // The nearer child last, so that it is popped first and shortens `best` for the other.
    if (tl <= tr) {
      if (tr != kNoHit) stack[top++] = {right, tr};
      if (tl != kNoHit) stack[top++] = {left, tl};
    } else {
      if (tl != kNoHit) stack[top++] = {left, tl};
      stack[top++] = {right, tr};
    }
  }
  return hit ? best : kNoHit;
}

void TriMesh::castLevelFan(const Vec3& o, const Rot3& to_sensor, const std::vector<Vec3>& dirs, double az_min,
                           double az_step, int lo, int hi, double max_range, std::vector<double>& out) const {
  if (nodes_.empty() || lo > hi) return;
  const Vec3 up(to_sensor.m[6], to_sensor.m[7], to_sensor.m[8]);  // a local vector's sensor z is up . v
  const double range2 = max_range * max_range;
  // The fan's two edge rays bound a cone (when it spans less than half a turn, as the front 180 degrees do):
  // a box wholly on the outer side of either edge is missed by every ray, the walls behind the robot for one.
  // In the mesh's frame, cross(d_lo, p) and cross(p, d_hi) are dot products with these vectors.
  const Rot3 to_mesh = to_sensor.transposed();
  const bool cone = (hi - lo) * az_step < M_PI - 1e-9;
  const Vec3 left = to_mesh * Vec3(-dirs[lo].y, dirs[lo].x, 0.0), right = to_mesh * Vec3(dirs[hi].y, -dirs[hi].x, 0.0);
  auto outside = [](const Vec3& w, const Vec3& c, const Vec3& h) {
    return w.dot(c) + std::abs(w.x) * h.x + std::abs(w.y) * h.y + std::abs(w.z) * h.z < 0;
  };
  std::uint32_t stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    // The plane z = 0 of the sensor must cut the box, and the box must come within range.
    const Vec3 c = (n.lo + n.hi) * 0.5, h = (n.hi - n.lo) * 0.5;
    const double zc = up.dot(c - o), zr = std::abs(up.x) * h.x + std::abs(up.y) * h.y + std::abs(up.z) * h.z;
    if (zc - zr > 0 || zc + zr < 0) continue;
    if (cone && (outside(left, c - o, h) || outside(right, c - o, h))) continue;
    const double nx = std::max({n.lo.x - o.x, 0.0, o.x - n.hi.x}), ny = std::max({n.lo.y - o.y, 0.0, o.y - n.hi.y});
    const double nz = std::max({n.lo.z - o.z, 0.0, o.z - n.hi.z});
    if (nx * nx + ny * ny + nz * nz > range2) continue;
    if (n.count == 0) {
      stack[top++] = n.first;
      stack[top++] = static_cast<std::uint32_t>(&n - nodes_.data()) + 1;
      continue;
    }
    for (std::uint32_t k = n.first; k < n.first + n.count; ++k) {
      const Edges& t = edges_[k];
      const Vec3 v[3] = {to_sensor * (t.a - o), to_sensor * (t.a + t.e1 - o), to_sensor * (t.a + t.e2 - o)};
      // Where the triangle's edges cross z = 0 (a corner on the plane counts as below it).
      double px[2], py[2];
      int found = 0;
      for (int a = 0; a < 3 && found < 2; ++a) {
        const Vec3 &A = v[a], &B = v[(a + 1) % 3];
        if ((A.z > 0) == (B.z > 0)) continue;
        const double f = A.z / (A.z - B.z);
        px[found] = A.x + f * (B.x - A.x), py[found] = A.y + f * (B.y - A.y);
        ++found;
      }
      if (found < 2) continue;
      const double ex = px[1] - px[0], ey = py[1] - py[0];
      if (ex == 0 && ey == 0) continue;  // the plane touches a corner only
      // The rays whose azimuths the segment spans: the shorter arc between its ends (it does not pass through
      // the origin, or every ray's distance to it is 0 and the test below finds it).
      double a0 = std::atan2(py[0], px[0]), a1 = std::atan2(py[1], px[1]);
      if (a0 > a1) std::swap(a0, a1);
      if (a1 - a0 > M_PI) std::swap(a0, a1), a1 += 2 * M_PI;
      const double p_cross_e = px[0] * ey - py[0] * ex;
      for (double shift : {-2 * M_PI, 0.0, 2 * M_PI}) {
        const int i0 = std::max(lo, static_cast<int>(std::ceil((a0 + shift - az_min) / az_step - 1e-9)));
        const int i1 = std::min(hi, static_cast<int>(std::floor((a1 + shift - az_min) / az_step + 1e-9)));
        for (int i = i0; i <= i1; ++i) {
          const Vec3& d = dirs[i];
          const double den = d.x * ey - d.y * ex;
          if (std::abs(den) < 1e-15) continue;  // along the segment
          const double r = p_cross_e / den, s = (px[0] * d.y - py[0] * d.x) / den;
          if (r >= 0 && s >= -1e-12 && s <= 1 + 1e-12 && r < out[i] && r <= max_range) out[i] = r;
        }
      }
    }
  }
}

double TriMesh::planarDistance(double x, double y) const {
  double best = kNoHit;
  std::uint32_t stack[64];
  int top = 0;
  if (!nodes_.empty()) stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    if (boxDistance2D(n, x, y) >= best) continue;
    if (n.count > 0) {
      for (std::uint32_t i = n.first; i < n.first + n.count && best > 0; ++i) {
        const auto& t = triangles_[order_[i]];
        best = std::min(best, triangleDistance2D(x, y, vertices_[t[0]], vertices_[t[1]], vertices_[t[2]]));
      }
      if (best == 0) return 0.0;
      continue;
    }
    const std::uint32_t left = static_cast<std::uint32_t>(&n - nodes_.data()) + 1, right = n.first;
    const bool left_first = boxDistance2D(nodes_[left], x, y) <= boxDistance2D(nodes_[right], x, y);
    stack[top++] = left_first ? right : left;
    stack[top++] = left_first ? left : right;
  }
  return best;
}

std::shared_ptr<const TriMesh> transformed(const TriMesh& mesh, const Transform& T, double min_z) {
  std::vector<Vec3> vertices;
  vertices.reserve(mesh.vertices().size());
  for (const Vec3& v : mesh.vertices()) vertices.push_back(T.apply(v));
  std::vector<std::array<std::uint32_t, 3>> kept;
  for (const auto& t : mesh.triangles())
    if (vertices[t[0]].z > min_z || vertices[t[1]].z > min_z || vertices[t[2]].z > min_z) kept.push_back(t);
  return std::make_shared<const TriMesh>(std::move(vertices), std::move(kept));
}

TriMesh extrudePolygon(const std::vector<std::array<double, 2>>& input, double height) {
  if (!(height > 0)) throw std::invalid_argument("height " + std::to_string(height) + " is not positive");
  std::vector<std::array<double, 2>> pts;
  for (const auto& p : input)
    if (pts.empty() || std::hypot(p[0] - pts.back()[0], p[1] - pts.back()[1]) > 1e-9) pts.push_back(p);
  while (pts.size() > 1 && std::hypot(pts[0][0] - pts.back()[0], pts[0][1] - pts.back()[1]) <= 1e-9) pts.pop_back();
  const std::size_t n = pts.size();
  if (n < 3) throw std::invalid_argument("fewer than three distinct points");
  double area2 = 0;
  for (std::size_t i = 0; i < n; ++i)
    area2 += pts[i][0] * pts[(i + 1) % n][1] - pts[(i + 1) % n][0] * pts[i][1];
  if (std::abs(area2) < 1e-12) throw std::invalid_argument("the points enclose no area");
  if (area2 < 0) std::reverse(pts.begin(), pts.end());  // counter-clockwise from here on

  std::vector<Vec3> vertices;
  for (const auto& p : pts) vertices.emplace_back(p[0], p[1], 0.0);
  for (const auto& p : pts) vertices.emplace_back(p[0], p[1], height);
  std::vector<std::array<std::uint32_t, 3>> tris;
  const auto N = static_cast<std::uint32_t>(n);
  for (std::uint32_t i = 0; i < N; ++i) {
    const std::uint32_t j = (i + 1) % N;
    tris.push_back({i, j, N + j});
    tris.push_back({i, N + j, N + i});
  }
  // Ear clipping: a convex corner whose triangle holds no other corner is cut off, until three are left.
  std::vector<std::uint32_t> ring(N);
  std::iota(ring.begin(), ring.end(), 0u);
  auto cross2 = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    return (pts[b][0] - pts[a][0]) * (pts[c][1] - pts[a][1]) - (pts[b][1] - pts[a][1]) * (pts[c][0] - pts[a][0]);
  };
  std::size_t guard = 0;
  while (ring.size() > 3 && guard < 4 * n * n) {
    bool cut = false;
    for (std::size_t k = 0; k < ring.size() && !cut; ++k, ++guard) {
      const std::uint32_t a = ring[(k + ring.size() - 1) % ring.size()], b = ring[k], c = ring[(k + 1) % ring.size()];
      if (cross2(a, b, c) <= 0) continue;
      bool inside = false;
      for (std::uint32_t p : ring)
        if (p != a && p != b && p != c && cross2(a, b, p) >= 0 && cross2(b, c, p) >= 0 && cross2(c, a, p) >= 0)
          inside = true;
      if (inside) continue;
      tris.push_back({c, b, a});               // the floor faces down
      tris.push_back({N + a, N + b, N + c});   // the roof up
      ring.erase(ring.begin() + static_cast<long>(k));
      cut = true;
    }
    if (!cut) break;  // a self-crossing outline: the sides stand, the caps stay partly open
  }
  if (ring.size() == 3) {
    tris.push_back({ring[2], ring[1], ring[0]});
    tris.push_back({N + ring[0], N + ring[1], N + ring[2]});
  }
  return TriMesh(std::move(vertices), std::move(tris));
}

TriMesh roundMesh(const Vec3& radii, double length, int slices, int stacks) {
  if (!(radii.x > 0 && radii.y > 0 && radii.z > 0 && length >= 0 && slices >= 3 && stacks >= 2 && stacks % 2 == 0))
    throw std::invalid_argument("roundMesh: positive radii, length >= 0, slices >= 3 and an even stacks >= 2");
  // Rings from the south pole up; the equator twice, a cap's height apart, so a capsule's side joins them.
  std::vector<Vec3> vertices;
  std::vector<int> ring_start;
  for (int i = 0; i <= stacks + 1; ++i) {
    const int k = i <= stacks / 2 ? i : i - 1;
    const double phi = -M_PI / 2 + M_PI * k / stacks;
    const double shift = i <= stacks / 2 ? -0.5 * length : 0.5 * length;
    ring_start.push_back(static_cast<int>(vertices.size()));
    const int count = (k == 0 || k == stacks) ? 1 : slices;  // a pole is one vertex
    for (int j = 0; j < count; ++j) {
      const double theta = 2 * M_PI * j / slices;
      vertices.emplace_back(radii.x * std::cos(phi) * std::cos(theta), radii.y * std::cos(phi) * std::sin(theta),
                            radii.z * std::sin(phi) + shift);
    }
  }
  std::vector<std::array<std::uint32_t, 3>> tris;
  auto at = [&](int ring, int j) {
    const int n = (ring == 0 || ring == stacks + 1) ? 1 : slices;
    return static_cast<std::uint32_t>(ring_start[ring] + (n == 1 ? 0 : j % slices));
  };
  for (int r = 0; r < stacks + 1; ++r)
    for (int j = 0; j < slices; ++j) {
      const std::uint32_t a = at(r, j), b = at(r, j + 1), c = at(r + 1, j + 1), d = at(r + 1, j);
      if (a != b) tris.push_back({a, b, c});
      if (c != d) tris.push_back({a, c, d});
    }
  return TriMesh(std::move(vertices), std::move(tris));
}

TriMesh boxMesh(const Vec3& size, double cell) {
  std::vector<Vec3> vertices;
  std::vector<std::array<std::uint32_t, 3>> tris;
  const double len[3] = {size.x, size.y, size.z};
  int div[3];
  for (int k = 0; k < 3; ++k) div[k] = std::max(1, static_cast<int>(std::ceil(len[k] / cell - 1e-9)));
  // Each face: a grid of quads spanning the two axes other than its normal's, about `cell` on a side.
  for (int k = 0; k < 3; ++k) {
    const int a = (k + 1) % 3, b = (k + 2) % 3, na = div[a], nb = div[b];
    for (int side : {-1, 1}) {
      const auto base = static_cast<std::uint32_t>(vertices.size());
      for (int i = 0; i <= na; ++i)
        for (int j = 0; j <= nb; ++j) {
          double c[3];
          c[k] = 0.5 * side * len[k];
          c[a] = len[a] * (-0.5 + static_cast<double>(i) / na);
          c[b] = len[b] * (-0.5 + static_cast<double>(j) / nb);
          vertices.emplace_back(c[0], c[1], c[2]);
        }
      for (int i = 0; i < na; ++i)
        for (int j = 0; j < nb; ++j) {
          const std::uint32_t p = base + i * (nb + 1) + j, q = p + (nb + 1), r = q + 1, t = p + 1;
          if (side > 0) tris.push_back({p, q, r}), tris.push_back({p, r, t});
          else tris.push_back({p, r, q}), tris.push_back({p, t, r});
        }
    }
  }
  return TriMesh(std::move(vertices), std::move(tris));
}

}  // namespace drl_nav
