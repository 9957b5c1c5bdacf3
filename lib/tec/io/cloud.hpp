#pragma once
// The one in-memory surface every tool works on: points with optional colours, normals,
// triangle faces (meshes) and named per-point scalar fields.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "tec/io/ply.hpp"

namespace tec {

using Points = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using Colors = Eigen::Matrix<std::uint8_t, Eigen::Dynamic, 3, Eigen::RowMajor>;
using Faces = Eigen::Matrix<std::int32_t, Eigen::Dynamic, 3, Eigen::RowMajor>;

struct Field {
  std::string name;  // without any "scalar_" prefix
  Eigen::VectorXd values;
};

struct Cloud {
  Points points;
  Colors colors;    // 0 rows when the file has none
  Points normals;   // 0 rows when the file has none
  Faces faces;      // triangles; 0 rows for a point cloud
  std::vector<Field> fields;
  std::vector<std::string> comments;  // free-form PLY comments, carried from file to file
  std::vector<std::string> history;   // one line per tool run that produced this data
  std::string parameters;             // JSON of the last run's parameters ("" if none)

  Eigen::Index size() const { return points.rows(); }
  bool has_colors() const { return colors.rows() > 0; }
  bool has_normals() const { return normals.rows() > 0; }
  bool has_faces() const { return faces.rows() > 0; }
  const Field* field(const std::string& name) const;
  // Adds or replaces a field; values.size() must equal size().
  void set_field(const std::string& name, Eigen::VectorXd values);
};

// True when every finite value survives conversion to float without overflowing.
bool fits_float(const Eigen::VectorXd& v);

// Checks shapes agree and coordinates are finite; `name` is the file named in errors.
void validate(const Cloud& c, const std::string& name, bool require_finite = true);

struct PlyWriteOptions {
  ply::Format format = ply::Format::binary_little_endian;
  ply::Type field_type = ply::Type::float32;  // type of the scalar_<name> properties
};

// PLY comments "tec-history: …" and "tec-parameters: …" carry history and parameters.
// Vertex x y z required; nx ny nz, red green blue (uchar or float in [0,1]), faces
// (vertex_indices / vertex_index lists, polygons split into fans) recognised; every other
// scalar vertex property becomes a field ("scalar_" prefix dropped).
Cloud cloud_from_ply(const ply::File& doc, const std::string& name, bool require_finite = true);
ply::File cloud_to_ply(const Cloud& c, const PlyWriteOptions& opt = {});

}  // namespace tec
