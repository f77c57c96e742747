#include "drl_nav/sim/simulator.h"

#include "drl_nav/sim/trimesh.h"

#include <ode/ode.h>

#include <algorithm>
#include <map>
#include <mutex>
#include <sstream>

namespace drl_nav {
namespace {

enum class GeomKind { Ground, Obstacle, Chassis, Sensor, Wheel, Caster };

struct GeomInfo {
  GeomKind kind;
  const Obstacle* obstacle = nullptr;
};

// The P3-DX carries its mass behind the drive axle, so it rests on the rear
// caster and does not tip onto its nose when it accelerates.
constexpr double kChassisX = -0.05;
constexpr double kMoverPeriod = 0.1;  // s between two moves of the movers, at most

void initOde() {
  static std::once_flag once;
  std::call_once(once, [] { dInitODE2(0); });
}

Transform bodyTransform(dBodyID body) {
  const dReal* p = dBodyGetPosition(body);
  const dReal* R = dBodyGetRotation(body);  // 3x4, row-major
  Transform t;
  t.p = Vec3(p[0], p[1], p[2]);
  t.R.m = {R[0], R[1], R[2], R[4], R[5], R[6], R[8], R[9], R[10]};
  return t;
}

static_assert(sizeof(dTriIndex) == sizeof(std::uint32_t) && sizeof(Vec3) == 3 * sizeof(double),
              "the mesh's arrays are handed to ODE as they are");

// ODE keeps pointers into the mesh's arrays rather than copies: the World that owns the mesh outlives ODE.
dGeomID createTriMesh(dSpaceID space, const TriMesh& mesh, std::vector<dTriMeshDataID>& keep) {
  dTriMeshDataID data = dGeomTriMeshDataCreate();
  dGeomTriMeshDataBuildDouble(data, mesh.vertices().data(), sizeof(Vec3), static_cast<int>(mesh.vertices().size()),
                              mesh.triangles().data(), static_cast<int>(3 * mesh.size()),
                              3 * sizeof(std::uint32_t));
  keep.push_back(data);
  return dCreateTriMesh(space, data, nullptr, nullptr, nullptr);
}

void setGeomPose(dGeomID g, const Transform& t) {
  dMatrix3 R = {t.R.m[0], t.R.m[1], t.R.m[2], 0, t.R.m[3], t.R.m[4], t.R.m[5], 0,
                t.R.m[6], t.R.m[7], t.R.m[8], 0};
  dGeomSetPosition(g, t.p.x, t.p.y, t.p.z);
  dGeomSetRotation(g, R);
}

// How far the footprint of `ob` reaches from (x, y). A shape centred there reaches its circle's radius, as every
// re-placed box and table top was always measured; a box off the centre (a wall of a trap) its farthest corner,
// which for a long wall is much less than its centre's distance plus its circle.
double reachFrom(const Obstacle& ob, double x, double y) {
  const double dx = ob.pose.p.x - x, dy = ob.pose.p.y - y;
  if (ob.type != ShapeType::Box || (dx == 0 && dy == 0)) return std::hypot(dx, dy) + ob.footprintRadius();
  const double c = std::cos(ob.pose.R.yaw()), s = std::sin(ob.pose.R.yaw());
  double reach = 0;
  for (double u : {-0.5 * ob.size.x, 0.5 * ob.size.x})
    for (double v : {-0.5 * ob.size.y, 0.5 * ob.size.y})
      reach = std::max(reach, std::hypot(dx + c * u - s * v, dy + s * u + c * v));
  return reach;
}

}  // namespace

std::vector<std::string> SimConfig::validate() const {
  std::vector<std::string> errors;
  auto positive = [&](const char* name, double v) {
    if (!(std::isfinite(v) && v > 0)) {
      std::ostringstream m;
      m << name << " must be a finite number > 0, got " << v;
      errors.push_back(m.str());
    }
  };
  auto non_negative = [&](const char* name, double v) {
    if (!(std::isfinite(v) && v >= 0)) {
      std::ostringstream m;
      m << name << " must be a finite number >= 0, got " << v;
      errors.push_back(m.str());
    }
  };
  positive("control_period", control_period);
  positive("physics/step_size", physics_step);
  if (control_period > 0 && physics_step > 0) {
    const double n = control_period / physics_step;
    if (std::abs(n - std::round(n)) > 1e-6 || n > 10000)
      errors.push_back("physics/step_size must divide control_period into a whole number of steps (at most 10000)");
  }
  positive("robot/max_linear", robot.max_linear);
  positive("robot/max_angular", robot.max_angular);
  positive("robot/wheel_radius", robot.wheel_radius);
  positive("robot/wheel_separation", robot.wheel_separation);
  positive("robot/wheel_torque", robot.wheel_torque);
  positive("robot/radius", robot.radius);
  positive("robot/sensor_radius", robot.sensor_radius);
  positive("robot/sensor_height", robot.sensor_height);
  non_negative("odom/wheel_noise", odom.wheel_noise);
  if (!(std::abs(odom.wheel_radius_bias) < 0.5))
    errors.push_back("odom/wheel_radius_bias must lie in (-0.5, 0.5)");
  if (lidar.rings < 1 || lidar.rings > 128) errors.push_back("lidar/rings must be in [1, 128]");
  if (lidar.samples < 2 || lidar.samples > 4096) errors.push_back("lidar/samples must be in [2, 4096]");
  if (!(lidar.vertical_fov >= 0 && lidar.vertical_fov < M_PI)) errors.push_back("lidar/vertical_fov must be in [0, 180) degrees");
  if (!(lidar.horizontal_fov > 0 && lidar.horizontal_fov <= 2 * M_PI))
    errors.push_back("lidar/horizontal_fov must be in (0, 360] degrees");
  positive("lidar/max_range", lidar.max_range);
  non_negative("lidar/min_range", lidar.min_range);
  if (lidar.min_range >= lidar.max_range) errors.push_back("lidar/min_range must be below lidar/max_range");
  non_negative("lidar/noise_stddev", lidar.noise_stddev);
  if (lidar.state_sectors < 1 || lidar.state_sectors > lidar.samples)
    errors.push_back("lidar/state_sectors must be in [1, lidar/samples]");
  non_negative("reset/min_goal_distance", reset.min_goal_distance);
  non_negative("reset/max_goal_distance", reset.max_goal_distance);
  non_negative("reset/margin", reset.margin);
  if (reset.max_goal_distance > 0 && reset.max_goal_distance < reset.min_goal_distance)
    errors.push_back("reset/max_goal_distance must be 0 (unbounded) or >= reset/min_goal_distance");
  if (reset.max_tries < 1) errors.push_back("reset/max_tries must be >= 1");
  auto range = [&](const char* name, const Range& r, double min, double max) {
    if (!r.set() && std::isnan(r.hi)) return;
    if (!(r.lo >= min && r.hi <= max && r.lo <= r.hi)) {
      std::ostringstream m;
      m << "perturb/" << name << " must be [lo, hi] with " << min << " <= lo <= hi <= " << max << ", got [" << r.lo
        << ", " << r.hi << "]";
      errors.push_back(m.str());
    }
  };
  range("lidar_noise", perturb.lidar_noise, 0, 1);
  range("dropout", perturb.dropout, 0, 1);
  range("latency", perturb.latency, 0, 20);
  range("wheel_noise", perturb.wheel_noise, 0, 1);
  range("friction", perturb.friction, 0.05, 10);
  range("mass", perturb.mass, 0.5, 1000);
  range("torque", perturb.torque, 0.05, 1000);
  non_negative("state/floor", state.floor);
  positive("state/top", state.top);
  if (state.floor >= state.top) errors.push_back("state/floor must be below state/top");
  return errors;
}

struct Simulator::Ode {
  dWorldID world = nullptr;
  dSpaceID static_space = nullptr;
  dSpaceID robot_space = nullptr;
  dSpaceID mover_space = nullptr;  // kinematic geoms, moved every physics step
  dJointGroupID contacts = nullptr;
  dBodyID chassis = nullptr, wheel_left = nullptr, wheel_right = nullptr;
  dJointID hinge_left = nullptr, hinge_right = nullptr;
  std::vector<dGeomID> obstacle_geoms;
  std::vector<dTriMeshDataID> mesh_data;  // ODE reads the mesh's own arrays through these: World owns them
  std::map<dGeomID, GeomInfo> info;
  double chassis_z = 0;  // chassis centre above base_link
  double wheel_mu = 1.0;  // the episode's wheel-ground friction
  // Filled by the near callback during one physics step.
  bool touched = false, touched_moving = false;
  // The contact points made into joints this physics step: ODE reports one point twice where two triangles share
  // an edge or a box stands in a mesh, and two identical rows make its LCP singular ("LCP internal error").
  std::vector<dContactGeom> made;
  const Obstacle* touched_obstacle = nullptr;

