#include "drl_nav/sim/movers.h"

#include <algorithm>
#include <cmath>

namespace drl_nav {
namespace {

constexpr double kGap = 0.05;         // kept between a mover and anything it does not pass through
constexpr double kReached = 0.2;      // a patrol point or a pedestrian's target counts as reached within this
constexpr double kTurnRate = 2.5;     // rad/s a pedestrian turns at towards its target
constexpr double kGiveUp = 1.0;       // s blocked by another mover before a new target (or the way back)
constexpr double kParkX = 1e4;        // inactive movers wait far outside every world

double footprintGap(const MoverState& m, double x, double y) {
  const double dx = x - m.x, dy = y - m.y;
  if (m.shape == ShapeType::Cylinder) return std::hypot(dx, dy) - m.size.x;
  const double c = std::cos(m.yaw), s = std::sin(m.yaw);
  const double lx = std::abs(c * dx + s * dy) - 0.5 * m.size.x, ly = std::abs(-s * dx + c * dy) - 0.5 * m.size.y;
  const double outside = std::hypot(std::max(lx, 0.0), std::max(ly, 0.0));
  return outside > 0 ? outside : std::max(lx, ly);
}

// A pedestrian with nowhere to go: its target is where it stands.
void here(MoverState& m) {
  m.route.assign(1, std::array<double, 2>{m.x, m.y});
  m.next = 0;
}

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo == hi ? lo : std::uniform_real_distribution<double>(lo, hi)(rng);
}

}  // namespace

const char* behaviourName(MoverBehaviour b) {
  switch (b) {
    case MoverBehaviour::Scripted: return "scripted";
    case MoverBehaviour::Bounce: return "bounce";
    case MoverBehaviour::Patrol: return "patrol";
    case MoverBehaviour::Pedestrian: return "pedestrian";
  }
  return "?";
}

void ActorSpec::at(double t, double& x, double& y, double& yaw, double& vx, double& vy) const {
  vx = vy = 0;
  if (waypoints.empty()) {
    x = y = yaw = 0;
    return;
  }
  const Waypoint2D& first = waypoints.front();
  const double duration = waypoints.back().t - first.t;
  double local = auto_start ? t - delay_start : -1.0;
  if (local < 0 || duration <= 0) {
    x = first.x, y = first.y, yaw = first.yaw;
    return;
  }
  bool moving = true;
  if (loop) {
    local = std::fmod(local, duration);
  } else if (local >= duration) {
    local = duration, moving = false;
  }
  local += first.t;
  std::size_t k = 0;
  while (k + 2 < waypoints.size() && waypoints[k + 1].t <= local) ++k;
  const Waypoint2D &a = waypoints[k], &b = waypoints[k + 1];
  const double span = b.t - a.t, alpha = span > 0 ? std::clamp((local - a.t) / span, 0.0, 1.0) : 1.0;
  x = a.x + alpha * (b.x - a.x);
  y = a.y + alpha * (b.y - a.y);
  yaw = wrapAngle(a.yaw + alpha * wrapAngle(b.yaw - a.yaw));
  if (moving && span > 0) vx = (b.x - a.x) / span, vy = (b.y - a.y) / span;
}

ClearanceGrid::ClearanceGrid(const std::vector<Obstacle>& obstacles, double resolution) : res_(resolution) {
  if (obstacles.empty()) return;
  std::array<double, 4> b{{kNoHit, kNoHit, -kNoHit, -kNoHit}};
  for (const auto& ob : obstacles) {
    const auto f = ob.footprintBounds();
    b[0] = std::min(b[0], f[0]), b[1] = std::min(b[1], f[1]), b[2] = std::max(b[2], f[2]), b[3] = std::max(b[3], f[3]);
  }
  x0_ = b[0] - 0.5, y0_ = b[1] - 0.5;
  nx_ = static_cast<int>(std::ceil((b[2] + 0.5 - x0_) / res_)) + 1;
  ny_ = static_cast<int>(std::ceil((b[3] + 0.5 - y0_) / res_)) + 1;
  d_.resize(static_cast<std::size_t>(nx_) * ny_);
  for (int j = 0; j < ny_; ++j)
    for (int i = 0; i < nx_; ++i) {
      double best = kNoHit;
      for (const auto& ob : obstacles) best = std::min(best, ob.planarDistance(x0_ + i * res_, y0_ + j * res_));
      d_[static_cast<std::size_t>(j) * nx_ + i] = static_cast<float>(best);
    }
}

