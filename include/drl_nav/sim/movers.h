// Moving obstacles, ROS-free: kinematic shapes the simulator moves every physics step. Two sources, both read
// from the world file:
//  - Gazebo's <actor> with <script><trajectory> waypoints, moved along them as Gazebo moves an actor;
//  - the drl_nav_movers plugin, whose movers are drawn anew at every reset from the episode's seed:
//      <plugin name="drl_nav_movers" filename="drl_nav_movers">
//        <count>10 20</count>             <!-- one number, or a range drawn per reset -->
//        <region>-9 -9 9 9</region>       <!-- xmin ymin xmax ymax they start and move in -->
//        <shape>cylinder</shape>          <!-- cylinder | box | mixed -->
//        <size>0.2 0.3</size>             <!-- radius (box: half side) range, m -->
//        <height>1.7</height>
//        <speed>0.2 1.2</speed>           <!-- range, m/s, > 0 -->
//        <behaviour>pedestrian</behaviour> <!-- bounce | patrol | pedestrian, or several, drawn per mover -->
//        <clearance>1.0</clearance>       <!-- kept from the robot's start and goal at reset -->
//      </plugin>
// Gazebo ignores a plugin it cannot load. Movers keep out of the static obstacles and of each other; they do not
// react to the robot (a contact ends the episode), as pedestrians that have not seen it.
#pragma once

#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "drl_nav/sim/geometry.h"

namespace drl_nav {

enum class MoverBehaviour { Scripted, Bounce, Patrol, Pedestrian };
const char* behaviourName(MoverBehaviour b);

struct Waypoint2D {
  double t = 0, x = 0, y = 0, yaw = 0;
};

// An <actor>: its first box or cylinder collision, or (none) a cylinder of kActorRadius; waypoints in the world
// frame, as Gazebo reads them. Between waypoints it moves linearly in position and yaw (Gazebo's spline tension
// is not modelled).
struct ActorSpec {
  std::string name;
  std::string collision;  // scoped name of its collision
  ShapeType shape = ShapeType::Cylinder;
  Vec3 size;              // as Obstacle::size
  std::vector<Waypoint2D> waypoints;
  bool loop = true, auto_start = true;
  double delay_start = 0;
  // Pose and planar velocity `t` seconds after a reset.
  void at(double t, double& x, double& y, double& yaw, double& vx, double& vy) const;
  // Radius of the circle round its footprint.
  double footprintRadius() const {
    return shape == ShapeType::Cylinder ? size.x : 0.5 * std::hypot(size.x, size.y);
  }
};

// Smallest planar gap from (x, y) to an actor's footprint where it stands at t = 0, which a start or a goal must
// keep (an actor's path is fixed), and that actor's name.
double actorGapAtStart(const std::vector<ActorSpec>& actors, double x, double y, std::string* name = nullptr);

// Smallest planar gap from (x, y) to the footprint an actor sweeps along its whole path: what the randomiser's
// boxes keep clear of, so that no actor walks through one.
double actorPathGap(const std::vector<ActorSpec>& actors, double x, double y);

constexpr double kActorRadius = 0.25;  // an actor without a collision: a cylinder of this radius
constexpr double kActorHeight = 1.8;

struct MoverGroup {
  std::string where;  // "<file>: <plugin name=\"drl_nav_movers\"> #k", for messages
  std::string prefix;  // the movers are named <prefix>_<i>
  int count_min = 0, count_max = 0;
  double xmin = 0, ymin = 0, xmax = 0, ymax = 0;
  bool boxes = false, cylinders = true;
  double size_min = 0.2, size_max = 0.3;
  double height = 1.7;
  double speed_min = 0.2, speed_max = 1.2;
  std::vector<MoverBehaviour> behaviours{MoverBehaviour::Bounce};
  double clearance = 1.0;
};

struct MoverState {
  std::string name;    // the model; its Obstacle is <name>::link::collision (actors: their own)
  MoverBehaviour behaviour = MoverBehaviour::Bounce;
  ShapeType shape = ShapeType::Cylinder;
  Vec3 size;
  double radius = 0;   // footprint radius
  bool active = false;  // drawn for this episode (a group's count varies), and placed
  double x = 0, y = 0, yaw = 0, vx = 0, vy = 0;
  double speed = 0;
  std::vector<std::array<double, 2>> route;  // patrol: its loop; pedestrian: [target]
  std::size_t next = 0;
  int direction = 1;   // patrol: along the route or back
  double blocked_s = 0;
  int group = -1, actor = -1;
};

// The static obstacles' clearance on a grid, built once: a mover asks it ten times a step.
class ClearanceGrid {
 public:
  ClearanceGrid() = default;
  ClearanceGrid(const std::vector<Obstacle>& obstacles, double resolution);
  // Bilinear clearance at (x, y); outside the grid, -1 (blocked).
  double at(double x, double y) const;
  // Unit direction of increasing clearance (away from the nearest obstacle).
  std::array<double, 2> normal(double x, double y) const;

 private:
  double x0_ = 0, y0_ = 0, res_ = 0.05;
  int nx_ = 0, ny_ = 0;
  std::vector<float> d_;
};

class Movers {
 public:
  // fixed: the world's obstacles that never move; movable: those re-placed at each reset (the randomiser's
  // boxes), looked at directly.
  Movers(std::vector<ActorSpec> actors, std::vector<MoverGroup> groups, const std::vector<Obstacle>& fixed);
  bool empty() const { return states_.empty(); }
  // One Obstacle per mover, parked far outside the world; the simulator appends them to its obstacles.
  std::vector<Obstacle> obstacles() const;
  // Actors back at t = 0; random movers drawn: count, shape, size, speed, behaviour, place (clear of the static
  // obstacles and movable boxes, of `keep` + their size around start and goal, and of each other), heading.
  void reset(std::mt19937_64& rng, const std::vector<const Obstacle*>& movable, const std::array<double, 2>& start,
             const std::array<double, 2>& goal, double keep);
  // dt seconds on; rng: the simulator's mover stream (a pedestrian's next target).
  void advance(double dt, std::mt19937_64& rng);
  // Writes the movers' poses into obstacles[offset ...]; inactive ones parked.
  void place(std::vector<Obstacle>& obstacles, std::size_t offset) const;
  // Smallest planar gap from (x, y) to an active mover's footprint, and that mover's index (-1: none).
  double nearest(double x, double y, int* index = nullptr) const;
  const std::vector<MoverState>& states() const { return states_; }
  double time() const { return t_; }

 private:
  double staticGap(const MoverState& m, double x, double y) const;
  bool segmentFree(const MoverState& m, double x0, double y0, double x1, double y1) const;
  bool drawRoute(MoverState& m, std::mt19937_64& rng, int points);
  bool blockedByMover(std::size_t i, double x, double y, std::size_t* other = nullptr) const;
  void advanceActor(MoverState& m);
  void advanceBounce(std::size_t i, double dt);
  void advanceTowards(std::size_t i, double dt, std::mt19937_64& rng);

  std::vector<ActorSpec> actors_;
  std::vector<MoverGroup> groups_;
  std::vector<MoverState> states_;
  ClearanceGrid grid_;
  std::vector<const Obstacle*> movable_;
  std::vector<std::array<double, 3>> movable_circles_;  // their footprints' bounding circles, this episode
  double t_ = 0;
};

}  // namespace drl_nav