  ~Ode() {
    if (contacts) dJointGroupDestroy(contacts);
    if (robot_space) dSpaceDestroy(robot_space);
    if (mover_space) dSpaceDestroy(mover_space);
    if (static_space) dSpaceDestroy(static_space);
    for (dTriMeshDataID d : mesh_data) dGeomTriMeshDataDestroy(d);  // after the geoms that use them
    if (world) dWorldDestroy(world);
  }

  // Same bodies, same point, same normal: the same constraint row. Points a millimetre apart are not merged (a
  // face's corners are), only what agrees to well under the solver's tolerance.
  bool isDuplicate(const dContactGeom& g) const {
    const dBodyID b1 = dGeomGetBody(g.g1), b2 = dGeomGetBody(g.g2);
    for (const dContactGeom& m : made) {
      const dBodyID m1 = dGeomGetBody(m.g1), m2 = dGeomGetBody(m.g2);
      if (!((m1 == b1 && m2 == b2) || (m1 == b2 && m2 == b1))) continue;
      const double d2 = (g.pos[0] - m.pos[0]) * (g.pos[0] - m.pos[0]) + (g.pos[1] - m.pos[1]) * (g.pos[1] - m.pos[1]) +
                        (g.pos[2] - m.pos[2]) * (g.pos[2] - m.pos[2]);
      const double dot = g.normal[0] * m.normal[0] + g.normal[1] * m.normal[1] + g.normal[2] * m.normal[2];
      // A pair seen the other way round has its normal flipped.
      const double same = (m1 == b1 && m2 == b2) ? dot : -dot;
      if (d2 < 1e-12 && same > 1.0 - 1e-9) return true;
    }
    return false;
  }

  void emptyContacts() {
    dJointGroupEmpty(contacts);
    made.clear();
  }

