// A simulated world: the static obstacles of a Gazebo SDF file, the training
// randomiser and the fixed evaluation episodes stored beside the file.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "drl_nav/sim/geometry.h"
#include "drl_nav/sim/movers.h"

namespace drl_nav {

// Every refusal to load names the file and, where there is one, the element.
class WorldError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Declared in the world file as
//   <plugin name="drl_nav_randomizer" filename="drl_nav_randomizer">
//     <model_prefix>random_box</model_prefix>
//     <region>-9 -9 9 9</region>      <!-- xmin ymin xmax ymax -->
//     <clearance>0.6</clearance>      <!-- free space kept around robot and goal -->
//     <!-- optional: partitions from wall to wall with a door, the model's origin at the door's centre -->
//     <partition_prefix>random_partition</partition_prefix>
//     <partition_slide>9</partition_slide>  <!-- m the door moves along its partition, either way -->
//     <partition_shift>2</partition_shift>  <!-- m the partition moves across itself, either way -->
//   </plugin>
// Gazebo ignores the plugin it cannot load; the models stay where the file puts them.
// A partition cannot be re-placed as a box is, anywhere in a circle of room: it spans the world. It slides along
// itself, which moves its door, and across itself, and all of them turn together by a quarter turn about the
// region's centre, so that a policy never meets the same door twice and cannot learn where doors are.
struct Randomizer {
  bool enabled = false;
  std::string model_prefix;
  double xmin = 0, ymin = 0, xmax = 0, ymax = 0;
  double clearance = 0.6;
  std::string partition_prefix;  // empty: no partitions
  double partition_slide = 0, partition_shift = 0;
};

struct Episode {
  double start_x = 0, start_y = 0, start_yaw = 0;
  double goal_x = 0, goal_y = 0;
};

struct World {
  std::string name;
  std::string file;
  std::vector<Obstacle> obstacles;
  Randomizer randomizer;
  std::string episodes_file;  // empty when the world has none
  std::vector<Episode> episodes;
  std::vector<std::string> warnings;  // skipped meshes and other ignored content
  std::vector<ActorSpec> actors;       // <actor>s with a scripted trajectory
  std::vector<MoverGroup> mover_groups;  // drl_nav_movers plugins

  // Smallest planar distance from (x, y) to any obstacle footprint (negative inside).
  // `nearest` receives the name of that obstacle when given. The randomiser's
  // boxes move on every reset, so fixed episodes are checked without them.
  // Movers are never counted here (nor in bounds()): they are placed clear of start and goal.
  double clearance(double x, double y, std::string* nearest = nullptr, bool include_movable = true) const;
  bool hasMovers() const { return !actors.empty() || !mover_groups.empty(); }
  // Footprint bounds of all obstacles: {xmin, ymin, xmax, ymax}.
  std::array<double, 4> bounds() const;
};

// "cluttered" -> <worlds_dir>/cluttered.sdf; anything with a '/' or ending in
// .sdf/.world is taken as a path. Unknown names list the worlds that exist.
std::string resolveWorldPath(const std::string& name_or_path, const std::string& worlds_dir);

// Loads the SDF (and X.episodes.yaml beside X.sdf when present) and checks
// every episode's start and goal against the obstacles with `robot_radius`.
World loadWorld(const std::string& path, double robot_radius);
// The SDF alone: no episodes read or checked (world_footprint draws a world whatever its episodes).
World loadWorldGeometry(const std::string& path);
World loadWorldFromString(const std::string& sdf_xml, const std::string& label);

std::vector<Episode> loadEpisodes(const std::string& path);
void validateEpisodes(const World& world, double robot_radius);

}  // namespace drl_nav