double ClearanceGrid::at(double x, double y) const {
  if (nx_ == 0) return kNoHit;
  const double fx = (x - x0_) / res_, fy = (y - y0_) / res_;
  const int i = static_cast<int>(std::floor(fx)), j = static_cast<int>(std::floor(fy));
  if (i < 0 || j < 0 || i >= nx_ - 1 || j >= ny_ - 1) return -1.0;
  const double ax = fx - i, ay = fy - j;
  const float* row = &d_[static_cast<std::size_t>(j) * nx_ + i];
  return (1 - ay) * ((1 - ax) * row[0] + ax * row[1]) + ay * ((1 - ax) * row[nx_] + ax * row[nx_ + 1]);
}

std::array<double, 2> ClearanceGrid::normal(double x, double y) const {
  const double gx = at(x + res_, y) - at(x - res_, y), gy = at(x, y + res_) - at(x, y - res_);
  const double n = std::hypot(gx, gy);
  return n > 0 ? std::array<double, 2>{gx / n, gy / n} : std::array<double, 2>{0, 0};
}

Movers::Movers(std::vector<ActorSpec> actors, std::vector<MoverGroup> groups, const std::vector<Obstacle>& fixed)
    : actors_(std::move(actors)), groups_(std::move(groups)) {
  for (std::size_t a = 0; a < actors_.size(); ++a) {
    MoverState m;
    m.name = actors_[a].name;
    m.behaviour = MoverBehaviour::Scripted;
    m.shape = actors_[a].shape;
    m.size = actors_[a].size;
    m.radius = actors_[a].footprintRadius();
    m.actor = static_cast<int>(a);
    states_.push_back(m);
  }
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    const MoverGroup& grp = groups_[g];
    for (int k = 0; k < grp.count_max; ++k) {
      MoverState m;
      m.name = grp.prefix + "_" + std::to_string(k);
      // A mixed group alternates: the shape of a collision body is fixed, its size is drawn per reset.
      m.shape = grp.cylinders && (!grp.boxes || k % 2 == 0) ? ShapeType::Cylinder : ShapeType::Box;
      m.group = static_cast<int>(g);
      m.size = m.shape == ShapeType::Cylinder ? Vec3(grp.size_max, grp.size_max, grp.height)
                                              : Vec3(2 * grp.size_max, 2 * grp.size_max, grp.height);
      states_.push_back(m);
    }
  }
  if (!states_.empty()) grid_ = ClearanceGrid(fixed, 0.05);
}

std::vector<Obstacle> Movers::obstacles() const {
  std::vector<Obstacle> out;
  for (std::size_t i = 0; i < states_.size(); ++i) {
    const MoverState& m = states_[i];
    Obstacle ob;
    ob.model = m.name;
    ob.name = m.actor >= 0 ? actors_[m.actor].collision : m.name + "::link::collision";
    ob.type = m.shape;
    ob.size = m.size;
    ob.moving = true;
    ob.pose = Transform::planar(kParkX + 10.0 * i, kParkX, 0.0, 0.5 * m.size.z);
    out.push_back(ob);
  }
  return out;
}

double Movers::staticGap(const MoverState& m, double x, double y) const {
  if (m.group >= 0) {
    const MoverGroup& g = groups_[m.group];
    if (x < g.xmin || x > g.xmax || y < g.ymin || y > g.ymax) return -1.0;
  }
  double gap = grid_.at(x, y) - m.radius;
  for (std::size_t k = 0; k < movable_.size(); ++k) {
    // Only a box whose bounding circle comes near can be nearer than the gap so far.
    const auto& c = movable_circles_[k];
    const double dx = x - c[0], dy = y - c[1], reach = gap + m.radius + c[2];
    if (reach > 0 && dx * dx + dy * dy < reach * reach)
      gap = std::min(gap, movable_[k]->planarDistance(x, y) - m.radius);
  }
  return gap;
}