  static void nearCallback(void* data, dGeomID a, dGeomID b) {
    auto* self = static_cast<Ode*>(data);
    if (dGeomIsSpace(a) || dGeomIsSpace(b)) {
      dSpaceCollide2(a, b, data, &nearCallback);
      return;
    }
    const auto ia = self->info.find(a), ib = self->info.find(b);
    if (ia == self->info.end() || ib == self->info.end()) return;
    const GeomInfo* ra = &ia->second;
    const GeomInfo* rb = &ib->second;
    if (ra->kind == GeomKind::Ground || ra->kind == GeomKind::Obstacle) std::swap(ra, rb), std::swap(a, b);
    // a is now the robot part, b the environment.
    const bool ground = rb->kind == GeomKind::Ground;
    // The chassis box covers the wheels; the sensor stands above it, where a table top catches it.
    if (ground ? ra->kind == GeomKind::Sensor : (ra->kind != GeomKind::Chassis && ra->kind != GeomKind::Sensor)) return;
    dContact contact[4];
    const int n = dCollide(a, b, 4, &contact[0].geom, sizeof(dContact));
    if (n == 0) return;
    if (!ground) {
      self->touched = true;
      self->touched_moving = self->touched_moving || (rb->obstacle && rb->obstacle->moving);
      if (!self->touched_obstacle) self->touched_obstacle = rb->obstacle;
    }
    for (int i = 0; i < n; ++i) {
      if (self->isDuplicate(contact[i].geom)) continue;
      self->made.push_back(contact[i].geom);
      dSurfaceParameters& s = contact[i].surface;
      s.mode = dContactSoftCFM | dContactSoftERP | dContactApprox1;
      s.mu = ra->kind == GeomKind::Wheel ? self->wheel_mu : (ra->kind == GeomKind::Caster ? 0.0 : 0.3);
      s.soft_cfm = 1e-4;
      s.soft_erp = 0.4;
      dJointID j = dJointCreateContact(self->world, self->contacts, &contact[i]);
      dJointAttach(j, dGeomGetBody(a), dGeomGetBody(b));
    }
  }
};

Simulator::Simulator(World world, const SimConfig& config) : world_(std::move(world)), config_(config) {
  const auto errors = config_.validate();
  if (!errors.empty()) {
    std::string msg = "invalid simulator parameters:";
    for (const auto& e : errors) msg += "\n  " + e;
    throw SimError(msg);
  }
  initOde();
  if (world_.hasMovers()) {
    std::vector<Obstacle> fixed;
    for (const auto& ob : world_.obstacles)
      if (!ob.movable) fixed.push_back(ob);
    movers_ = std::make_unique<Movers>(world_.actors, world_.mover_groups, fixed);
    mover_offset_ = world_.obstacles.size();
    // Appended once, before anything keeps a pointer into the vector: it never grows again.
    for (auto& ob : movers_->obstacles()) world_.obstacles.push_back(ob);
  }
  file_poses_ = world_.obstacles;
  ode_ = std::make_unique<Ode>();
  ode_->world = dWorldCreate();
  dWorldSetGravity(ode_->world, 0, 0, -9.81);
  dWorldSetERP(ode_->world, 0.2);
  dWorldSetCFM(ode_->world, 1e-5);
  ode_->static_space = dHashSpaceCreate(nullptr);
  ode_->robot_space = dSimpleSpaceCreate(nullptr);
  ode_->mover_space = dSimpleSpaceCreate(nullptr);
  ode_->contacts = dJointGroupCreate(0);
  ode_->info[dCreatePlane(ode_->static_space, 0, 0, 1, 0)] = {GeomKind::Ground, nullptr};
  for (const auto& ob : world_.obstacles) {
    dSpaceID space = ob.moving ? ode_->mover_space : ode_->static_space;
    dGeomID g = ob.type == ShapeType::Box      ? dCreateBox(space, ob.size.x, ob.size.y, ob.size.z)
                : ob.type == ShapeType::Sphere ? dCreateSphere(space, ob.size.x)
                : ob.type == ShapeType::Mesh   ? createTriMesh(space, *ob.mesh, ode_->mesh_data)
                                               : dCreateCylinder(space, ob.size.x, ob.size.z);
    setGeomPose(g, ob.pose);
    ode_->obstacle_geoms.push_back(g);
    ode_->info[g] = {GeomKind::Obstacle, &ob};
  }
  lidar_ = std::make_unique<Lidar>(config_.lidar, world_.obstacles);
  episode_ = configured();
  reseed(config_.seed);
}

Simulator::~Simulator() { destroyRobot(); }

void Simulator::reseed(std::uint64_t seed) {
  // Separate streams: asking for a cloud or drawing a goal never shifts the scan noise.
  auto seq = [seed](std::uint32_t id) {
    return std::seed_seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32), id};
  };
  auto s1 = seq(1), s2 = seq(2), s3 = seq(3), s4 = seq(4), s5 = seq(5), s6 = seq(6), s7 = seq(7);
  placement_rng_.seed(s1);
  perturb_rng_.seed(s7);
  mover_rng_.seed(s5);
  state_noise_.seed(s6);
  scan_noise_.seed(s2);
  cloud_noise_.seed(s3);
  odom_noise_.seed(s4);
  dRandSetSeed(static_cast<unsigned long>(seed));
}

void Simulator::destroyRobot() {
  if (!ode_ || !ode_->chassis) return;
  for (dJointID j : {ode_->hinge_left, ode_->hinge_right}) dJointDestroy(j);
  for (dBodyID b : {ode_->chassis, ode_->wheel_left, ode_->wheel_right}) {
    for (dGeomID g = dBodyGetFirstGeom(b); g;) {
      dGeomID next = dBodyGetNextGeom(g);
      ode_->info.erase(g);
      dGeomDestroy(g);
      g = next;
    }
    dBodyDestroy(b);
  }
  ode_->chassis = ode_->wheel_left = ode_->wheel_right = nullptr;
}

