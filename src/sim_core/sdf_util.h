// What the world loader's files share in reading SDF: poses, number lists, error reports. Internal to the core.
#pragma once

#include <cmath>
#include <sdf/sdf.hh>
#include <sstream>
#include <string>
#include <vector>

#include "drl_nav/sim/world.h"

namespace drl_nav {

inline Transform toTransform(const ignition::math::Pose3d& p) {
  const auto& q = p.Rot();
  return {Vec3(p.Pos().X(), p.Pos().Y(), p.Pos().Z()), Rot3::fromQuaternion(q.W(), q.X(), q.Y(), q.Z())};
}

// The numbers of a whitespace-separated list; a token that is not a number reads as NaN.
inline std::vector<double> parseNumbers(const std::string& text) {
  std::stringstream ss(text);
  std::vector<double> out;
  double v;
  while (ss >> v) out.push_back(v);
  if (!ss.eof()) out.push_back(std::nan(""));
  return out;
}

inline std::string describeErrors(const sdf::Errors& errors, const std::string& label) {
  std::ostringstream out;
  out << label << ": not a loadable SDF world:";
  for (const auto& e : errors) {
    out << "\n  ";
    if (e.FilePath()) out << *e.FilePath();
    if (e.LineNumber()) out << ":" << *e.LineNumber();
    if (e.XmlPath()) out << " [" << *e.XmlPath() << "]";
    out << " " << e.Message();
  }
  return out.str();
}

// A plugin's <region>, "xmin ymin xmax ymax" with xmin < xmax and ymin < ymax, refused naming `where`.
inline std::array<double, 4> parseRegion(const std::string& text, const std::string& where) {
  const auto v = parseNumbers(text);
  if (v.size() != 4 || !(std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]) && std::isfinite(v[3])) ||
      v[0] >= v[2] || v[1] >= v[3])
    throw WorldError(where + " <region> must be four numbers 'xmin ymin xmax ymax' with xmin < xmax, ymin < ymax");
  return {v[0], v[1], v[2], v[3]};
}

// Reads the world's <actor>s and drl_nav_movers plugins into world.actors and world.mover_groups, and checks
// them against its static obstacles (world_movers.cpp).
void parseMovers(const sdf::World& sdf_world, const std::string& label, World& world);

}  // namespace drl_nav
