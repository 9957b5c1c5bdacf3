#include "tec/io/format.hpp"

#include <cstring>

#include "tec/core/strings.hpp"
#include "tec/io/h5.hpp"

namespace tec::io {

const char* format_name(Format f) {
  switch (f) {
    case Format::ply: return "ply";
    case Format::hdf5: return "hdf5";
    case Format::pcd: return "pcd";
    case Format::xyz: return "xyz";
    case Format::csv: return "csv";
    case Format::obj: return "obj";
    case Format::stl: return "stl";
    case Format::off: return "off";
    case Format::gltf: return "gltf";
    case Format::glb: return "glb";
    case Format::unknown: break;
  }
  return "unknown";
}

Format format_from_name(const std::string& n) {
  const std::string s = to_lower(n);
  if (s == "ply") return Format::ply;
  if (s == "h5" || s == "hdf5" || s == "hdf") return Format::hdf5;
  if (s == "pcd") return Format::pcd;
  if (s == "xyz" || s == "txt" || s == "pts") return Format::xyz;
  if (s == "csv") return Format::csv;
  if (s == "obj") return Format::obj;
  if (s == "stl") return Format::stl;
  if (s == "off") return Format::off;
  if (s == "gltf") return Format::gltf;
  if (s == "glb") return Format::glb;
  return Format::unknown;
}

Format format_from_extension(const std::string& path) {
  const auto slash = path.find_last_of('/');
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return Format::unknown;
  return format_from_name(path.substr(dot + 1));
}

Format sniff_format(const std::string& head) {
  if (h5::is_hdf5(head)) return Format::hdf5;
  if (starts_with(head, "ply\n") || starts_with(head, "ply\r\n")) return Format::ply;
  if (starts_with(head, "glTF")) return Format::glb;
  if (starts_with(head, "OFF") || starts_with(head, "COFF") || starts_with(head, "NOFF")) return Format::off;
  // Binary STL headers may start with "solid" too, so only a following "facet" counts.
  if (starts_with(head, "solid") && head.find("facet") != std::string::npos) return Format::stl;
  const auto t = std::string(trim(head));
  if (starts_with(t, "{") && t.find("\"asset\"") != std::string::npos) return Format::gltf;
  for (auto line : split_tokens(head, "\n")) {
    line = trim(line);
    if (line.empty()) continue;
    if (starts_with(line, "# .PCD") || starts_with(line, "VERSION") || starts_with(line, "FIELDS")) return Format::pcd;
    if (line[0] == '#') continue;
    if (starts_with(line, "v ") || starts_with(line, "o ") || starts_with(line, "mtllib") || starts_with(line, "g "))
      return Format::obj;
    break;
  }
  return Format::unknown;
}

bool is_mesh_format(Format f) {
  return f == Format::obj || f == Format::stl || f == Format::off || f == Format::gltf || f == Format::glb;
}

}  // namespace tec::io