void Simulator::buildRobot(const Pose2D& start) {
  destroyRobot();
  const RobotConfig& rc = config_.robot;
  const Transform base = Transform::planar(start.x, start.y, start.yaw);
  // The chassis box hangs between the axle and the top plate; its lower face clears the ground.
  ode_->chassis_z = rc.wheel_radius + 0.5 * rc.chassis_height - 0.03;
  dMass m;

  ode_->chassis = dBodyCreate(ode_->world);
  const Vec3 cp = base.apply(Vec3(kChassisX, 0, ode_->chassis_z));
  dBodySetPosition(ode_->chassis, cp.x, cp.y, cp.z);
  dMatrix3 R;
  dRFromAxisAndAngle(R, 0, 0, 1, start.yaw);
  dBodySetRotation(ode_->chassis, R);
  dMassSetBoxTotal(&m, episode_.mass, rc.chassis_length, rc.chassis_width, rc.chassis_height);
  dBodySetMass(ode_->chassis, &m);
  dGeomID box = dCreateBox(ode_->robot_space, rc.chassis_length, rc.chassis_width, rc.chassis_height);
  dGeomSetBody(box, ode_->chassis);
  ode_->info[box] = {GeomKind::Chassis, nullptr};
  // Rear caster: a frictionless sphere on the chassis keeps the robot level.
  const double caster_r = 0.04;
  dGeomID caster = dCreateSphere(ode_->robot_space, caster_r);
  dGeomSetBody(caster, ode_->chassis);
  dGeomSetOffsetPosition(caster, -0.5 * rc.chassis_length + 0.06, 0, caster_r - ode_->chassis_z);
  ode_->info[caster] = {GeomKind::Caster, nullptr};
  // The sensor and its mast, massless on the chassis: the chassis box ends at the top plate (0.27 m), so without
  // it the robot would drive under anything above that and its Velodyne through it.
  const double plate = ode_->chassis_z + 0.5 * rc.chassis_height;
  const double sensor_top = config_.lidar.mount.p.z + 0.5 * rc.sensor_height;
  if (sensor_top > plate) {
    dGeomID sensor = dCreateCylinder(ode_->robot_space, rc.sensor_radius, sensor_top - plate);
    dGeomSetBody(sensor, ode_->chassis);
    dGeomSetOffsetPosition(sensor, config_.lidar.mount.p.x - kChassisX, 0, 0.5 * (plate + sensor_top) - ode_->chassis_z);
    ode_->info[sensor] = {GeomKind::Sensor, nullptr};
  }

  auto wheel = [&](double side, dBodyID& body, dJointID& hinge) {
    body = dBodyCreate(ode_->world);
    const Vec3 wp = base.apply(Vec3(0, side * 0.5 * rc.wheel_separation, rc.wheel_radius));
    dBodySetPosition(body, wp.x, wp.y, wp.z);
    dBodySetRotation(body, R);
    dMassSetCylinderTotal(&m, rc.wheel_mass, 2, rc.wheel_radius, 0.05);  // axis along body y
    dBodySetMass(body, &m);
    // A sphere touches flat ground in one point, which keeps rolling contact stable.
    dGeomID g = dCreateSphere(ode_->robot_space, rc.wheel_radius);
    dGeomSetBody(g, body);
    ode_->info[g] = {GeomKind::Wheel, nullptr};
    hinge = dJointCreateHinge(ode_->world, nullptr);
    dJointAttach(hinge, ode_->chassis, body);
    dJointSetHingeAnchor(hinge, wp.x, wp.y, wp.z);
    // ODE measures the hinge rate of body1 (chassis) against body2 (wheel): with the axis
    // pointing right, a positive motor velocity rolls the wheel forward.
    const Vec3 axis = base.R * Vec3(0, -1, 0);
    dJointSetHingeAxis(hinge, axis.x, axis.y, axis.z);
    dJointSetHingeParam(hinge, dParamFMax, episode_.torque);
    dJointSetHingeParam(hinge, dParamVel, 0.0);
  };
  wheel(+1.0, ode_->wheel_left, ode_->hinge_left);
  wheel(-1.0, ode_->wheel_right, ode_->hinge_right);
}

void Simulator::checkFree(const char* what, double x, double y, bool include_movable) const {
  if (!std::isfinite(x) || !std::isfinite(y)) throw SimError(std::string(what) + " is not finite");
  const auto b = world_.bounds();  // the walls' extent; a world without obstacles has none
  if (std::isfinite(b[0]) && (x < b[0] || x > b[2] || y < b[1] || y > b[3])) {
    std::ostringstream m;
    m << what << " (" << x << ", " << y << ") lies outside the world, whose obstacles span [" << b[0] << ", " << b[2]
      << "] x [" << b[1] << ", " << b[3] << "] m";
    throw SimError(m.str());
  }
  std::string nearest;
  const double d = world_.clearance(x, y, &nearest, include_movable);
  if (d < config_.robot.radius) {
    std::ostringstream m;
    m << what << " (" << x << ", " << y << ") lies inside or within " << config_.robot.radius
      << " m of obstacle '" << nearest << "'";
    throw SimError(m.str());
  }
  std::string actor;
  if (actorGapAtStart(world_.actors, x, y, &actor) < config_.robot.radius) {
    std::ostringstream m;
    m << what << " (" << x << ", " << y << ") lies inside or within " << config_.robot.radius << " m of actor '"
      << actor << "' where it stands at t = 0";
    throw SimError(m.str());
  }
}

