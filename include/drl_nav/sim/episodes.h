// Fixed episodes for a world that has none (rosrun drl_nav make_episodes): starts and goals that a disc of the
// robot's radius can reach from one another among the world's static obstacles, drawn from a seed.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "drl_nav/sim/world.h"

namespace drl_nav {

struct EpisodeDrawConfig {
  int count = 64;
  std::uint64_t seed = 0;
  double min_distance = 1.5;   // m between start and goal, straight (the simulator's reset/min_goal_distance)
  double max_distance = 0.0;   // m, straight; 0: anywhere
  double max_path = 0.0;       // m along the shortest way a disc of `radius` can take; 0: any length
  double radius = 0.3;         // the robot's (robot/radius)
  double margin = 0.2;         // free space beyond the radius around a start or a goal (reset/margin)
  double resolution = 0.05;    // m per cell of the reachability grid
  int max_tries = 5000;          // start draws (reset/max_tries)

  // Empty when every field is in range; else one message per field naming it.
  std::vector<std::string> validate() const;
};

// Which cells of a grid over the world's bounds a disc of `radius` may stand on (the randomiser's boxes and the
// movers, which move at every reset, left out, as the fixed episodes of every world are checked), and the
// shortest ways between them.
class ReachGrid {
 public:
  ReachGrid(const World& world, double radius, double resolution);
  int cells() const { return nx_ * ny_; }
  int cell(double x, double y) const;  // -1 outside the grid
  bool standable(int c) const { return c >= 0 && clearance_[c] >= need_; }
  double clearance(int c) const { return clearance_[c]; }
  double x(int c) const { return x0_ + (c % nx_ + 0.5) * res_; }
  double y(int c) const { return y0_ + (c / nx_ + 0.5) * res_; }
  // Length (m) of the shortest 8-connected way over standable cells from `from` to every cell; +inf: none.
  std::vector<float> distancesFrom(int from) const;

 private:
  double x0_ = 0, y0_ = 0, res_ = 0.05, need_ = 0;
  int nx_ = 0, ny_ = 0;
  std::vector<float> clearance_;
};

// `count` episodes; throws WorldError saying what could not be met (too few standable cells, no pair within the
// distances after max_tries draws).
std::vector<Episode> drawEpisodes(const World& world, const EpisodeDrawConfig& config);

// The episodes file the loader reads (world.episodes.yaml), with a header saying how it was made.
std::string episodesYaml(const std::vector<Episode>& episodes, const std::string& world_file,
                         const EpisodeDrawConfig& config);

}  // namespace drl_nav
