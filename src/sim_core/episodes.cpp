#include "drl_nav/sim/episodes.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <queue>
#include <random>
#include <sstream>

namespace drl_nav {

std::vector<std::string> EpisodeDrawConfig::validate() const {
  std::vector<std::string> errors;
  if (count < 1) errors.push_back("count must be >= 1");
  if (!(std::isfinite(min_distance) && min_distance >= 0)) errors.push_back("min-distance must be >= 0");
  if (!(std::isfinite(max_distance) && max_distance >= 0)) errors.push_back("max-distance must be >= 0 (0: any)");
  if (max_distance > 0 && max_distance < min_distance) errors.push_back("max-distance must be >= min-distance");
  if (!(std::isfinite(max_path) && max_path >= 0)) errors.push_back("max-path must be >= 0 (0: any)");
  if (!(std::isfinite(radius) && radius > 0)) errors.push_back("radius must be positive");
  if (!(std::isfinite(margin) && margin >= 0)) errors.push_back("margin must be >= 0");
  if (!(std::isfinite(resolution) && resolution >= 0.01 && resolution <= 0.5))
    errors.push_back("resolution must lie in [0.01, 0.5] m");
  if (max_tries < 1) errors.push_back("max-tries must be >= 1");
  return errors;
}

ReachGrid::ReachGrid(const World& world, double radius, double resolution) : res_(resolution) {
  const auto b = world.bounds();
  if (!(b[0] < b[2] && b[1] < b[3])) throw WorldError(world.file + ": no obstacles to bound the world by");
  x0_ = b[0], y0_ = b[1];
  nx_ = static_cast<int>(std::ceil((b[2] - b[0]) / res_));
  ny_ = static_cast<int>(std::ceil((b[3] - b[1]) / res_));
  // Between the centres of two neighbouring cells the clearance falls by at most half a diagonal (it is
  // 1-Lipschitz): a disc that fits at both centres with that much to spare fits all the way.
  need_ = radius + 0.5 * std::sqrt(2.0) * res_;
  clearance_.resize(static_cast<size_t>(nx_) * ny_);
  for (int c = 0; c < nx_ * ny_; ++c)
    clearance_[c] = static_cast<float>(world.clearance(x(c), y(c), nullptr, /*include_movable=*/false));
}

int ReachGrid::cell(double x, double y) const {
  const int i = static_cast<int>(std::floor((x - x0_) / res_)), j = static_cast<int>(std::floor((y - y0_) / res_));
  return (i < 0 || j < 0 || i >= nx_ || j >= ny_) ? -1 : j * nx_ + i;
}

std::vector<float> ReachGrid::distancesFrom(int from) const {
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<float> d(clearance_.size(), inf);
  if (!standable(from)) return d;
  using Item = std::pair<float, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  d[from] = 0;
  open.push({0.f, from});
  const float diagonal = static_cast<float>(res_ * std::sqrt(2.0)), straight = static_cast<float>(res_);
  while (!open.empty()) {
    const auto [dist, c] = open.top();
    open.pop();
    if (dist > d[c]) continue;
    const int i = c % nx_, j = c / nx_;
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        if (!di && !dj) continue;
        const int ni = i + di, nj = j + dj;
        if (ni < 0 || nj < 0 || ni >= nx_ || nj >= ny_) continue;
        const int n = nj * nx_ + ni;
        if (!standable(n)) continue;
        // A diagonal step between two blocked cells would squeeze the disc through a corner.
        if (di && dj && (!standable(j * nx_ + ni) || !standable(nj * nx_ + i))) continue;
        const float nd = dist + (di && dj ? diagonal : straight);
        if (nd < d[n]) {
          d[n] = nd;
          open.push({nd, n});
        }
      }
  }
  return d;
}

std::vector<Episode> drawEpisodes(const World& world, const EpisodeDrawConfig& config) {
  const auto errors = config.validate();
  if (!errors.empty()) {
    std::string all;
    for (const auto& e : errors) all += (all.empty() ? "" : "; ") + e;
    throw WorldError("make_episodes: " + all);
  }
  const ReachGrid grid(world, config.radius, config.resolution);
  // A start or a goal keeps the margin the simulator's reset keeps around the poses it draws.
  std::vector<int> poses;
  for (int c = 0; c < grid.cells(); ++c)
    if (grid.clearance(c) >= config.radius + config.margin && grid.standable(c)) poses.push_back(c);
  if (poses.size() < 2)
    throw WorldError(world.file + ": no free floor " + std::to_string(config.radius + config.margin) +
                     " m from every obstacle to start or end an episode on");
  std::mt19937_64 rng(config.seed);
  std::uniform_int_distribution<size_t> pick(0, poses.size() - 1);
  std::uniform_real_distribution<double> yaw(-M_PI, M_PI), jitter(-0.5, 0.5);
  std::vector<Episode> out;
  int tries = 0;
  while (static_cast<int>(out.size()) < config.count) {
    if (++tries > config.max_tries)
      throw WorldError(world.file + ": " + std::to_string(out.size()) + " of " + std::to_string(config.count) +
                       " episodes after " + std::to_string(config.max_tries) +
                       " draws: no more starts and goals within the distances asked for reach one another");
    const int s = poses[pick(rng)];
    // The goal: a pose cell within the straight distances (a cheap pass first) and reachable within max_path,
    // drawn uniformly.
    std::vector<int> goals;
    for (int g : poses) {
      const double straight = std::hypot(grid.x(g) - grid.x(s), grid.y(g) - grid.y(s));
      if (straight >= config.min_distance && (config.max_distance <= 0 || straight <= config.max_distance))
        goals.push_back(g);
    }
    if (goals.empty()) continue;
    const auto dist = grid.distancesFrom(s);
    goals.erase(std::remove_if(goals.begin(), goals.end(), [&](int g) {
                  return !std::isfinite(dist[g]) || (config.max_path > 0 && dist[g] > config.max_path);
                }), goals.end());
    if (goals.empty()) continue;
    const int g = goals[std::uniform_int_distribution<size_t>(0, goals.size() - 1)(rng)];
    Episode e;
    // Within its cell, a pose is moved by up to half a cell: episodes do not sit on a lattice.
    e.start_x = grid.x(s) + jitter(rng) * config.resolution, e.start_y = grid.y(s) + jitter(rng) * config.resolution;
    e.start_yaw = yaw(rng);
    e.goal_x = grid.x(g) + jitter(rng) * config.resolution, e.goal_y = grid.y(g) + jitter(rng) * config.resolution;
    out.push_back(e);
  }
  return out;
}

std::string episodesYaml(const std::vector<Episode>& episodes, const std::string& world_file,
                         const EpisodeDrawConfig& c) {
  std::ostringstream s;
  s << "# " << episodes.size() << " fixed episodes of " << world_file << ", each goal reachable from its start by a\n"
    << "# disc of radius " << c.radius << " m among the static obstacles. start: [x, y, yaw] (m, m, rad); goal: [x, y]"
    << " (m).\n# Made by: rosrun drl_nav make_episodes " << world_file << " --count " << c.count << " --seed "
    << c.seed << " --min-distance " << c.min_distance << " --max-distance " << c.max_distance << " --max-path "
    << c.max_path << "\n";
  char line[160];
  for (const auto& e : episodes) {
    std::snprintf(line, sizeof(line), "- {start: [%.3f, %.3f, %.4f], goal: [%.3f, %.3f]}\n", e.start_x, e.start_y,
                  e.start_yaw, e.goal_x, e.goal_y);
    s << line;
  }
  return s.str();
}

}  // namespace drl_nav