bool Simulator::clearOfActors(double x, double y, double need) const {
  return world_.actors.empty() || actorGapAtStart(world_.actors, x, y) >= need;
}

void Simulator::placeMovers(const Pose2D& start, const std::array<double, 2>& goal) {
  if (!movers_) return;
  std::vector<const Obstacle*> movable;
  for (const auto& ob : world_.obstacles)
    if (ob.movable) movable.push_back(&ob);
  movers_->reset(mover_rng_, movable, {start.x, start.y}, goal, config_.robot.radius);
  syncMovers(true);
}

void Simulator::syncMovers(bool resized) {
  movers_->place(world_.obstacles, mover_offset_);
  for (std::size_t i = mover_offset_; i < world_.obstacles.size(); ++i) {
    const Obstacle& ob = world_.obstacles[i];
    dGeomID g = ode_->obstacle_geoms[i];
    if (resized && ob.type == ShapeType::Box) dGeomBoxSetLengths(g, ob.size.x, ob.size.y, ob.size.z);
    if (resized && ob.type == ShapeType::Cylinder) dGeomCylinderSetParams(g, ob.size.x, ob.size.z);
    setGeomPose(g, ob.pose);
  }
}

std::array<double, 4> Simulator::drawRegion() const {
  if (world_.randomizer.enabled)
    return {world_.randomizer.xmin, world_.randomizer.ymin, world_.randomizer.xmax, world_.randomizer.ymax};
  const auto b = world_.bounds();
  if (!std::isfinite(b[0])) throw SimError(world_.file + " has no obstacles that bound a random draw: give a start and a goal");
  return b;
}

Pose2D Simulator::drawStart() {
  const auto b = drawRegion();
  std::uniform_real_distribution<double> ux(b[0], b[2]), uy(b[1], b[3]), uyaw(-M_PI, M_PI);
  for (int i = 0; i < config_.reset.max_tries; ++i) {
    Pose2D p{ux(placement_rng_), uy(placement_rng_), uyaw(placement_rng_)};
    const double need = config_.robot.radius + config_.reset.margin;
    if (world_.clearance(p.x, p.y, nullptr, false) >= need && clearOfActors(p.x, p.y, need)) return p;
  }
  throw SimError("could not draw a free start pose in " + world_.file + " after reset/max_tries attempts");
}

std::array<double, 2> Simulator::drawGoal(const Pose2D& start, double max_distance) {
  const auto b = drawRegion();
  std::uniform_real_distribution<double> ux(b[0], b[2]), uy(b[1], b[3]);
  const double lo = config_.reset.min_goal_distance;
  const double hi = max_distance > 0 ? max_distance : kNoHit;
  if (hi < lo) throw SimError("max_goal_distance is below reset/min_goal_distance");
  for (int i = 0; i < config_.reset.max_tries; ++i) {
    const double x = ux(placement_rng_), y = uy(placement_rng_);
    const double d = std::hypot(x - start.x, y - start.y);
    if (d < lo || d > hi) continue;
    const double need = config_.robot.radius + config_.reset.margin;
    if (world_.clearance(x, y, nullptr, false) >= need && clearOfActors(x, y, need)) return {x, y};
  }
  throw SimError("could not draw a free goal in " + world_.file + " at the configured reset/*_goal_distance");
}

