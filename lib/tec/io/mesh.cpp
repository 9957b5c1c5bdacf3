// Meshes: checked here, read through assimp in its module (mesh_module.cpp, tec-mesh.so).
#include <cctype>
#include <string_view>
#include <vector>

#include "tec/core/error.hpp"
#include "tec/core/strings.hpp"
#include "tec/io/bytes.hpp"
#include "tec/io/cloud_io.hpp"
#include "tec/io/contain.hpp"
#include "tec/io/plugin.hpp"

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

using MeshReadFn = int (*)(const std::string*, const std::string*, const std::string*, const char*, int, Cloud*, std::string*);

MeshReadFn mesh_module(const std::string& file) {
  static std::string why;
  static const MeshReadFn loaded = [] {
    const std::vector<void*> f = load_plugin("tec-mesh.so", {"tec_mesh_read_v1"}, why);
    return f.empty() ? MeshReadFn{} : reinterpret_cast<MeshReadFn>(f[0]);
  }();
  if (!loaded) fail_without_plugin(file, "meshes need tec's assimp module tec-mesh.so", why);
  return loaded;
}

}  // namespace

Cloud read_mesh(const std::string& bytes, const std::string& path, Format f, bool require_finite) {
  const std::string name = display_input(path);
  if (bytes.empty()) fail(Exit::data, name, "empty file");
  if (f == Format::off) check_off(bytes, name);
  const MeshReadFn import = mesh_module(name);  // loaded here, so the child below inherits it
  // From a named file assimp resolves relative references (glTF buffers) beside it. A format
  // forced against the file's extension must come from memory with that hint. (A stream was
  // read once already: from memory.)
  const bool by_name = is_regular_file(path) && format_from_extension(path) == f;
  const char* hint = format_name(f);
  // assimp 5.2 asserts, overruns and allocates without bound on damaged files (fuzz/
  // RESULTS.md, text-1 … text-3 and the STL leaks): it imports once in a child first.
  std::string kind = format_name(f);
  for (char& ch : kind) ch = char(std::toupper(static_cast<unsigned char>(ch)));
  contain(name, "damaged " + kind + " file: assimp", "reading it", [&] {
    Cloud probe;
    std::string why;
    raise_plugin_out_of_memory(import(&bytes, &path, &name, hint, by_name, &probe, &why), why);
  });
  Cloud c;
  std::string message;
  raise_plugin_error(import(&bytes, &path, &name, hint, by_name, &c, &message), message);
  validate(c, name, require_finite);
  return c;
}

}  // namespace tec::io
