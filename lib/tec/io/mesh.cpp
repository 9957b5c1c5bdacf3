// Meshes through assimp, reduced to what the mesh Laplacian needs: positions and triangles.
#include <assimp/DefaultLogger.hpp>
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <cctype>
#include <string_view>
#include <vector>

#include "tec/core/error.hpp"
#include "tec/core/strings.hpp"
#include "tec/io/bytes.hpp"
#include "tec/io/cloud_io.hpp"
#include "tec/io/contain.hpp"

namespace tec::io {
namespace {

// assimp 5.2's OFF importer sizes its arrays by the header's counts and asserts on faces it
// cannot triangulate (an abort, 13 GB allocations on 30-byte files found by fuzzing): the
// file is checked here first, line by line, against what it declares.
void check_off(const std::string& bytes, const std::string& name) {
  std::vector<std::string_view> lines;
  for (std::size_t pos = 0; pos < bytes.size();) {
    const std::size_t nl = bytes.find('\n', pos);
    std::string_view line = std::string_view(bytes).substr(pos, nl == std::string::npos ? std::string::npos : nl - pos);
    pos = nl == std::string::npos ? bytes.size() : nl + 1;
    if (const auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    line = trim(line);
    if (!line.empty()) lines.push_back(line);
  }
  const auto bad = [&](const std::string& what) { fail(Exit::data, name, "not a valid OFF file: " + what); };
  std::size_t at = 0;
  if (at < lines.size() && ends_with(lines[at], "OFF")) {
    if (lines[at] != "OFF" && lines[at] != "COFF" && lines[at] != "NOFF" && lines[at] != "CNOFF")
      bad("'" + std::string(lines[at]) + "' (OFF, COFF, NOFF or CNOFF)");
    ++at;
  }
  if (at >= lines.size()) bad("no counts line");
  const std::vector<std::string_view> head = split_tokens(lines[at++]);
  if (head.size() < 2) bad("the counts line needs vertices and faces");
  const auto count = [&](std::string_view t, std::size_t most) {
    const auto n = parse_int(t);
    if (!n || *n < 0 || std::size_t(*n) > most) bad("count '" + std::string(t) + "' is not a count this file can hold");
    return std::size_t(*n);
  };
  const std::size_t nv = count(head[0], lines.size()), nf = count(head[1], lines.size());
  if (at + nv + nf > lines.size())
    bad("declares " + std::to_string(nv) + " vertices and " + std::to_string(nf) + " faces but has " +
        std::to_string(lines.size() - at) + " lines");
  for (std::size_t i = 0; i < nv; ++i, ++at) {
    const auto t = split_tokens(lines[at]);
    if (t.size() < 3 || !parse_double(t[0]) || !parse_double(t[1]) || !parse_double(t[2]))
      bad("vertex " + std::to_string(i) + " is not three numbers");
  }
  for (std::size_t i = 0; i < nf; ++i, ++at) {
    const auto t = split_tokens(lines[at]);
    const auto k = t.empty() ? std::nullopt : parse_int(t[0]);
    if (!k || *k < 3 || std::size_t(*k) + 1 > t.size()) bad("face " + std::to_string(i) + " does not list 3 or more vertices");
    for (long long j = 1; j <= *k; ++j) {
      const auto v = parse_int(t[std::size_t(j)]);
      if (!v || *v < 0 || std::size_t(*v) >= nv) bad("face " + std::to_string(i) + " names a vertex that does not exist");
    }
  }
}

}  // namespace

namespace {

Cloud import_mesh(const std::string& bytes, const std::string& path, const std::string& name, Format f) {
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
  // From a named file assimp resolves relative references (glTF buffers) beside it.
  // A format forced against the file's extension must come from memory with that hint.
  // (A stream was read once already: from memory.)
  const bool by_name = is_regular_file(path) && format_from_extension(path) == f;
  const aiScene* s = by_name ? imp.ReadFile(path, flags)
                             : imp.ReadFileFromMemory(bytes.data(), bytes.size(), flags, format_name(f));
  if (!s || !s->mRootNode) fail(Exit::data, name, std::string("cannot read ") + format_name(f) + " mesh: " + imp.GetErrorString());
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

Cloud read_mesh(const std::string& bytes, const std::string& path, Format f, bool require_finite) {
  const std::string name = display_input(path);
  if (bytes.empty()) fail(Exit::data, name, "empty file");
  if (f == Format::off) check_off(bytes, name);
  // assimp 5.2 asserts, overruns and allocates without bound on damaged files (fuzz/
  // RESULTS.md, text-1 … text-3 and the STL leaks): it imports once in a child first.
  std::string kind = format_name(f);
  for (char& ch : kind) ch = char(std::toupper(static_cast<unsigned char>(ch)));
  contain(name, "damaged " + kind + " file: assimp", "reading it", [&] { (void)import_mesh(bytes, path, name, f); });
  Cloud c = import_mesh(bytes, path, name, f);
  validate(c, name, require_finite);
  return c;
}

}  // namespace tec::io