void Simulator::placeMovables(const Pose2D& start, const std::array<double, 2>& goal) {
  if (!world_.randomizer.enabled) return;
  const Randomizer& rz = world_.randomizer;
  // Each model moves rigidly: all its collisions keep their pose relative to the first one.
  std::map<std::string, std::vector<std::size_t>> models, partitions;
  for (std::size_t i = 0; i < world_.obstacles.size(); ++i) {
    const Obstacle& ob = world_.obstacles[i];
    if (!ob.movable) continue;
    const bool partition = !rz.partition_prefix.empty() && ob.model.rfind(rz.partition_prefix, 0) == 0;
    (partition ? partitions : models)[ob.model].push_back(i);
  }
  std::vector<std::pair<Vec3, double>> placed;  // centre, radius
  // Partitions first, so that the boxes keep off their doors. A world without partitions draws nothing here and
  // every box lands where it always did.
  if (!partitions.empty()) placePartitions(partitions, start, goal, placed);
  // And where there are partitions, every re-placed model keeps a lane free beside a partition or a fixed obstacle
  // where it otherwise keeps 5 cm: a partition narrows the world to bands, and in a band a trap 5 cm from a fixed
  // block sealed off the start or the goal (3 episodes of 40, by ReachGrid). Between two re-placed models it keeps
  // 5 cm still, which their circles of room exceed: a lane there parked a third of them. A world without
  // partitions keeps its 5 cm and its every draw.
  std::vector<const Obstacle*> partition_walls;
  for (const auto& [model, idx] : partitions)
    for (std::size_t i : idx) partition_walls.push_back(&world_.obstacles[i]);
  const double gap = partitions.empty() ? 0.05 : 2 * config_.robot.radius + 0.2;
  std::uniform_real_distribution<double> ux(rz.xmin, rz.xmax), uy(rz.ymin, rz.ymax), uyaw(-M_PI, M_PI);
  for (const auto& [model, idx] : models) {
    // The draw puts the model's first collision at (x, y, yaw); the room it needs is a circle about the model's
    // own origin, which for a box or a table is that collision's centre (offset 0, every draw as it always was)
    // and for walls that make a trap or a corridor lies between them.
    const Transform ref = file_poses_[idx.front()].pose;
    const Obstacle& first = file_poses_[idx.front()];
    const bool known = std::isfinite(first.model_x) && std::isfinite(first.model_y);
    const double ox = known ? first.model_x : ref.p.x, oy = known ? first.model_y : ref.p.y;
    const double ref_yaw = ref.R.yaw();
    const double lx = std::cos(ref_yaw) * (ox - ref.p.x) + std::sin(ref_yaw) * (oy - ref.p.y);
    const double ly = -std::sin(ref_yaw) * (ox - ref.p.x) + std::cos(ref_yaw) * (oy - ref.p.y);
    double radius = 0;
    for (std::size_t i : idx) radius = std::max(radius, reachFrom(file_poses_[i], ox, oy));
    bool ok = false;
    Transform delta;
    for (int attempt = 0; attempt < config_.reset.max_tries && !ok; ++attempt) {
      const double x = ux(placement_rng_), y = uy(placement_rng_), yaw = uyaw(placement_rng_);
      const double cx = x + std::cos(yaw) * lx - std::sin(yaw) * ly, cy = y + std::sin(yaw) * lx + std::cos(yaw) * ly;
      const double keep = radius + config_.robot.radius + rz.clearance;
      if (std::hypot(cx - start.x, cy - start.y) < keep || std::hypot(cx - goal[0], cy - goal[1]) < keep) continue;
      if (world_.clearance(cx, cy, nullptr, false) < radius + gap) continue;
      if (actorPathGap(world_.actors, cx, cy) < radius + 0.05) continue;  // an actor never walks through a box
      if (std::any_of(partition_walls.begin(), partition_walls.end(),
                      [&](const Obstacle* w) { return w->planarDistance(cx, cy) < radius + gap; }))
        continue;
      ok = std::all_of(placed.begin(), placed.end(), [&](const auto& p) {
        return std::hypot(p.first.x - cx, p.first.y - cy) >= p.second + radius + 0.05;
      });
      if (ok) {
        delta = Transform::planar(x, y, yaw) * Transform::planar(ref.p.x, ref.p.y, ref_yaw).inverse();
        placed.push_back({Vec3(cx, cy, 0), radius});
      }
    }
    // A box that finds no place is parked far outside the world rather than left in the way.
    if (!ok) delta = Transform::planar(1e4 + 10.0 * placed.size(), 1e4, 0);
    moveModel(idx, delta, ox, oy);
  }
}

void Simulator::moveModel(const std::vector<std::size_t>& idx, const Transform& delta, double ox, double oy) {
  const Vec3 origin = delta.apply(Vec3(ox, oy, 0));
  for (std::size_t i : idx) {
    world_.obstacles[i].model_x = origin.x, world_.obstacles[i].model_y = origin.y;
    world_.obstacles[i].pose = delta * file_poses_[i].pose;
    setGeomPose(ode_->obstacle_geoms[i], world_.obstacles[i].pose);
  }
}

void Simulator::placePartitions(const std::map<std::string, std::vector<std::size_t>>& partitions,
                                const Pose2D& start, const std::array<double, 2>& goal,
                                std::vector<std::pair<Vec3, double>>& placed) {
  const Randomizer& rz = world_.randomizer;
  const double cx = 0.5 * (rz.xmin + rz.xmax), cy = 0.5 * (rz.ymin + rz.ymax);
  const double turn = std::uniform_int_distribution<int>(0, 3)(placement_rng_) * 0.5 * M_PI;
  std::uniform_real_distribution<double> uslide(-rz.partition_slide, rz.partition_slide),
      ushift(-rz.partition_shift, rz.partition_shift);
  const double keep = config_.robot.radius + rz.clearance;
  std::vector<Vec3> doors;  // of the partitions placed so far, all parallel
  for (const auto& [model, idx] : partitions) {
    const Obstacle& first = file_poses_[idx.front()];
    const double ox = first.model_x, oy = first.model_y;
    // Half the door's width: its centre is the model's origin, so the nearest wall end is that far.
    double door = kNoHit;
    for (std::size_t i : idx) door = std::min(door, file_poses_[i].planarDistance(ox, oy));
    const double yaw = first.pose.R.yaw() + turn;
    const double ax = std::cos(yaw), ay = std::sin(yaw);
    // The turned origin, before its slide and shift.
    const double tx = cx + std::cos(turn) * (ox - cx) - std::sin(turn) * (oy - cy);
    const double ty = cy + std::sin(turn) * (ox - cx) + std::cos(turn) * (oy - cy);
    // A robot passes the door even with a fixed obstacle or a box beside it.
    const double door_room = door + 2 * config_.robot.radius + 0.1;
    bool ok = false;
    Transform delta;
    for (int attempt = 0; attempt < config_.reset.max_tries && !ok; ++attempt) {
      const double u = uslide(placement_rng_), v = ushift(placement_rng_);
      const double nx = tx + u * ax - v * ay, ny = ty + u * ay + v * ax;
      if (nx < rz.xmin + door || nx > rz.xmax - door || ny < rz.ymin + door || ny > rz.ymax - door) continue;
      if (world_.clearance(nx, ny, nullptr, false) < door_room) continue;
      // Two parallel partitions closer than this would leave a strip between them that no robot drives along.
      if (std::any_of(doors.begin(), doors.end(), [&](const Vec3& l) {
            const double across = -ay * (nx - l.x) + ax * (ny - l.y);
            return std::abs(across) < 2 * keep;
          }))
        continue;
      const Transform d = Transform::planar(nx, ny, turn) * Transform::planar(ox, oy, 0).inverse();
      ok = std::all_of(idx.begin(), idx.end(), [&](std::size_t i) {
        Obstacle wall = file_poses_[i];
        wall.pose = d * wall.pose;
        return wall.planarDistance(start.x, start.y) >= keep && wall.planarDistance(goal[0], goal[1]) >= keep;
      });
      if (ok) {
        delta = d;
        doors.push_back(Vec3(nx, ny, 0));
        placed.push_back({Vec3(nx, ny, 0), door_room});
      }
    }
    // Parked as a box is: the episode is drawn without it rather than with a start or goal in its wall.
    if (!ok) delta = Transform::planar(1e4 + 50.0 * doors.size(), -1e4, 0) * Transform::planar(ox, oy, 0).inverse();
    moveModel(idx, delta, ox, oy);
  }
}

