#include "drl_nav/sim/mesh_io.h"

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <fstream>
#include <set>

namespace drl_nav {
namespace {

struct Collector {
  const MeshRequest& request;
  const aiScene* scene;
  std::vector<Vec3> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::set<std::string> names;  // of the nodes and meshes, for a submesh that is not there
  bool matched = false;

  void visit(const aiNode* node, const aiMatrix4x4& parent) {
    const aiMatrix4x4 T = parent * node->mTransformation;
    names.insert(node->mName.C_Str());
    for (unsigned k = 0; k < node->mNumMeshes; ++k) {
      const aiMesh* mesh = scene->mMeshes[node->mMeshes[k]];
      names.insert(mesh->mName.C_Str());
      // Gazebo names a submesh by its mesh; a file's node of the same name is accepted too, as exporters put
      // the name a user sees on the node.
      if (!request.submesh.empty() && request.submesh != mesh->mName.C_Str() && request.submesh != node->mName.C_Str())
        continue;
      matched = true;
      add(mesh, T);
    }
    for (unsigned c = 0; c < node->mNumChildren; ++c) visit(node->mChildren[c], T);
  }

  void add(const aiMesh* mesh, const aiMatrix4x4& T) {
    const auto base = static_cast<std::uint32_t>(vertices.size());
    const std::size_t first = vertices.size();
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D p = T * mesh->mVertices[v];
      vertices.emplace_back(p.x, p.y, p.z);
    }
    std::size_t first_tri = triangles.size();
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines: nothing to collide with
      triangles.push_back({base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
    }
    if (request.center && triangles.size() > first_tri) {
      Vec3 lo = vertices[first], hi = vertices[first];
      for (std::size_t i = first; i < vertices.size(); ++i) {
        const Vec3& p = vertices[i];
        lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
        hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
      }
      const Vec3 c = (lo + hi) * 0.5;
      for (std::size_t i = first; i < vertices.size(); ++i) vertices[i] = vertices[i] - c;
    }
  }
};

}  // namespace

TriMesh loadMeshFile(const MeshRequest& request) {
  if (!std::ifstream(request.path).good()) throw MeshError("cannot read " + request.path);
  Assimp::Importer importer;
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  // Only the geometry matters: no normals, UVs, materials or animations are kept.
  const aiScene* scene = importer.ReadFile(request.path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                                             aiProcess_SortByPType);
  if (!scene || !scene->mRootNode)
    throw MeshError(request.path + " is not a mesh assimp can read: " + importer.GetErrorString());
  Collector c{request, scene, {}, {}, {}, false};
  c.visit(scene->mRootNode, aiMatrix4x4());
  if (!request.submesh.empty() && !c.matched) {
    std::string known;
    for (const auto& n : c.names)
      if (!n.empty()) known += (known.empty() ? "" : ", ") + n;
    throw MeshError(request.path + " has no submesh '" + request.submesh + "' (it has: " + known + ")");
  }
  if (c.triangles.empty())
    throw MeshError(request.path + (request.submesh.empty() ? "" : " submesh '" + request.submesh + "'") +
                    " has no triangles");
  for (Vec3& v : c.vertices) v = {v.x * request.scale.x, v.y * request.scale.y, v.z * request.scale.z};
  for (const Vec3& v : c.vertices)
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
      throw MeshError(request.path + " has a vertex that is not a finite number");
  return TriMesh(std::move(c.vertices), std::move(c.triangles));
}

}  // namespace drl_nav
