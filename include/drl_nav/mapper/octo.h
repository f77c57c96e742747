// The 3D map: Velodyne clouds inserted into an octomap::OcTree from the 2D
// SLAM pose estimate, saved as .bt, projected to 2D for rviz.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "drl_nav/mapper/grid.h"
#include "drl_nav/sim/geometry.h"

namespace octomap {
class OcTree;
}

namespace drl_nav {

struct OctoConfig {
  double resolution = 0.1;  // m
  double max_range = 10.0;  // m, longer beams are cut here
  double project_min_z = 0.05, project_max_z = 2.0;  // band of occupied voxels that the 2D projection keeps
};

class OctoMapper {
 public:
  explicit OctoMapper(const OctoConfig& config);
  ~OctoMapper();

  void clear();
  // Points in the sensor frame, sensor pose in the map frame.
  void insert(const std::vector<Vec3>& points, const Transform& map_T_sensor);
  // Writes the tree in octomap's binary format; false (and the tree intact) when the path is unwritable.
  bool saveBinary(const std::string& path, std::string* error) const;
  // Occupied voxels in the z band, as a grid of 0 (free or unknown) / 100 cells at the tree's
  // resolution: {width, height, origin_x, origin_y, cells}.
  struct Projection {
    int width = 0, height = 0;
    double origin_x = 0, origin_y = 0, resolution = 0;
    std::vector<std::int8_t> cells;
  };
  Projection project() const;
  std::size_t leafCount() const;
  const OctoConfig& config() const { return config_; }

 private:
  OctoConfig config_;
  std::unique_ptr<octomap::OcTree> tree_;
};

}  // namespace drl_nav
