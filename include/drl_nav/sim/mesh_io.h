// Triangle meshes from files (Collada .dae, .stl, .obj and what else assimp reads), as Gazebo reads a
// <mesh> collision: its <scale>, and <submesh> with <center>. ROS-free; the world loader resolves the URI.
#pragma once

#include <stdexcept>
#include <string>

#include "drl_nav/sim/trimesh.h"

namespace drl_nav {

// Says why a mesh file gave no triangles; the world loader adds the world, model and element.
class MeshError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct MeshRequest {
  std::string path;       // a file on disk
  Vec3 scale{1, 1, 1};
  std::string submesh;    // empty: every mesh of the file
  bool center = false;    // the submesh's bounding box centred on the origin (before scaling), as Gazebo does
};

// The file's triangles in its own frame, node transforms and units (Collada's <unit meter>) applied, and its
// up axis left as written: Gazebo reads a Y-up file as it is, and so does this.
TriMesh loadMeshFile(const MeshRequest& request);

}  // namespace drl_nav