const Observation& Simulator::reset(const ResetOptions& request) {
  if (!(request.max_goal_distance >= 0) || !std::isfinite(request.max_goal_distance)) {
    std::ostringstream m;
    m << "max_goal_distance must be >= 0 m (0: reset/max_goal_distance's), got " << request.max_goal_distance;
    throw SimError(m.str());
  }
  if (request.seed) reseed(*request.seed);
  if (request.state_source) config_.state.source = *request.state_source;
  // Movables are placed after start and goal, so they are judged against the fixed obstacles only here.
  auto fixedFree = [&](const char* what, double x, double y) { checkFree(what, x, y, !world_.randomizer.enabled); };
  Pose2D start;
  if (request.start) {
    start = *request.start;
    if (!std::isfinite(start.yaw)) throw SimError("start yaw is not finite");
    fixedFree("start", start.x, start.y);
  } else {
    start = drawStart();
  }
  std::array<double, 2> goal;
  if (request.goal) {
    goal = *request.goal;
    fixedFree("goal", goal[0], goal[1]);
  } else {
    goal = drawGoal(start, request.max_goal_distance > 0 ? request.max_goal_distance : config_.reset.max_goal_distance);
  }
  placeMovables(start, goal);
  placeMovers(start, goal);
  checkFree("start", start.x, start.y);
  checkFree("goal", goal[0], goal[1]);

  drawPerturbation();
  ode_->emptyContacts();
  buildRobot(start);
  obs_ = Observation{};
  sector_history_.clear();
  obs_.goal_x = goal[0];
  obs_.goal_y = goal[1];
  // A reset takes one control period of sim time, so stamps stay strictly increasing
  // and tf never sees two poses at one instant.
  time_ns_ += periodNs();
  obs_.time_ns = time_ns_;
  ready_ = true;
  observe();
  return obs_;
}

const Observation& Simulator::step(double linear, double angular) {
  if (!ready_) throw SimError("step before reset: call reset first", "step_before_reset");
  if (!std::isfinite(linear) || !std::isfinite(angular)) {
    std::ostringstream m;
    m << "command (" << linear << ", " << angular << ") is not finite; refused";
    throw SimError(m.str(), "nonfinite_command");
  }
  const RobotConfig& rc = config_.robot;
  const double v = std::clamp(linear, 0.0, rc.max_linear);
  const double w = std::clamp(angular, -rc.max_angular, rc.max_angular);
  obs_.command_clamped = v != linear || w != angular;
  obs_.command_linear = v;
  obs_.command_angular = w;
  const double half_track = 0.5 * rc.wheel_separation;
  dJointSetHingeParam(ode_->hinge_left, dParamVel, (v - w * half_track) / rc.wheel_radius);
  dJointSetHingeParam(ode_->hinge_right, dParamVel, (v + w * half_track) / rc.wheel_radius);

  const int substeps = static_cast<int>(std::lround(config_.control_period / config_.physics_step));
  ode_->touched = ode_->touched_moving = false;
  ode_->touched_obstacle = nullptr;
  double turned_left = 0, turned_right = 0;  // wheel rotation this period, as encoders count it
  // Movers move at 10 Hz (a 1.2 m/s mover 12 cm a move, less than any mover or the chassis is wide, so nothing
  // passes through anything between two moves), and contacts are looked for at every physics step. Moving them at
  // every physics step cost a third of the core's rate with 20 of them.
  const int every = std::max(1, static_cast<int>(std::lround(kMoverPeriod / config_.physics_step)));
  for (int i = 0; i < substeps; ++i) {
    if (movers_) {
      if (i % every == 0) {
        movers_->advance(every * config_.physics_step, mover_rng_);
        syncMovers(false);
      }
      dSpaceCollide2(reinterpret_cast<dGeomID>(ode_->robot_space), reinterpret_cast<dGeomID>(ode_->mover_space),
                     ode_.get(), &Ode::nearCallback);
    }
    dSpaceCollide2(reinterpret_cast<dGeomID>(ode_->robot_space), reinterpret_cast<dGeomID>(ode_->static_space),
                   ode_.get(), &Ode::nearCallback);
    dWorldStep(ode_->world, config_.physics_step);
    ode_->emptyContacts();
    turned_left += dJointGetHingeAngleRate(ode_->hinge_left) * config_.physics_step;
    turned_right += dJointGetHingeAngleRate(ode_->hinge_right) * config_.physics_step;
  }
  obs_.wheel_angle_left += turned_left;
  obs_.wheel_angle_right += turned_right;

  // Encoder odometry: per-wheel travel with relative noise and a radius mismatch.
  const OdomConfig& oc = config_.odom;
  double dl = turned_left * rc.wheel_radius * (1.0 + oc.wheel_radius_bias);
  double dr = turned_right * rc.wheel_radius * (1.0 - oc.wheel_radius_bias);
  if (episode_.wheel_noise > 0) {
    dl += std::abs(dl) * episode_.wheel_noise * odom_noise_();
    dr += std::abs(dr) * episode_.wheel_noise * odom_noise_();
  }
  const double ds = 0.5 * (dl + dr), dth = (dr - dl) / rc.wheel_separation;
  const double mid = obs_.odom.yaw + 0.5 * dth;
  obs_.odom.x += ds * std::cos(mid);
  obs_.odom.y += ds * std::sin(mid);
  obs_.odom.yaw = wrapAngle(obs_.odom.yaw + dth);
  obs_.odom_linear = ds / config_.control_period;
  obs_.odom_angular = dth / config_.control_period;

  obs_.collision = ode_->touched;
  obs_.collision_with = ode_->touched_obstacle ? ode_->touched_obstacle->name : "";
  obs_.collision_moving = ode_->touched_moving;
  obs_.step += 1;
  time_ns_ += periodNs();
  obs_.time_ns = time_ns_;
  observe();
  return obs_;
}