bool Movers::segmentFree(const MoverState& m, double x0, double y0, double x1, double y1) const {
  // Sphere tracing: the clearance at a point says how far along the segment is free for sure.
  const double len = std::hypot(x1 - x0, y1 - y0);
  for (double t = 0;; ) {
    const double a = len > 0 ? std::min(t, len) / len : 0.0;
    const double gap = staticGap(m, x0 + a * (x1 - x0), y0 + a * (y1 - y0));
    if (gap < kGap) return false;
    if (t >= len) return true;
    t += std::max(gap - kGap, 0.02);
  }
}

bool Movers::drawRoute(MoverState& m, std::mt19937_64& rng, int points) {
  const MoverGroup& g = groups_[m.group];
  m.route.clear();
  double px = m.x, py = m.y;
  for (int p = 0; p < points; ++p) {
    bool found = false;
    for (int attempt = 0; attempt < 100 && !found; ++attempt) {
      const double x = uniform(rng, g.xmin, g.xmax), y = uniform(rng, g.ymin, g.ymax);
      if (std::hypot(x - px, y - py) < 1.0 || !segmentFree(m, px, py, x, y)) continue;
      // A patrol's last leg closes the loop back to where it began.
      if (points > 1 && p == points - 1 && !segmentFree(m, x, y, m.x, m.y)) continue;
      m.route.push_back({x, y});
      px = x, py = y, found = true;
    }
    if (!found) return false;
  }
  if (points > 1) m.route.insert(m.route.begin(), std::array<double, 2>{m.x, m.y});
  m.next = points > 1 ? 1 : 0;
  return true;
}

void Movers::reset(std::mt19937_64& rng, const std::vector<const Obstacle*>& movable,
                   const std::array<double, 2>& start, const std::array<double, 2>& goal, double keep) {
  t_ = 0;
  movable_ = movable;
  movable_circles_.clear();
  for (const Obstacle* ob : movable_) movable_circles_.push_back({ob->pose.p.x, ob->pose.p.y, ob->footprintRadius()});
  for (auto& m : states_) {
    m.active = false, m.blocked_s = 0, m.direction = 1, m.vx = m.vy = 0;
    if (m.actor >= 0) {
      actors_[m.actor].at(0.0, m.x, m.y, m.yaw, m.vx, m.vy);
      m.active = true;
    }
  }
  std::size_t first = actors_.size();
  for (const MoverGroup& g : groups_) {
    const int n = std::uniform_int_distribution<int>(g.count_min, g.count_max)(rng);
    for (int k = 0; k < g.count_max; ++k) {
      MoverState& m = states_[first + k];
      if (k >= n) continue;
      const double s = uniform(rng, g.size_min, g.size_max);
      m.size = m.shape == ShapeType::Cylinder ? Vec3(s, s, g.height) : Vec3(2 * s, 2 * s, g.height);
      m.radius = m.shape == ShapeType::Cylinder ? s : s * std::sqrt(2.0);
      m.speed = uniform(rng, g.speed_min, g.speed_max);
      m.behaviour = g.behaviours[std::uniform_int_distribution<std::size_t>(0, g.behaviours.size() - 1)(rng)];
      m.yaw = uniform(rng, -M_PI, M_PI);
      for (int attempt = 0; attempt < 2000 && !m.active; ++attempt) {
        const double x = uniform(rng, g.xmin, g.xmax), y = uniform(rng, g.ymin, g.ymax);
        const double away = m.radius + keep + g.clearance;
        // A start or goal that is not finite (the loader's placement check) keeps nothing clear.
        if (std::hypot(x - start[0], y - start[1]) < away || std::hypot(x - goal[0], y - goal[1]) < away) continue;
        m.x = x, m.y = y;
        if (staticGap(m, x, y) < kGap || nearest(x, y) < m.radius + 2 * kGap) continue;
        m.active = true;
      }
      if (!m.active) continue;  // no room this episode: it waits outside the world
      if (m.behaviour == MoverBehaviour::Patrol &&
          !drawRoute(m, rng, 2 + std::uniform_int_distribution<int>(0, 2)(rng)))
        m.behaviour = MoverBehaviour::Bounce;  // nowhere to patrol from here
      if (m.behaviour == MoverBehaviour::Pedestrian && !drawRoute(m, rng, 1)) here(m);
      if (m.behaviour == MoverBehaviour::Bounce) m.vx = m.speed * std::cos(m.yaw), m.vy = m.speed * std::sin(m.yaw);
    }
    first += g.count_max;
  }
}

