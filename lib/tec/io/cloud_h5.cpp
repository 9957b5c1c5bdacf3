#include "tec/core/error.hpp"
#include "tec/core/strings.hpp"
#include "tec/core/version.hpp"
#include "tec/io/cloud_io.hpp"

namespace tec::io {

std::vector<std::string> read_history(const h5::File& f) {
  std::vector<std::string> out;
  if (auto h = f.attr_string("/", "history"))
    for (auto line : split_tokens(*h, "\n")) out.emplace_back(line);
  return out;
}

Cloud read_cloud_h5(const h5::File& f, bool require_finite) {
  Cloud c;
  const h5::RowMatrixXd p = f.read_matrix("/points", "a tec file holds the cloud in /points");
  if (p.cols() != 3) fail(Exit::data, f.name(), "/points must have shape (N,3)");
  c.points = p;
  auto check_rows = [&](const std::string& ds, Eigen::Index rows) {
    if (rows != c.size()) fail(Exit::data, f.name(), ds + " has " + std::to_string(rows) + " rows, /points has " + std::to_string(c.size()));
  };
  if (f.kind("/normals") == h5::Kind::dataset) {
    const h5::RowMatrixXd n = f.read_matrix("/normals");
    check_rows("/normals", n.rows());
    if (n.cols() != 3) fail(Exit::data, f.name(), "/normals must have shape (N,3)");
    c.normals = n;
  }
  if (f.kind("/colors") == h5::Kind::dataset) {
    const auto info = f.info("/colors");
    if (info.shape.size() != 2 || info.shape[1] != 3) fail(Exit::data, f.name(), "/colors must have shape (N,3)");
    check_rows("/colors", Eigen::Index(info.shape[0]));
    const h5::RowMatrixXd m = f.read_matrix("/colors");
    // Floats are in [0,1], as Open3D stores them; 16-bit integers span 0–65535 as in PLY;
    // other integers are 0–255 values.
    const double scale = info.dtype[0] == 'f' ? 255.0 : info.dtype == "u2" ? 255.0 / 65535.0 : 1.0;
    if (!m.allFinite()) fail(Exit::data, f.name(), "/colors holds non-finite values");
    c.colors = (m.array() * scale).round().max(0.0).min(255.0).cast<std::uint8_t>();
  }
  if (f.kind("/faces") == h5::Kind::dataset) {
    const auto info = f.info("/faces");
    if (info.shape.size() != 2 || info.shape[1] != 3) fail(Exit::data, f.name(), "/faces must have shape (F,3)");
    const auto v = f.read_i64("/faces");
    c.faces.resize(Eigen::Index(info.shape[0]), 3);
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (v[i] < 0 || v[i] >= c.size()) fail(Exit::data, f.name(), "/faces refers to a vertex outside /points");
      c.faces.data()[i] = std::int32_t(v[i]);
    }
  }
  if (f.kind("/fields") == h5::Kind::group)
    for (const std::string& n : f.children("/fields")) {
      if (f.kind("/fields/" + n) != h5::Kind::dataset) continue;
      Eigen::VectorXd v = f.read_vector("/fields/" + n);
      check_rows("/fields/" + n, v.size());
      c.set_field(n, std::move(v));
    }
  c.history = read_history(f);
  if (auto comments = f.attr_string("/", "comments"))
    for (auto line : split_tokens(*comments, "\n")) c.comments.emplace_back(line);
  if (auto params = f.attr_string("/", "parameters")) c.parameters = *params;
  validate(c, f.name(), require_finite);
  return c;
}

void write_root_attrs(h5::File& f, const std::vector<std::string>& history, const std::string& parameters) {
  f.set_attr("/", "conventions", std::string("tec-1"));
  f.set_attr("/", "tec_version", std::string(kVersion));
  std::string h;
  for (const auto& line : history) h += line + "\n";
  f.set_attr("/", "history", h);
  if (!parameters.empty()) f.set_attr("/", "parameters", parameters);
}

void write_cloud_h5(h5::File& f, const Cloud& c) {
  write_root_attrs(f, c.history, c.parameters);
  if (!c.comments.empty()) {
    std::string text;
    for (const auto& line : c.comments) text += line + "\n";
    f.set_attr("/", "comments", text);
  }
  f.write_matrix("/points", c.points);
  if (c.has_colors()) f.write_u8("/colors", c.colors.data(), std::uint64_t(c.colors.rows()), 3);
  if (c.has_normals()) f.write_matrix("/normals", c.normals);
  if (c.has_faces()) f.write_i32("/faces", c.faces.data(), std::uint64_t(c.faces.rows()), 3);
  for (const Field& fl : c.fields) f.write_vector("/fields/" + fl.name, fl.values);
}

}  // namespace tec::io
