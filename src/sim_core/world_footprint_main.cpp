// rosrun drl_nav world_footprint WORLD.sdf
// Prints the world's obstacles as the simulator reads them, in the plane, as one JSON object: what the top-view
// figures and the wall analysis draw, so that no second SDF reader (with its own idea of includes, nested
// models and meshes) can disagree with the simulator. Movers are not in it: their paths come from the bags.
#include <algorithm>
#include <cstdio>
#include <string>

#include "drl_nav/sim/trimesh.h"
#include "drl_nav/sim/world.h"

namespace {

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) >= 0x20) out += c;
  }
  return out + "\"";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: world_footprint WORLD.sdf\n");
    return 2;
  }
  try {
    // Without its episodes: they are not this tool's to judge (the simulator refuses a bad one by the robot's).
    const drl_nav::World world = drl_nav::loadWorldGeometry(argv[1]);
    std::printf("{\"world\": %s, \"obstacles\": [", quoted(world.name).c_str());
    const char* sep = "";
    for (const auto& ob : world.obstacles) {
      const double yaw = ob.pose.R.yaw();
      std::printf("%s\n {\"name\": %s, \"movable\": %s, ", sep, quoted(ob.name).c_str(), ob.movable ? "true" : "false");
      sep = ",";
      // Its height above the ground, lowest and highest point: what says whether the planar scan sees it, passes
      // over it (a low box) or under it (a table top).
      double zmin = ob.pose.p.z - 0.5 * ob.size.z, zmax = ob.pose.p.z + 0.5 * ob.size.z;
      if (ob.type == drl_nav::ShapeType::Mesh) {
        const drl_nav::TriMesh moved = *drl_nav::transformed(*ob.mesh, ob.pose, -1e9);
        zmin = 1e300, zmax = -1e300;
        for (const auto& v : moved.vertices()) zmin = std::min(zmin, v.z), zmax = std::max(zmax, v.z);
      }
      std::printf("\"z\": [%.17g, %.17g], ", zmin, zmax);
      if (ob.type == drl_nav::ShapeType::Box) {
        std::printf("\"kind\": \"box\", \"x\": %.17g, \"y\": %.17g, \"yaw\": %.17g, \"size\": [%.17g, %.17g]}",
                    ob.pose.p.x, ob.pose.p.y, yaw, ob.size.x, ob.size.y);
      } else if (ob.type == drl_nav::ShapeType::Mesh) {
        // Its triangles as they project onto the floor plane, those at floor level left out as for clearance.
        const drl_nav::TriMesh moved = *drl_nav::transformed(*ob.mesh, ob.pose, drl_nav::Obstacle::kFloorLevel);
        std::printf("\"kind\": \"mesh\", \"triangles\": [");
        const char* tsep = "";
        for (const auto& t : moved.triangles()) {
          const auto& v = moved.vertices();
          std::printf("%s[%.9g, %.9g, %.9g, %.9g, %.9g, %.9g]", tsep, v[t[0]].x, v[t[0]].y, v[t[1]].x, v[t[1]].y,
                      v[t[2]].x, v[t[2]].y);
          tsep = ", ";
        }
        std::printf("]}");
      } else {  // a cylinder's or a sphere's footprint: the disc of its radius
        std::printf("\"kind\": \"cylinder\", \"x\": %.17g, \"y\": %.17g, \"yaw\": 0, \"size\": [%.17g]}", ob.pose.p.x,
                    ob.pose.p.y, ob.size.x);
      }
    }
    const auto b = world.bounds();
    std::printf("],\n \"bounds\": [%.17g, %.17g, %.17g, %.17g], \"warnings\": [", b[0], b[1], b[2], b[3]);
    sep = "";
    for (const auto& w : world.warnings) std::printf("%s%s", sep, quoted(w).c_str()), sep = ", ";
    std::printf("]}\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