void Simulator::observe() {
  const Transform chassis = bodyTransform(ode_->chassis);
  obs_.base = chassis * Transform{Vec3(-kChassisX, 0, -ode_->chassis_z), Rot3{}};
  obs_.pose = {obs_.base.p.x, obs_.base.p.y, obs_.base.R.yaw()};
  const dReal* lv = dBodyGetLinearVel(ode_->chassis);
  const dReal* av = dBodyGetAngularVel(ode_->chassis);
  const Vec3 body_v = chassis.R.transposed() * Vec3(lv[0], lv[1], lv[2]);
  const Vec3 body_w = chassis.R.transposed() * Vec3(av[0], av[1], av[2]);
  obs_.linear_velocity = body_v.x;
  obs_.angular_velocity = body_w.z;
  obs_.goal_distance = std::hypot(obs_.goal_x - obs_.pose.x, obs_.goal_y - obs_.pose.y);
  obs_.heading_error = wrapAngle(std::atan2(obs_.goal_y - obs_.pose.y, obs_.goal_x - obs_.pose.x) - obs_.pose.yaw);
  obs_.mover_distance = movers_ ? movers_->nearest(obs_.pose.x, obs_.pose.y) - config_.robot.radius : kNoHit;
  lidar_->planarScan(sensorPose(), scan_noise_, obs_.scan);
  if (config_.state.source == StateSource::Cloud) {
    lidar_->projectedScan(sensorPose(), state_noise_, config_.state.floor, config_.state.top, projected_);
    obs_.sectors = lidar_->sectorMinima(projected_);
  } else {
    obs_.sectors = lidar_->sectorMinima(obs_.scan);
  }
  if (episode_.latency > 0) {
    // The state as the policy gets it `latency` periods late; the scan, the cloud and the pose are on time.
    sector_history_.push_back(obs_.sectors);
    while (static_cast<int>(sector_history_.size()) > episode_.latency + 1) sector_history_.pop_front();
    obs_.sectors = sector_history_.front();
  }
}

Perturbation Simulator::configured() const {
  return Perturbation{config_.lidar.noise_stddev, 0.0, 0, config_.odom.wheel_noise, 1.0, config_.robot.chassis_mass,
                      config_.robot.wheel_torque};
}

void Simulator::drawPerturbation() {
  const PerturbConfig& p = config_.perturb;
  episode_ = configured();
  if (p.enabled) {
    // Every field is drawn, set or not, in one order: a range added later shifts none of the others' draws.
    auto uniform = [&] { return std::uniform_real_distribution<double>(0.0, 1.0)(perturb_rng_); };
    auto draw = [&](const Range& r, double& value) {
      const double u = uniform();
      if (r.set()) value = r.lo + u * (r.hi - r.lo);
    };
    draw(p.lidar_noise, episode_.lidar_noise);
    draw(p.dropout, episode_.dropout);
    // Whole periods from lo to hi, each as likely.
    const double u = uniform();
    if (p.latency.set()) {
      const int lo = static_cast<int>(std::ceil(p.latency.lo)), hi = static_cast<int>(std::floor(p.latency.hi));
      episode_.latency = std::max(0, std::min(hi, lo + static_cast<int>(std::floor(u * (hi - lo + 1)))));
    }
    draw(p.wheel_noise, episode_.wheel_noise);
    draw(p.friction, episode_.friction);
    draw(p.mass, episode_.mass);
    draw(p.torque, episode_.torque);
  }
  lidar_->perturb(episode_.lidar_noise, episode_.dropout);
  ode_->wheel_mu = episode_.friction;
}

void Simulator::cloud(std::vector<CloudPoint>& points) {
  if (!ready_) throw SimError("no cloud before reset");
  lidar_->cloud(sensorPose(), cloud_noise_, points);
}

}  // namespace drl_nav