bool Movers::blockedByMover(std::size_t i, double x, double y, std::size_t* other) const {
  const MoverState& m = states_[i];
  for (std::size_t j = 0; j < states_.size(); ++j) {
    const MoverState& o = states_[j];
    if (j == i || !o.active) continue;
    const double dx = x - o.x, dy = y - o.y, d2 = dx * dx + dy * dy, limit = m.radius + o.radius + kGap;
    // Moving apart is always allowed, so two that overlap (an actor walking through) part again.
    if (d2 < limit * limit && d2 < (m.x - o.x) * (m.x - o.x) + (m.y - o.y) * (m.y - o.y)) {
      if (other) *other = j;
      return true;
    }
  }
  return false;
}

void Movers::advanceBounce(std::size_t i, double dt) {
  MoverState& m = states_[i];
  const double nx = m.x + m.vx * dt, ny = m.y + m.vy * dt;
  std::size_t j = 0;
  if (staticGap(m, nx, ny) < kGap) {
    // Reflected off the surface it reached: the clearance's gradient there, or the region's edge.
    const MoverGroup& g = groups_[m.group];
    double n[2] = {0, 0};
    if (nx < g.xmin + m.radius || nx > g.xmax - m.radius) n[0] = nx < g.xmin + m.radius ? 1 : -1;
    if (ny < g.ymin + m.radius || ny > g.ymax - m.radius) n[1] = ny < g.ymin + m.radius ? 1 : -1;
    if (n[0] == 0 && n[1] == 0) {
      const double h = 0.05;
      n[0] = staticGap(m, m.x + h, m.y) - staticGap(m, m.x - h, m.y);
      n[1] = staticGap(m, m.x, m.y + h) - staticGap(m, m.x, m.y - h);
    }
    const double len = std::hypot(n[0], n[1]);
    if (len > 0) {
      const double vn = (m.vx * n[0] + m.vy * n[1]) / len;
      if (vn < 0) m.vx -= 2 * vn * n[0] / len, m.vy -= 2 * vn * n[1] / len;
    } else {
      m.vx = -m.vx, m.vy = -m.vy;
    }
  } else if (blockedByMover(i, nx, ny, &j)) {
    const double ux = states_[j].x - m.x, uy = states_[j].y - m.y, len = std::hypot(ux, uy);
    const double vu = len > 0 ? (m.vx * ux + m.vy * uy) / len : 0;
    if (vu > 0) m.vx -= 2 * vu * ux / len, m.vy -= 2 * vu * uy / len;
  } else {
    m.x = nx, m.y = ny;
  }
  m.yaw = std::atan2(m.vy, m.vx);
}

