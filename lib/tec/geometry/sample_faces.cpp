#include "tec/geometry/sample_faces.hpp"

#include <algorithm>
#include <cmath>

#include "tec/core/error.hpp"
#include "tec/core/random.hpp"

namespace tec::geometry {

Cloud sample_faces(const Cloud& mesh, double spacing, std::uint64_t seed) {
  if (!(spacing > 0 && std::isfinite(spacing))) fail(Exit::usage, "", "the sampling spacing must be positive and finite");
  const Eigen::Index F = mesh.faces.rows();
  Rng rng(seed);
  std::vector<Eigen::Index> count(static_cast<std::size_t>(F));
  Eigen::Index total = 0;
  for (Eigen::Index f = 0; f < F; ++f) {
    const Eigen::Vector3d a = mesh.points.row(mesh.faces(f, 0)), b = mesh.points.row(mesh.faces(f, 1)), c = mesh.points.row(mesh.faces(f, 2));
    const double expected = 0.5 * (b - a).cross(c - a).norm() / (spacing * spacing);
    total += count[std::size_t(f)] = Eigen::Index(std::floor(expected + rng.uniform()));
  }
  if (total > 200000000) fail(Exit::usage, "", "sampling the faces at this spacing gives " + std::to_string(total) + " points (more than 200,000,000)");
  Cloud out;
  out.points.resize(total, 3);
  out.normals.resize(total, 3);
  if (mesh.has_colors()) out.colors.resize(total, 3);
  std::vector<Eigen::VectorXd> fields(mesh.fields.size(), Eigen::VectorXd(total));
  Eigen::Index k = 0;
  for (Eigen::Index f = 0; f < F; ++f) {
    const int i0 = mesh.faces(f, 0), i1 = mesh.faces(f, 1), i2 = mesh.faces(f, 2);
    const Eigen::Vector3d a = mesh.points.row(i0), b = mesh.points.row(i1), c = mesh.points.row(i2);
    Eigen::Vector3d n = (b - a).cross(c - a);
    n = n.norm() > 0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::Zero();
    if (mesh.has_normals()) {
      const Eigen::Vector3d vertex = mesh.normals.row(i0) + mesh.normals.row(i1) + mesh.normals.row(i2);
      if (n.dot(vertex) < 0) n = -n;
    }
    for (Eigen::Index s = 0; s < count[std::size_t(f)]; ++s, ++k) {
      double u = rng.uniform(), v = rng.uniform();
      if (u + v > 1) u = 1 - u, v = 1 - v;  // the parallelogram folded onto the triangle
      const double w = 1 - u - v;
      out.points.row(k) = (w * a + u * b + v * c).transpose();
      out.normals.row(k) = n.transpose();
      if (mesh.has_colors())
        for (int ch = 0; ch < 3; ++ch)
          out.colors(k, ch) = std::uint8_t(std::lround(w * mesh.colors(i0, ch) + u * mesh.colors(i1, ch) + v * mesh.colors(i2, ch)));
      for (std::size_t q = 0; q < fields.size(); ++q) {
        const Eigen::VectorXd& val = mesh.fields[q].values;
        fields[q][k] = w * val[i0] + u * val[i1] + v * val[i2];
      }
    }
  }
  for (std::size_t q = 0; q < fields.size(); ++q) out.set_field(mesh.fields[q].name, std::move(fields[q]));
  out.comments = mesh.comments;
  out.history = mesh.history;
  return out;
}

double vertex_area_spread(const Cloud& mesh) {
  if (!mesh.has_faces() || mesh.size() == 0) return 0;
  std::vector<double> area(std::size_t(mesh.size()), 0.0);
  for (Eigen::Index f = 0; f < mesh.faces.rows(); ++f) {
    const Eigen::Vector3d a = mesh.points.row(mesh.faces(f, 0)), b = mesh.points.row(mesh.faces(f, 1)), c = mesh.points.row(mesh.faces(f, 2));
    const double third = (b - a).cross(c - a).norm() / 6;
    for (int v = 0; v < 3; ++v) area[std::size_t(mesh.faces(f, v))] += third;
  }
  area.erase(std::remove(area.begin(), area.end(), 0.0), area.end());  // vertices of no face
  if (area.empty()) return 0;
  std::sort(area.begin(), area.end());
  const auto at = [&](double q) { return area[std::min(area.size() - 1, std::size_t(q * double(area.size())))]; };
  return at(0.99) / at(0.01);
}

}  // namespace tec::geometry
