#include "tec/io/carry.hpp"

#include <algorithm>

#include "tec/core/error.hpp"

namespace tec::io {
namespace {

std::string shape_text(const std::vector<std::uint64_t>& shape) {
  std::string s;
  for (std::size_t k = 0; k < shape.size(); ++k) s += (k ? "x" : "") + std::to_string(shape[k]);
  return s.empty() ? "scalar" : s;
}

bool under(const std::string& path, const std::string& prefix) {
  return path == prefix || (path.size() > prefix.size() && path.compare(0, prefix.size(), prefix) == 0 && path[prefix.size()] == '/');
}

std::string field_name(const std::string& path) {
  std::string n = path.substr(1);
  std::replace(n.begin(), n.end(), '/', '_');
  return n;
}

void walk(const h5::File& f, const std::string& group, Cloud& c, const std::vector<std::string>& drop, Carried& out) {
  for (const std::string& child : f.children(group)) {
    const std::string path = (group == "/" ? "" : group) + "/" + child;
    if (is_cloud_dataset(path) || std::any_of(drop.begin(), drop.end(), [&](const std::string& d) { return under(path, d); })) continue;
    const h5::Kind kind = f.kind(path);
    if (kind == h5::Kind::group) {
      if (f.has_attr(path, "encoding-type")) {  // a sparse matrix (C): one thing, not three arrays
        out.dropped.push_back(path + " (sparse matrix)");
        continue;
      }
      walk(f, path, c, drop, out);
      continue;
    }
    if (kind != h5::Kind::dataset) continue;
    const h5::DatasetInfo info = f.info(path);
    const bool numeric = info.dtype != "str" && info.dtype != "?";
    if (!numeric || info.shape.empty() || info.shape[0] != std::uint64_t(c.size())) {
      out.dropped.push_back(path + " (" + shape_text(info.shape) + ")");
      continue;
    }
    std::vector<std::uint64_t> shape;
    const std::vector<double> v = f.read_flat(path, shape);
    std::uint64_t k = 1;
    for (std::size_t d = 1; d < shape.size(); ++d) k *= shape[d];
    const std::string base = field_name(path);
    for (std::uint64_t j = 0; j < k; ++j) {
      const std::string name = shape.size() == 1 ? base : base + "_" + std::to_string(j);
      for (const Field& existing : c.fields)
        if (existing.name == name) fail(Exit::data, f.name(), path + " would become field '" + name + "', which /fields already has");
      Eigen::VectorXd column(c.size());
      for (Eigen::Index i = 0; i < c.size(); ++i) column[i] = v[std::size_t(i) * k + j];
      c.set_field(name, std::move(column));
      out.fields.push_back(name);
    }
  }
}

}  // namespace

bool is_cloud_dataset(const std::string& path) {
  for (const char* own : {"/points", "/normals", "/colors", "/faces", "/fields"})
    if (under(path, own)) return true;
  return false;
}

Carried carry_per_point(const h5::File& f, Cloud& c, const std::vector<std::string>& drop) {
  Carried out;
  walk(f, "/", c, drop, out);
  return out;
}

}  // namespace tec::io