void Movers::advanceTowards(std::size_t i, double dt, std::mt19937_64& rng) {
  MoverState& m = states_[i];
  const bool patrol = m.behaviour == MoverBehaviour::Patrol;
  auto newTarget = [&] {
    m.blocked_s = 0;
    if (patrol) {
      m.direction = -m.direction;
      m.next = (m.next + m.route.size() + m.direction) % m.route.size();
    } else {
      const MoverGroup& g = groups_[m.group];
      m.speed = uniform(rng, g.speed_min, g.speed_max);
      if (!drawRoute(m, rng, 1)) here(m), m.blocked_s = -kGiveUp;  // boxed in: wait, then try again
    }
  };
  if (m.blocked_s < 0) {  // waiting
    m.blocked_s = std::min(0.0, m.blocked_s + dt);
    m.vx = m.vy = 0;
    if (m.blocked_s == 0) newTarget();
    return;
  }
  const auto& target = m.route[m.next];
  const double dx = target[0] - m.x, dy = target[1] - m.y;
  if (std::hypot(dx, dy) < kReached) {
    if (patrol) {
      m.next = (m.next + m.route.size() + m.direction) % m.route.size();
    } else {
      newTarget();
    }
    return;
  }
  const double want = std::atan2(dy, dx);
  // A patrol walks its straight legs; a pedestrian turns towards its target at a walker's rate.
  m.yaw = patrol ? want : wrapAngle(m.yaw + std::clamp(wrapAngle(want - m.yaw), -kTurnRate * dt, kTurnRate * dt));
  const double vx = m.speed * std::cos(m.yaw), vy = m.speed * std::sin(m.yaw);
  const double nx = m.x + vx * dt, ny = m.y + vy * dt;
  if (staticGap(m, nx, ny) < kGap) {
    m.vx = m.vy = 0;
    if (!patrol) {
      m.yaw = want;  // cut a corner while turning: face the target, whose leg is free
      if (staticGap(m, m.x + m.speed * dt * std::cos(want), m.y + m.speed * dt * std::sin(want)) < kGap) newTarget();
    }
    return;
  }
  if (blockedByMover(i, nx, ny)) {
    m.vx = m.vy = 0;
    m.blocked_s += dt;
    if (m.blocked_s > kGiveUp) newTarget();
    return;
  }
  m.blocked_s = 0;
  m.x = nx, m.y = ny, m.vx = vx, m.vy = vy;
}

void Movers::advance(double dt, std::mt19937_64& rng) {
  t_ += dt;
  for (std::size_t i = 0; i < states_.size(); ++i) {
    MoverState& m = states_[i];
    if (!m.active) continue;
    switch (m.behaviour) {
      case MoverBehaviour::Scripted: actors_[m.actor].at(t_, m.x, m.y, m.yaw, m.vx, m.vy); break;
      case MoverBehaviour::Bounce: advanceBounce(i, dt); break;
      case MoverBehaviour::Patrol:
      case MoverBehaviour::Pedestrian: advanceTowards(i, dt, rng); break;
    }
  }
}

void Movers::place(std::vector<Obstacle>& obstacles, std::size_t offset) const {
  for (std::size_t i = 0; i < states_.size(); ++i) {
    const MoverState& m = states_[i];
    Obstacle& ob = obstacles[offset + i];
    ob.size = m.size;
    ob.pose = m.active ? Transform::planar(m.x, m.y, m.yaw, 0.5 * m.size.z)
                       : Transform::planar(kParkX + 10.0 * i, kParkX, 0.0, 0.5 * m.size.z);
  }
}

double Movers::nearest(double x, double y, int* index) const {
  double best = kNoHit;
  if (index) *index = -1;
  for (std::size_t i = 0; i < states_.size(); ++i) {
    if (!states_[i].active) continue;
    const double d = footprintGap(states_[i], x, y);
    if (d < best) {
      best = d;
      if (index) *index = static_cast<int>(i);
    }
  }
  return best;
}

double actorGapAtStart(const std::vector<ActorSpec>& actors, double x, double y, std::string* name) {
  double best = kNoHit;
  for (const ActorSpec& a : actors) {
    MoverState at0;
    at0.shape = a.shape, at0.size = a.size;
    a.at(0.0, at0.x, at0.y, at0.yaw, at0.vx, at0.vy);
    const double d = footprintGap(at0, x, y);
    if (d < best) {
      best = d;
      if (name) *name = a.name;
    }
  }
  return best;
}

double actorPathGap(const std::vector<ActorSpec>& actors, double x, double y) {
  double best = kNoHit;
  for (const ActorSpec& a : actors) {
    const double radius = a.footprintRadius();
    for (std::size_t k = 0; k < a.waypoints.size(); ++k) {
      const Waypoint2D& p = a.waypoints[k];
      const Waypoint2D& q = a.waypoints[std::min(k + 1, a.waypoints.size() - 1)];
      const double dx = q.x - p.x, dy = q.y - p.y, len2 = dx * dx + dy * dy;
      const double u = len2 > 0 ? std::clamp(((x - p.x) * dx + (y - p.y) * dy) / len2, 0.0, 1.0) : 0.0;
      best = std::min(best, std::hypot(x - p.x - u * dx, y - p.y - u * dy) - radius);
    }
  }
  return best;
}

}  // namespace drl_nav
