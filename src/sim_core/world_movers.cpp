// The world file's moving obstacles: <actor>s and drl_nav_movers plugins (movers.h says what each element
// means). Every refusal names the file, the actor or plugin, and the element.
#include <algorithm>
#include <set>
#include <sstream>

#include "drl_nav/sim/world.h"
#include "sdf_util.h"

namespace drl_nav {
namespace {

std::string format(double x, double y) {
  std::ostringstream m;
  m << "(" << x << ", " << y << ")";
  return m.str();
}

ActorSpec parseActor(const sdf::Actor& actor, const std::string& label) {
  ActorSpec a;
  a.name = actor.Name();
  const std::string where = label + ": actor '" + a.name + "'";
  if (actor.TrajectoryCount() == 0)
    throw WorldError(where + " has no <script><trajectory>: the simulator moves an actor only along one (give it "
                     "waypoints, or make it a static <model>)");
  a.loop = actor.ScriptLoop();
  a.delay_start = actor.ScriptDelayStart();
  a.auto_start = actor.ScriptAutoStart();
  if (!(std::isfinite(a.delay_start) && a.delay_start >= 0))
    throw WorldError(where + ": <script><delay_start> must be a finite number >= 0");
  // Gazebo plays an actor's trajectories one after the other, each timed from its own start.
  double offset = 0;
  for (uint64_t t = 0; t < actor.TrajectoryCount(); ++t) {
    const sdf::Trajectory& traj = *actor.TrajectoryByIndex(t);
    if (traj.WaypointCount() == 0)
      throw WorldError(where + ": <trajectory id=\"" + std::to_string(traj.Id()) + "\"> has no <waypoint>");
    double last = -kNoHit;
    for (uint64_t w = 0; w < traj.WaypointCount(); ++w) {
      const sdf::Waypoint& wp = *traj.WaypointByIndex(w);
      const auto& p = wp.Pose();
      const std::string wwhere = where + ": <trajectory id=\"" + std::to_string(traj.Id()) + "\"> <waypoint> " +
                                 std::to_string(w);
      if (!std::isfinite(wp.Time()) || !std::isfinite(p.Pos().X()) || !std::isfinite(p.Pos().Y()) ||
          !std::isfinite(p.Rot().Yaw()))
        throw WorldError(wwhere + ": <time> and <pose> must be finite numbers");
      if (wp.Time() < last) throw WorldError(wwhere + ": <time> goes back (waypoint times must not decrease)");
      last = wp.Time();
      a.waypoints.push_back({offset + wp.Time(), p.Pos().X(), p.Pos().Y(), p.Rot().Yaw()});
    }
    offset = a.waypoints.back().t;
  }
  // Its first box or cylinder collision; an actor is usually a skinned mesh without one.
  for (uint64_t l = 0; l < actor.LinkCount() && a.collision.empty(); ++l) {
    const sdf::Link& link = *actor.LinkByIndex(l);
    for (uint64_t c = 0; c < link.CollisionCount() && a.collision.empty(); ++c) {
      const sdf::Collision& col = *link.CollisionByIndex(c);
      const sdf::Geometry* g = col.Geom();
      if (g->Type() == sdf::GeometryType::BOX) {
        const auto s = g->BoxShape()->Size();
        a.shape = ShapeType::Box, a.size = Vec3(s.X(), s.Y(), s.Z());
      } else if (g->Type() == sdf::GeometryType::CYLINDER) {
        a.shape = ShapeType::Cylinder;
        a.size = Vec3(g->CylinderShape()->Radius(), g->CylinderShape()->Radius(), g->CylinderShape()->Length());
      } else {
        continue;
      }
      if (!(a.size.x > 0 && a.size.y > 0 && a.size.z > 0))
        throw WorldError(where + ": collision '" + col.Name() + "' has a non-positive size");
      a.collision = a.name + "::" + link.Name() + "::" + col.Name();
    }
  }
  if (a.collision.empty()) {
    a.shape = ShapeType::Cylinder;
    a.size = Vec3(kActorRadius, kActorRadius, kActorHeight);
    a.collision = a.name + "::collision";
  }
  return a;
}

// The actor's path, sampled every 5 cm, must keep its footprint out of the static obstacles.
void checkPath(const ActorSpec& a, const World& world, const std::string& label) {
  const double radius = a.footprintRadius();
  // Each leg between consecutive waypoints; a single waypoint is a leg of no length.
  const std::size_t legs = std::max<std::size_t>(1, a.waypoints.size() - 1);
  for (std::size_t k = 0; k < legs; ++k) {
    const Waypoint2D& p = a.waypoints[k];
    const Waypoint2D& q = a.waypoints[std::min(k + 1, a.waypoints.size() - 1)];
    const int n = std::max(1, static_cast<int>(std::ceil(std::hypot(q.x - p.x, q.y - p.y) / 0.05)));
    for (int i = 0; i <= n; ++i) {
      const double x = p.x + (q.x - p.x) * i / n, y = p.y + (q.y - p.y) * i / n;
      std::string nearest;
      if (world.clearance(x, y, &nearest, false) < radius) {
        std::ostringstream m;
        m << label << ": actor '" << a.name << "': its trajectory from waypoint " << k << " " << format(p.x, p.y)
          << " to " << k + 1 << " " << format(q.x, q.y) << " passes through obstacle '" << nearest << "' at "
          << format(x, y) << " (the actor's footprint radius is " << radius << " m)";
        throw WorldError(m.str());
      }
    }
  }
}

MoverGroup parseGroup(const sdf::ElementPtr& p, const std::string& where, int index, World& world) {
  MoverGroup g;
  g.where = where;
  g.prefix = index == 0 ? "mover" : "mover" + std::to_string(index);
  static const std::set<std::string> known = {"count", "region", "shape", "size", "height", "speed", "behaviour",
                                              "clearance", "prefix"};
  for (auto c = p->GetFirstElement(); c; c = c->GetNextElement())
    if (!known.count(c->GetName())) world.warnings.push_back(where + ": unknown element <" + c->GetName() + "> ignored");
  auto text = [&](const char* child) -> std::string {
    return p->GetElement(child)->GetValue() ? p->GetElement(child)->GetValue()->GetAsString() : "";
  };
  // One number or a range "min max", each > 0 (>= 0 where zero is allowed), finite.
  auto range = [&](const char* child, double& lo, double& hi, bool zero_ok) {
    if (!p->HasElement(child)) return;
    const auto v = parseNumbers(text(child));
    const bool ok = (v.size() == 1 || v.size() == 2) && std::all_of(v.begin(), v.end(), [&](double x) {
      return std::isfinite(x) && (zero_ok ? x >= 0 : x > 0);
    }) && v.front() <= v.back();
    if (!ok)
      throw WorldError(where + " <" + child + ">'" + text(child) + "': expected one number or 'min max', finite and " +
                       (zero_ok ? ">= 0" : "> 0") + ", min <= max");
    lo = v.front(), hi = v.back();
  };
  if (!p->HasElement("count")) throw WorldError(where + " lacks <count>");
  double cmin = 0, cmax = 0;
  range("count", cmin, cmax, true);
  if (cmin != std::floor(cmin) || cmax != std::floor(cmax) || cmax > 200)
    throw WorldError(where + " <count>'" + text("count") + "': expected whole numbers, at most 200");
  g.count_min = static_cast<int>(cmin), g.count_max = static_cast<int>(cmax);
  if (!p->HasElement("region")) throw WorldError(where + " lacks <region>");
  const auto region = parseRegion(text("region"), where);
  g.xmin = region[0], g.ymin = region[1], g.xmax = region[2], g.ymax = region[3];
  if (p->HasElement("shape")) {
    const std::string s = text("shape");
    if (s != "cylinder" && s != "box" && s != "mixed")
      throw WorldError(where + " <shape>'" + s + "': expected cylinder, box or mixed");
    g.cylinders = s != "box", g.boxes = s != "cylinder";
  }
  range("size", g.size_min, g.size_max, false);
  double h = g.height;
  range("height", h, h, false);
  g.height = h;
  range("speed", g.speed_min, g.speed_max, false);
  if (p->HasElement("behaviour")) {
    g.behaviours.clear();
    std::stringstream ss(text("behaviour"));
    std::string word;
    while (ss >> word) {
      if (word == "bounce") g.behaviours.push_back(MoverBehaviour::Bounce);
      else if (word == "patrol") g.behaviours.push_back(MoverBehaviour::Patrol);
      else if (word == "pedestrian") g.behaviours.push_back(MoverBehaviour::Pedestrian);
      else throw WorldError(where + " <behaviour>'" + word + "': expected bounce, patrol or pedestrian");
    }
    if (g.behaviours.empty()) throw WorldError(where + " <behaviour> is empty: name bounce, patrol or pedestrian");
  }
  double clearance = g.clearance;
  range("clearance", clearance, clearance, true);
  g.clearance = clearance;
  if (p->HasElement("prefix")) g.prefix = text("prefix");
  if (g.prefix.empty()) throw WorldError(where + " <prefix> is empty");
  return g;
}

}  // namespace

void parseMovers(const sdf::World& sdf_world, const std::string& label, World& world) {
  for (uint64_t i = 0; i < sdf_world.ActorCount(); ++i) {
    world.actors.push_back(parseActor(*sdf_world.ActorByIndex(i), label));
    checkPath(world.actors.back(), world, label);
  }
  sdf::ElementPtr elem = sdf_world.Element();
  if (elem && elem->HasElement("plugin")) {
    int index = 0;
    for (auto p = elem->GetElement("plugin"); p; p = p->GetNextElement("plugin")) {
      if (p->Get<std::string>("name") != "drl_nav_movers") continue;
      const std::string where = label + ": <plugin name=\"drl_nav_movers\"> #" + std::to_string(index);
      world.mover_groups.push_back(parseGroup(p, where, index++, world));
    }
  }
  if (world.mover_groups.empty()) return;
  // Each group must fit in its region at its largest, clear of the obstacles and of each other, or every episode
  // would run short of movers without a word.
  std::vector<Obstacle> fixed;
  for (const auto& ob : world.obstacles)
    if (!ob.movable) fixed.push_back(ob);
  std::vector<MoverGroup> largest = world.mover_groups;
  for (auto& g : largest) g.count_min = g.count_max, g.size_min = g.size_max;
  Movers probe(world.actors, largest, fixed);
  std::mt19937_64 rng(0);
  const double nowhere = std::nan("");
  probe.reset(rng, {}, {nowhere, nowhere}, {nowhere, nowhere}, 0.0);
  std::size_t first = world.actors.size();
  for (const MoverGroup& g : world.mover_groups) {
    int placed = 0;
    for (int k = 0; k < g.count_max; ++k) placed += probe.states()[first + k].active;
    if (placed < g.count_max) {
      std::ostringstream m;
      m << g.where << ": only " << placed << " of <count> " << g.count_max << " movers of <size> " << g.size_max
        << " m fit in <region> " << g.xmin << " " << g.ymin << " " << g.xmax << " " << g.ymax
        << " clear of the obstacles and of each other: lower <count> or <size>, or widen <region>";
      throw WorldError(m.str());
    }
    first += g.count_max;
  }
}

}  // namespace drl_nav
