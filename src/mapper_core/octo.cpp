#include "drl_nav/mapper/octo.h"

#include <octomap/OcTree.h>

#include <cmath>

#include "drl_nav/mapper/map_io.h"

namespace drl_nav {

OctoMapper::OctoMapper(const OctoConfig& config)
    : config_(config), tree_(std::make_unique<octomap::OcTree>(config.resolution)) {}

OctoMapper::~OctoMapper() = default;

void OctoMapper::clear() { tree_->clear(); }

void OctoMapper::insert(const std::vector<Vec3>& points, const Transform& T) {
  octomap::Pointcloud cloud;
  cloud.reserve(points.size());
  for (const Vec3& p : points) {
    const Vec3 w = T.apply(p);
    cloud.push_back(static_cast<float>(w.x), static_cast<float>(w.y), static_cast<float>(w.z));
  }
  // discretize: beams that end in the same voxel are traced once, which is most of a dense cloud.
  tree_->insertPointCloud(cloud, octomap::point3d(T.p.x, T.p.y, T.p.z), config_.max_range, false, true);
}

bool OctoMapper::saveBinary(const std::string& path, std::string* error) const {
  return writeAtomically(path, [this](std::ostream& out) { return tree_->writeBinaryConst(out); }, error);
}

OctoMapper::Projection OctoMapper::project() const {
  Projection p;
  p.resolution = config_.resolution;
  double minx, miny, minz, maxx, maxy, maxz;
  if (tree_->size() == 0) return p;
  tree_->getMetricMin(minx, miny, minz);
  tree_->getMetricMax(maxx, maxy, maxz);
  p.origin_x = minx, p.origin_y = miny;
  p.width = static_cast<int>(std::ceil((maxx - minx) / p.resolution));
  p.height = static_cast<int>(std::ceil((maxy - miny) / p.resolution));
  p.cells.assign(static_cast<std::size_t>(p.width) * p.height, 0);
  for (auto it = tree_->begin_leafs(), end = tree_->end_leafs(); it != end; ++it) {
    if (!tree_->isNodeOccupied(*it)) continue;
    const double z = it.getZ();
    if (z < config_.project_min_z || z > config_.project_max_z) continue;
    // A leaf may be a merged block of several voxels: cover its whole footprint.
    const double half = 0.5 * it.getSize();
    const int x0 = static_cast<int>(std::floor((it.getX() - half - minx) / p.resolution + 1e-6));
    const int y0 = static_cast<int>(std::floor((it.getY() - half - miny) / p.resolution + 1e-6));
    const int n = std::max(1, static_cast<int>(std::lround(it.getSize() / p.resolution)));
    for (int dy = 0; dy < n; ++dy)
      for (int dx = 0; dx < n; ++dx) {
        const int cx = x0 + dx, cy = y0 + dy;
        if (cx >= 0 && cy >= 0 && cx < p.width && cy < p.height) p.cells[static_cast<std::size_t>(cy) * p.width + cx] = 100;
      }
  }
  return p;
}

std::size_t OctoMapper::leafCount() const { return tree_->getNumLeafNodes(); }

}  // namespace drl_nav
