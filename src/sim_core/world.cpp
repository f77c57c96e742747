#include "drl_nav/sim/world.h"

#include "drl_nav/sim/mesh_io.h"
#include "sdf_util.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sdf/sdf.hh>
#include <set>
#include <sstream>
#include <sys/stat.h>

#ifndef DRL_NAV_MODELS_DIR
#define DRL_NAV_MODELS_DIR ""
#endif

namespace drl_nav {
namespace {

bool fileExists(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0;
}

std::string dirName(const std::string& p) {
  const auto slash = p.find_last_of('/');
  return slash == std::string::npos ? "." : p.substr(0, slash);
}

std::string baseName(const std::string& p) {
  const auto slash = p.find_last_of('/');
  return slash == std::string::npos ? p : p.substr(slash + 1);
}

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string stem(const std::string& path) {
  std::string b = baseName(path);
  for (const char* ext : {".sdf", ".world"})
    if (endsWith(b, ext)) return b.substr(0, b.size() - std::string(ext).size());
  return b;
}

// Gazebo and the model database look in these folders for model:// URIs (GAZEBO_MODEL_PATH, SDF_PATH, then
// ~/.gazebo/models, then models/ beside the world); our own stand-ins for ground_plane and sun come last so a
// user's copies win.
std::vector<std::string> modelDirs(const std::string& world_dir) {
  std::vector<std::string> dirs;
  for (const char* var : {"GAZEBO_MODEL_PATH", "SDF_PATH"}) {
    const char* value = std::getenv(var);
    if (!value) continue;
    std::stringstream ss(value);
    std::string item;
    while (std::getline(ss, item, ':'))
      if (!item.empty()) dirs.push_back(item);
  }
  // Where Gazebo itself keeps the models it has downloaded or the user has added.
  if (const char* home = std::getenv("HOME")) dirs.push_back(std::string(home) + "/.gazebo/models");
  dirs.push_back(world_dir + "/models");
  dirs.push_back(world_dir + "/../models");
  if (std::string(DRL_NAV_MODELS_DIR).size()) dirs.push_back(DRL_NAV_MODELS_DIR);
  std::vector<std::string> found;
  for (const auto& d : dirs)
    if (fileExists(d)) found.push_back(d);
  return found;
}

sdf::ParserConfig parserConfig(const std::string& world_dir) {
  sdf::ParserConfig config;
  for (const auto& d : modelDirs(world_dir)) config.AddURIPath("model://", d);
  config.SetWarningsPolicy(sdf::EnforcementPolicy::LOG);
  // Without a callback libsdformat prints its own complaint before returning the error we report.
  config.SetFindCallback([](const std::string&) { return std::string(); });
  return config;
}

bool startsWith(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

// Where a mesh's URI points, as Gazebo looks for it: model://name/... in the model folders, package://pkg/...
// in ROS_PACKAGE_PATH, file:// and plain paths as given when absolute, else beside the file that names them
// (an included model's own file) and then beside the world. Empty when none exists; `tried` lists where it
// looked.
std::string resolveMeshUri(const std::string& uri, const std::string& defining_file, const std::string& world_dir,
                           std::vector<std::string>& tried) {
  std::vector<std::string> candidates;
  if (startsWith(uri, "model://")) {
    for (const auto& d : modelDirs(world_dir)) candidates.push_back(d + "/" + uri.substr(8));
  } else if (startsWith(uri, "package://")) {
    const std::string rest = uri.substr(10), pkg = rest.substr(0, rest.find('/'));
    const std::string inside = rest.find('/') == std::string::npos ? "" : rest.substr(rest.find('/'));
    if (const char* value = std::getenv("ROS_PACKAGE_PATH")) {
      std::stringstream ss(value);
      std::string d;
      while (std::getline(ss, d, ':')) {
        if (d.empty()) continue;
        candidates.push_back(baseName(d) == pkg ? d + inside : d + "/" + pkg + inside);
      }
    }
  } else {
    const std::string path = startsWith(uri, "file://") ? uri.substr(7) : uri;
    if (!path.empty() && path[0] == '/') {
      candidates.push_back(path);
    } else {
      if (!defining_file.empty() && defining_file != "data-string") candidates.push_back(dirName(defining_file) + "/" + path);
      candidates.push_back(world_dir + "/" + path);
    }
  }
  for (const auto& c : candidates) {
    tried.push_back(c);
    if (fileExists(c)) return c;
  }
  return "";
}

// The rotation that takes the local z axis onto the unit vector n.
Rot3 alignZ(const Vec3& n) {
  const Vec3 z(0, 0, 1);
  const double c = n.z;
  if (c > 1 - 1e-12) return Rot3{};
  if (c < -1 + 1e-12) return Rot3::fromRPY(M_PI, 0, 0);
  Vec3 k(-n.y, n.x, 0.0);  // z x n
  const double s = k.norm();
  k = k * (1.0 / s);
  const double angle = std::atan2(s, c);
  return Rot3::fromQuaternion(std::cos(angle / 2), k.x * std::sin(angle / 2), k.y * std::sin(angle / 2), 0.0);
}

// A world saved from Gazebo holds, in <state>, where each model and link was when it was saved, in the world
// frame; Gazebo puts them there when it loads the file, and so does this.
struct SavedState {
  std::map<std::string, Transform> poses;  // "model", "model::nested", "model::link"

  void read(const sdf::ElementPtr& world_elem) {
    if (!world_elem || !world_elem->HasElement("state")) return;
    const sdf::ElementPtr state = world_elem->GetElement("state");
    if (state->HasElement("model"))
      for (auto m = state->GetElement("model"); m; m = m->GetNextElement("model")) readModel(m, "");
  }

  void readModel(const sdf::ElementPtr& m, const std::string& scope) {
    const std::string name = scope + m->Get<std::string>("name");
    if (m->HasElement("pose")) poses[name] = toTransform(m->Get<ignition::math::Pose3d>("pose"));
    if (m->HasElement("link"))
      for (auto l = m->GetElement("link"); l; l = l->GetNextElement("link"))
        if (l->HasElement("pose"))
          poses[name + "::" + l->Get<std::string>("name")] = toTransform(l->Get<ignition::math::Pose3d>("pose"));
    if (m->HasElement("model"))
      for (auto n = m->GetElement("model"); n; n = n->GetNextElement("model")) readModel(n, name + "::");
  }

  const Transform* find(const std::string& name) const {
    const auto it = poses.find(name);
    return it == poses.end() ? nullptr : &it->second;
  }
};

class ModelCollector {
 public:
  ModelCollector(World& world, const std::string& label, const std::string& world_dir, const SavedState& state)
      : world_(world), label_(label), world_dir_(world_dir), state_(state) {}

  void collect(const sdf::Model& model, const Transform& parent_T_world, const std::string& scope) {
    ignition::math::Pose3d raw;
    auto errors = model.SemanticPose().Resolve(raw);
    if (!errors.empty()) throw WorldError(describeErrors(errors, label_ + " model '" + scope + model.Name() + "'"));
    const std::string name = scope + model.Name();
    const Transform* saved = state_.find(name);
    const Transform world_T_model = saved ? *saved : parent_T_world * toTransform(raw);
    // The simulator has no dynamics for the world's models: one that Gazebo would let fall or be pushed stays
    // where the file puts it (a nested model says it through its parent).
    if (scope.empty() && !model.Static() && model.LinkCount() + model.ModelCount() > 0)
      world_.warnings.push_back(label_ + ": model '" + name + "' is not <static>: simulated as static, where the "
                                "file places it");
    model_origin_ = world_T_model.p;
    for (uint64_t i = 0; i < model.LinkCount(); ++i) {
      const sdf::Link& link = *model.LinkByIndex(i);
      ignition::math::Pose3d link_raw;
      errors = link.SemanticPose().Resolve(link_raw);
      if (!errors.empty()) throw WorldError(describeErrors(errors, label_ + " link '" + name + "::" + link.Name() + "'"));
      const Transform* saved_link = state_.find(name + "::" + link.Name());
      const Transform world_T_link = saved_link ? *saved_link : world_T_model * toTransform(link_raw);
      for (uint64_t c = 0; c < link.CollisionCount(); ++c)
        addCollision(*link.CollisionByIndex(c), world_T_link, name, name + "::" + link.Name());
    }
    for (uint64_t i = 0; i < model.ModelCount(); ++i) collect(*model.ModelByIndex(i), world_T_model, name + "::");
  }

 private:
  void addCollision(const sdf::Collision& col, const Transform& world_T_link, const std::string& model,
                    const std::string& link) {
    ignition::math::Pose3d raw;
    auto errors = col.SemanticPose().Resolve(raw);
    if (!errors.empty()) throw WorldError(describeErrors(errors, label_ + " collision '" + link + "::" + col.Name() + "'"));
    Obstacle ob;
    ob.name = link + "::" + col.Name();
    ob.model = model;
    ob.model_x = model_origin_.x, ob.model_y = model_origin_.y;
    ob.pose = world_T_link * toTransform(raw);
    const sdf::Geometry* geom = col.Geom();
    switch (geom->Type()) {
      case sdf::GeometryType::BOX: {
        const auto s = geom->BoxShape()->Size();
        ob.type = ShapeType::Box;
        ob.size = Vec3(s.X(), s.Y(), s.Z());
        break;
      }
      case sdf::GeometryType::CYLINDER:
        ob.type = ShapeType::Cylinder;
        ob.size = Vec3(geom->CylinderShape()->Radius(), geom->CylinderShape()->Radius(),
                       geom->CylinderShape()->Length());
        break;
      case sdf::GeometryType::SPHERE:
        ob.type = ShapeType::Sphere;
        ob.size = Vec3(geom->SphereShape()->Radius(), geom->SphereShape()->Radius(),
                       2 * geom->SphereShape()->Radius());
        break;
      case sdf::GeometryType::PLANE: {
        // Gazebo's physics makes a plane infinite; here it is the rectangle of its <size> that Gazebo draws (a
        // centimetre thick, its face on the plane), so that a plane standing as a wall bounds only what it
        // shows. One lying flat at the floor is the ground, which the simulator has already.
        const auto n = geom->PlaneShape()->Normal();
        const auto size = geom->PlaneShape()->Size();
        Vec3 normal(n.X(), n.Y(), n.Z());
        if (!(normal.norm() > 0)) throw WorldError(label_ + ": plane '" + ob.name + "' has a zero normal");
        normal = normal * (1.0 / normal.norm());
        const Transform face{Vec3(), alignZ(normal)};
        const Transform plane = ob.pose * face;
        const double up = plane.R.m[8];
        if (up > 0.999 && std::abs(plane.p.z) < 0.01) return;  // the ground
        constexpr double kThickness = 0.01;
        ob.type = ShapeType::Box;
        ob.size = Vec3(size.X(), size.Y(), kThickness);
        ob.pose = plane * Transform{Vec3(0, 0, -0.5 * kThickness), Rot3{}};
        break;
      }
      case sdf::GeometryType::MESH:
        if (!addMesh(*geom->MeshShape(), ob)) return;
        break;
      case sdf::GeometryType::CAPSULE:
        ob.type = ShapeType::Mesh;
        ob.mesh = std::make_shared<const TriMesh>(roundMesh(Vec3(geom->CapsuleShape()->Radius(),
                                                                 geom->CapsuleShape()->Radius(),
                                                                 geom->CapsuleShape()->Radius()),
                                                            geom->CapsuleShape()->Length(), 32, 16));
        break;
      case sdf::GeometryType::ELLIPSOID: {
        const auto r = geom->EllipsoidShape()->Radii();
        ob.type = ShapeType::Mesh;
        ob.mesh = std::make_shared<const TriMesh>(roundMesh(Vec3(r.X(), r.Y(), r.Z()), 0.0, 32, 16));
        break;
      }
      default:
        if (geom->Element() && geom->Element()->HasElement("polyline")) {
          if (!addPolylines(geom->Element(), ob)) return;
          break;
        }
        skip("model '" + model + "': collision '" + ob.name + "' has an unsupported geometry (" +
             geometryName(*geom) + ") and is skipped");
        return;
    }
    if (ob.type == ShapeType::Mesh) {
      centre(ob);
      world_.obstacles.push_back(ob);
      return;
    }
    if (!(ob.size.x > 0 && ob.size.y > 0 && ob.size.z > 0))
      throw WorldError(label_ + ": collision '" + ob.name + "' has a non-positive size");
    world_.obstacles.push_back(ob);
  }

  // A skipped element: a warning that names it (world_strict makes it an error, in the node).
  void skip(const std::string& what) { world_.warnings.push_back(label_ + ": " + what); }

  static std::string geometryName(const sdf::Geometry& geom) {
    if (geom.Element())
      for (auto c = geom.Element()->GetFirstElement(); c; c = c->GetNextElement()) return "<" + c->GetName() + ">";
    return "empty";
  }

  bool addMesh(const sdf::Mesh& mesh, Obstacle& ob) {
    const std::string where = "model '" + ob.model + "': mesh collision '" + ob.name + "' (" + mesh.Uri() + ")";
    std::vector<std::string> tried;
    const std::string path = resolveMeshUri(mesh.Uri(), mesh.FilePath(), world_dir_, tried);
    if (path.empty()) {
      std::string list;
      for (const auto& t : tried) list += (list.empty() ? "" : ", ") + t;
      skip(where + " skipped: no such file (looked in: " + (list.empty() ? "nowhere: set ROS_PACKAGE_PATH" : list) +
           ")");
      return false;
    }
    MeshRequest request;
    request.path = path;
    request.scale = Vec3(mesh.Scale().X(), mesh.Scale().Y(), mesh.Scale().Z());
    request.submesh = mesh.Submesh();
    request.center = mesh.CenterSubmesh();
    if (!(request.scale.x > 0 && request.scale.y > 0 && request.scale.z > 0))
      throw WorldError(label_ + ": " + where + " has a non-positive <scale>");
    const std::string key = path + "|" + request.submesh + "|" + (request.center ? "c" : "") + "|" +
                            std::to_string(request.scale.x) + " " + std::to_string(request.scale.y) + " " +
                            std::to_string(request.scale.z);
    auto cached = meshes_.find(key);
    if (cached == meshes_.end()) {
      std::shared_ptr<const TriMesh> loaded;
      try {
        loaded = std::make_shared<const TriMesh>(loadMeshFile(request));
      } catch (const MeshError& e) {
        skip(where + " skipped: " + e.what());
        return false;
      }
      cached = meshes_.emplace(key, loaded).first;
    }
    ob.type = ShapeType::Mesh;
    ob.mesh = cached->second;
    return true;
  }

  // <polyline>s are not in sdformat 12's DOM: read from the element, each extruded from the collision's z = 0.
  bool addPolylines(const sdf::ElementPtr& elem, Obstacle& ob) {
    std::vector<Vec3> vertices;
    std::vector<std::array<std::uint32_t, 3>> triangles;
    int index = 0;
    for (auto pl = elem->GetElement("polyline"); pl; pl = pl->GetNextElement("polyline"), ++index) {
      const std::string where = "model '" + ob.model + "': polyline " + std::to_string(index) + " of collision '" +
                                ob.name + "'";
      std::vector<std::array<double, 2>> points;
      if (pl->HasElement("point"))
        for (auto p = pl->GetElement("point"); p; p = p->GetNextElement("point")) {
          const auto v = p->Get<ignition::math::Vector2d>();
          points.push_back({v.X(), v.Y()});
        }
      const double height = pl->HasElement("height") ? pl->Get<double>("height") : 1.0;
      TriMesh prism;
      try {
        prism = extrudePolygon(points, height);
      } catch (const std::invalid_argument& e) {
        throw WorldError(label_ + ": " + where + ": " + e.what());
      }
      const auto base = static_cast<std::uint32_t>(vertices.size());
      vertices.insert(vertices.end(), prism.vertices().begin(), prism.vertices().end());
      for (auto t : prism.triangles()) triangles.push_back({base + t[0], base + t[1], base + t[2]});
    }
    ob.type = ShapeType::Mesh;
    ob.mesh = std::make_shared<const TriMesh>(std::move(vertices), std::move(triangles));
    return true;
  }

  // The mesh moved so that its bounding box's centre is the obstacle's origin: the ray caster's bounding sphere
  // about the origin is then as tight as the mesh allows. `size` holds the box.
  static void centre(Obstacle& ob) {
    const Vec3 c = (ob.mesh->lo() + ob.mesh->hi()) * 0.5;
    ob.size = ob.mesh->hi() - ob.mesh->lo();
    if (c.norm() > 1e-9) {
      std::vector<Vec3> vertices = ob.mesh->vertices();
      for (Vec3& v : vertices) v = v - c;
      ob.mesh = std::make_shared<const TriMesh>(std::move(vertices), ob.mesh->triangles());
      ob.pose = ob.pose * Transform{c, Rot3{}};
    }
  }

  World& world_;
  std::string label_;
  std::string world_dir_;
  const SavedState& state_;
  Vec3 model_origin_;  // of the model whose collisions are being added
  std::map<std::string, std::shared_ptr<const TriMesh>> meshes_;  // a file used by many collisions is read once
};

Randomizer parseRandomizer(const sdf::World& sdf_world, const std::string& label) {
  Randomizer r;
  sdf::ElementPtr elem = sdf_world.Element();
  if (!elem || !elem->HasElement("plugin")) return r;
  for (auto p = elem->GetElement("plugin"); p; p = p->GetNextElement("plugin")) {
    if (p->Get<std::string>("name") != "drl_nav_randomizer") continue;
    const std::string where = label + ": <plugin name=\"drl_nav_randomizer\">";
    auto text = [&](const char* child) -> std::string {
      if (!p->HasElement(child)) throw WorldError(where + " lacks <" + child + ">");
      return p->GetElement(child)->GetValue() ? p->GetElement(child)->GetValue()->GetAsString() : "";
    };
    r.enabled = true;
    r.model_prefix = text("model_prefix");
    const auto region = parseRegion(text("region"), where);
    r.xmin = region[0], r.ymin = region[1], r.xmax = region[2], r.ymax = region[3];
    if (p->HasElement("clearance")) {
      const auto c = parseNumbers(text("clearance"));
      if (c.size() != 1 || !(c[0] >= 0)) throw WorldError(where + " <clearance> must be one number >= 0");
      r.clearance = c[0];
    }
    if (p->HasElement("partition_prefix")) {
      r.partition_prefix = text("partition_prefix");
      if (r.partition_prefix.empty()) throw WorldError(where + " <partition_prefix> is empty");
      if (r.partition_prefix.rfind(r.model_prefix, 0) == 0 || r.model_prefix.rfind(r.partition_prefix, 0) == 0)
        throw WorldError(where + " <partition_prefix> '" + r.partition_prefix + "' and <model_prefix> '" +
                         r.model_prefix + "' must not be prefixes of one another: a model would be both");
      for (auto [child, value] : {std::pair<const char*, double*>{"partition_slide", &r.partition_slide},
                                  {"partition_shift", &r.partition_shift}}) {
        const auto v = parseNumbers(text(child));
        if (v.size() != 1 || !(v[0] >= 0) || !std::isfinite(v[0]))
          throw WorldError(where + " <" + child + "> must be one number >= 0");
        *value = v[0];
      }
    }
  }
  return r;
}

// Partitions span the world, so they are checked as models here: their origin (the door's centre) must be known,
// and they must be parallel, or two of them could cut the world into parts that no door joins.
void markPartitions(World& world, const std::string& label) {
  const Randomizer& r = world.randomizer;
  const std::string where = label + ": drl_nav_randomizer: ";
  std::map<std::string, const Obstacle*> first;
  for (auto& ob : world.obstacles) {
    if (ob.model.rfind(r.partition_prefix, 0) != 0) continue;
    ob.movable = true;
    if (!std::isfinite(ob.model_x) || !std::isfinite(ob.model_y))
      throw WorldError(where + "partition " + ob.model + " has no model pose (its door's centre)");
    first.emplace(ob.model, &ob);
  }
  if (first.empty()) throw WorldError(where + "no model name starts with '" + r.partition_prefix + "'");
  if (!world.actors.empty() || !world.mover_groups.empty())
    throw WorldError(where + "partitions are not re-placed in a world with actors or movers, whose paths they "
                     "would cross");
  const double yaw0 = first.begin()->second->pose.R.yaw();
  for (const auto& [model, ob] : first)
    if (std::abs(std::sin(ob->pose.R.yaw() - yaw0)) > 1e-6)
      throw WorldError(where + "partition " + model + " is not parallel to " + first.begin()->first);
}

World buildWorld(sdf::Root& root, const sdf::Errors& errors, const std::string& label, const std::string& world_dir) {
  if (!errors.empty()) throw WorldError(describeErrors(errors, label));
  if (root.WorldCount() == 0) throw WorldError(label + ": no <world> element (a model file is not a world)");
  const sdf::World& sdf_world = *root.WorldByIndex(0);
  World world;
  world.file = label;
  world.name = sdf_world.Name();
  SavedState state;
  state.read(sdf_world.Element());
  ModelCollector collector(world, label, world_dir, state);
  for (uint64_t i = 0; i < sdf_world.ModelCount(); ++i) collector.collect(*sdf_world.ModelByIndex(i), Transform{}, "");
  world.randomizer = parseRandomizer(sdf_world, label);
  if (world.randomizer.enabled) {
    int marked = 0;
    for (auto& ob : world.obstacles)
      if (ob.model.rfind(world.randomizer.model_prefix, 0) == 0) ob.movable = true, ++marked;
    if (marked == 0)
      throw WorldError(label + ": drl_nav_randomizer: no model name starts with '" + world.randomizer.model_prefix + "'");
  }
  parseMovers(sdf_world, label, world);  // after the movable boxes are known: movers are checked against the rest
  if (!world.randomizer.partition_prefix.empty()) markPartitions(world, label);
  return world;
}

double yamlNumber(const YAML::Node& n, const std::string& where) {
  try {
    const double v = n.as<double>();
    if (!std::isfinite(v)) throw WorldError(where + " is not a finite number");
    return v;
  } catch (const YAML::Exception&) {
    throw WorldError(where + " is not a number");
  }
}

}  // namespace

double World::clearance(double x, double y, std::string* nearest, bool include_movable) const {
  double best = kNoHit;
  for (const auto& ob : obstacles) {
    if ((ob.movable && !include_movable) || ob.moving) continue;
    const double d = ob.planarDistance(x, y);
    if (d < best) {
      best = d;
      if (nearest) *nearest = ob.name;
    }
  }
  return best;
}

std::array<double, 4> World::bounds() const {
  std::array<double, 4> b{{kNoHit, kNoHit, -kNoHit, -kNoHit}};
  for (const auto& ob : obstacles) {
    if (ob.moving) continue;
    const auto f = ob.footprintBounds();
    b[0] = std::min(b[0], f[0]), b[1] = std::min(b[1], f[1]);
    b[2] = std::max(b[2], f[2]), b[3] = std::max(b[3], f[3]);
  }
  return b;
}

std::string resolveWorldPath(const std::string& name, const std::string& worlds_dir) {
  if (name.empty()) throw WorldError("no world given: pass a name from " + worlds_dir + " or a path to an SDF file");
  const bool is_path = name.find('/') != std::string::npos || endsWith(name, ".sdf") || endsWith(name, ".world");
  const std::string path = is_path ? name : worlds_dir + "/" + name + ".sdf";
  if (fileExists(path)) return path;
  if (is_path) throw WorldError("world file '" + path + "' does not exist");
  // What the folder holds, so that the message cannot fall behind the worlds shipped.
  std::set<std::string> names;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(worlds_dir, ec))
    if (entry.path().extension() == ".sdf") names.insert(entry.path().stem().string());
  std::string known;
  for (const auto& w : names) known += (known.empty() ? "" : ", ") + w;
  throw WorldError("unknown world '" + name + "': no " + path + " (worlds shipped: " + known + ")");
}

World loadWorldGeometry(const std::string& path) {
  if (!fileExists(path)) throw WorldError("world file '" + path + "' does not exist");
  sdf::Root root;
  const sdf::Errors errors = root.Load(path, parserConfig(dirName(path)));
  return buildWorld(root, errors, path, dirName(path));
}

World loadWorld(const std::string& path, double robot_radius) {
  World world = loadWorldGeometry(path);
  const std::string episodes = dirName(path) + "/" + stem(path) + ".episodes.yaml";
  if (fileExists(episodes)) {
    world.episodes_file = episodes;
    world.episodes = loadEpisodes(episodes);
    validateEpisodes(world, robot_radius);
  }
  return world;
}

World loadWorldFromString(const std::string& sdf_xml, const std::string& label) {
  sdf::Root root;
  const sdf::Errors errors = root.LoadSdfString(sdf_xml, parserConfig("."));
  return buildWorld(root, errors, label, ".");
}

std::vector<Episode> loadEpisodes(const std::string& path) {
  YAML::Node doc;
  try {
    doc = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw WorldError(path + ": not valid YAML: " + e.what());
  }
  if (!doc.IsSequence()) throw WorldError(path + ": expected a list of {start: [x, y, yaw], goal: [x, y]}");
  std::vector<Episode> out;
  for (std::size_t i = 0; i < doc.size(); ++i) {
    const std::string where = path + ": episode " + std::to_string(i);
    const YAML::Node& e = doc[i];
    if (!e.IsMap() || !e["start"] || !e["goal"]) throw WorldError(where + ": needs 'start' and 'goal'");
    const YAML::Node s = e["start"], g = e["goal"];
    if (!s.IsSequence() || s.size() != 3) throw WorldError(where + ": 'start' must be [x, y, yaw]");
    if (!g.IsSequence() || g.size() != 2) throw WorldError(where + ": 'goal' must be [x, y]");
    Episode ep;
    ep.start_x = yamlNumber(s[0], where + " start x");
    ep.start_y = yamlNumber(s[1], where + " start y");
    ep.start_yaw = yamlNumber(s[2], where + " start yaw");
    ep.goal_x = yamlNumber(g[0], where + " goal x");
    ep.goal_y = yamlNumber(g[1], where + " goal y");
    out.push_back(ep);
  }
  return out;
}

void validateEpisodes(const World& world, double robot_radius) {
  for (std::size_t i = 0; i < world.episodes.size(); ++i) {
    const Episode& e = world.episodes[i];
    const std::pair<const char*, std::array<double, 2>> points[] = {{"start", {e.start_x, e.start_y}},
                                                                    {"goal", {e.goal_x, e.goal_y}}};
    for (const auto& [what, xy] : points) {
      std::string nearest, actor;
      double d = world.clearance(xy[0], xy[1], &nearest, false);
      const double to_actor = actorGapAtStart(world.actors, xy[0], xy[1], &actor);
      if (to_actor < d) d = to_actor, nearest = "actor " + actor + " (where it stands at t = 0)";
      if (d < robot_radius) {
        std::ostringstream msg;
        msg << world.episodes_file << ": episode " << i << " " << what << " (" << xy[0] << ", " << xy[1]
            << ") overlaps obstacle '" << nearest << "' of " << world.file << " (clearance " << d
            << " m, robot radius " << robot_radius << " m)";
        throw WorldError(msg.str());
      }
    }
  }
}

}  // namespace drl_nav
