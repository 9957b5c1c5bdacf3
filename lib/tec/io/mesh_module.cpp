// Meshes through assimp, as a module the tools load only when they meet a mesh (tec-mesh.so,
// io/plugin.hpp): assimp and its libraries (draco, minizip) cost every tool's start a few
// milliseconds of loading. Reduced to what the mesh Laplacian needs: positions and triangles.
#include <assimp/DefaultLogger.hpp>
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <string>

#include "tec/core/error.hpp"
#include "tec/io/cloud.hpp"
#include "tec/io/plugin.hpp"

namespace tec::io {
namespace {

// `hint`: assimp's name of the format; `by_name`: read the named file (assimp then resolves
// relative references, glTF buffers, beside it) rather than the bytes.
Cloud import_mesh(const std::string& bytes, const std::string& path, const std::string& name, const char* hint, bool by_name) {
  Assimp::Importer imp;
  // Everything but positions is removed first, so that vertices split only for normals or
  // texture seams (STL's per-face normals, OBJ's vn) join again into one connected mesh.
  imp.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS, aiComponent_NORMALS | aiComponent_TANGENTS_AND_BITANGENTS |
                                                     aiComponent_COLORS | aiComponent_TEXCOORDS |
                                                     aiComponent_BONEWEIGHTS | aiComponent_ANIMATIONS |
                                                     aiComponent_TEXTURES | aiComponent_LIGHTS |
                                                     aiComponent_CAMERAS | aiComponent_MATERIALS);
  const unsigned flags = aiProcess_RemoveComponent | aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                         aiProcess_PreTransformVertices;
  const aiScene* s = by_name ? imp.ReadFile(path, flags) : imp.ReadFileFromMemory(bytes.data(), bytes.size(), flags, hint);
  if (!s || !s->mRootNode) fail(Exit::data, name, std::string("cannot read ") + hint + " mesh: " + imp.GetErrorString());
  std::size_t nv = 0, nf = 0;
  for (unsigned m = 0; m < s->mNumMeshes; ++m) {
    nv += s->mMeshes[m]->mNumVertices;
    for (unsigned k = 0; k < s->mMeshes[m]->mNumFaces; ++k) nf += s->mMeshes[m]->mFaces[k].mNumIndices == 3;
  }
  if (nv == 0) fail(Exit::data, name, "mesh has no vertices");
  Cloud c;
  c.points.resize(Eigen::Index(nv), 3);
  c.faces.resize(Eigen::Index(nf), 3);
  Eigen::Index v0 = 0, fi = 0;
  for (unsigned m = 0; m < s->mNumMeshes; ++m) {
    const aiMesh* mesh = s->mMeshes[m];
    for (unsigned i = 0; i < mesh->mNumVertices; ++i) {
      const aiVector3D& p = mesh->mVertices[i];
      c.points.row(v0 + i) << p.x, p.y, p.z;
    }
    for (unsigned k = 0; k < mesh->mNumFaces; ++k) {
      const aiFace& face = mesh->mFaces[k];
      if (face.mNumIndices != 3) continue;  // points and lines carry no area
      c.faces.row(fi++) << std::int32_t(v0 + face.mIndices[0]), std::int32_t(v0 + face.mIndices[1]),
          std::int32_t(v0 + face.mIndices[2]);
    }
    v0 += mesh->mNumVertices;
  }
  return c;
}

}  // namespace

}  // namespace tec::io

extern "C" TEC_PLUGIN_EXPORT int tec_mesh_read_v1(const std::string* bytes, const std::string* path, const std::string* name,
                                                 const char* hint, int by_name, tec::Cloud* out, std::string* message) {
  return tec::io::guarded([&] { *out = tec::io::import_mesh(*bytes, *path, *name, hint, by_name != 0); }, message);
}
