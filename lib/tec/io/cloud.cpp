#include "tec/io/cloud.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "tec/core/error.hpp"
#include "tec/core/strings.hpp"

namespace tec {

const Field* Cloud::field(const std::string& n) const {
  for (const Field& f : fields)
    if (f.name == n) return &f;
  return nullptr;
}

void Cloud::set_field(const std::string& n, Eigen::VectorXd values) {
  for (Field& f : fields)
    if (f.name == n) {
      f.values = std::move(values);
      return;
    }
  fields.push_back({n, std::move(values)});
}

bool fits_float(const Eigen::VectorXd& v) {
  return (v.array().abs() <= double(std::numeric_limits<float>::max()) || !v.array().isFinite()).all();
}

void validate(const Cloud& c, const std::string& name, bool require_finite) {
  const Eigen::Index n = c.size();
  if (n == 0) fail(Exit::data, name, "no points");
  for (Eigen::Index i = 0; i < n && require_finite; ++i)
    if (!c.points.row(i).allFinite())
      fail(Exit::data, name, "point " + std::to_string(i) + " has a non-finite coordinate (NaN or Inf)");
  if (c.has_colors() && c.colors.rows() != n) fail(Exit::data, name, "colour count differs from point count");
  if (c.has_normals() && c.normals.rows() != n) fail(Exit::data, name, "normal count differs from point count");
  for (const Field& f : c.fields)
    if (f.values.size() != n) fail(Exit::data, name, "field '" + f.name + "' length differs from point count");
  if (c.has_faces()) {
    if (c.faces.minCoeff() < 0 || c.faces.maxCoeff() >= n)
      fail(Exit::data, name, "a face refers to a vertex index outside 0.." + std::to_string(n - 1));
  }
}

namespace {

constexpr const char* kHistoryTag = "tec-history: ";
constexpr const char* kParametersTag = "tec-parameters: ";

const ply::Property* find_any(const ply::Element& e, std::initializer_list<const char*> names) {
  for (const char* n : names)
    if (const ply::Property* p = e.find(n)) return p;
  return nullptr;
}

bool is_colour_name(const std::string& n) {
  static const char* names[] = {"red", "green", "blue", "alpha", "r", "g", "b", "a",
                                "diffuse_red", "diffuse_green", "diffuse_blue", "diffuse_alpha"};
  for (const char* c : names)
    if (n == c) return true;
  return false;
}

}  // namespace

Cloud cloud_from_ply(const ply::File& doc, const std::string& name, bool require_finite) {
  const ply::Element* v = doc.find("vertex");
  if (!v) fail(Exit::data, name, "no 'vertex' element");
  const ply::Property* px = v->find("x");
  const ply::Property* py = v->find("y");
  const ply::Property* pz = v->find("z");
  if (!px || !py || !pz || px->is_list || py->is_list || pz->is_list)
    fail(Exit::data, name, "vertex element lacks scalar x y z properties");
  const auto n = static_cast<Eigen::Index>(v->count);
  Cloud c;
  for (const std::string& line : doc.comments) {
    if (starts_with(line, kHistoryTag)) c.history.push_back(line.substr(std::strlen(kHistoryTag)));
    else if (starts_with(line, kParametersTag)) c.parameters = line.substr(std::strlen(kParametersTag));
    else c.comments.push_back(line);
  }
  c.points.resize(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) c.points.row(i) << px->values[i], py->values[i], pz->values[i];

  const ply::Property* nx = v->find("nx");
  const ply::Property* ny = v->find("ny");
  const ply::Property* nz = v->find("nz");
  if (nx && ny && nz && !nx->is_list && !ny->is_list && !nz->is_list) {
    c.normals.resize(n, 3);
    for (Eigen::Index i = 0; i < n; ++i) c.normals.row(i) << nx->values[i], ny->values[i], nz->values[i];
  }

  const ply::Property* cr = find_any(*v, {"red", "r", "diffuse_red"});
  const ply::Property* cg = find_any(*v, {"green", "g", "diffuse_green"});
  const ply::Property* cb = find_any(*v, {"blue", "b", "diffuse_blue"});
  if (cr && cg && cb && !cr->is_list && !cg->is_list && !cb->is_list) {
    c.colors.resize(n, 3);
    const ply::Property* ch[3] = {cr, cg, cb};
    for (int k = 0; k < 3; ++k) {
      // Float colours are in [0,1] by convention; integer colours wider than a byte are scaled.
      const bool unit = !ply::is_integer(ch[k]->type);
      const double scale = unit ? 255.0 : (ch[k]->type == ply::Type::uint16 ? 255.0 / 65535.0 : 1.0);
      for (Eigen::Index i = 0; i < n; ++i) {
        const double x = std::round(ch[k]->values[i] * scale);
        c.colors(i, k) = static_cast<std::uint8_t>(std::clamp(std::isfinite(x) ? x : 0.0, 0.0, 255.0));
      }
    }
  }

  for (const ply::Property& p : v->properties) {
    if (p.is_list) continue;
    if (p.name == "x" || p.name == "y" || p.name == "z" || p.name == "nx" || p.name == "ny" || p.name == "nz") continue;
    if (c.has_colors() && is_colour_name(p.name)) continue;
    std::string fname = starts_with(p.name, "scalar_") ? p.name.substr(7) : p.name;
    if (fname.empty() || c.field(fname)) continue;
    c.set_field(fname, Eigen::Map<const Eigen::VectorXd>(p.values.data(), n));
  }

  if (const ply::Element* f = doc.find("face")) {
    const ply::Property* idx = find_any(*f, {"vertex_indices", "vertex_index"});
    if (idx && idx->is_list) {
      std::vector<std::int32_t> tri;
      for (std::size_t i = 0; i < f->count; ++i) {
        const std::size_t k = idx->list_size(i), o = idx->offsets[i];
        for (std::size_t j = 1; j + 1 < k; ++j)  // fan triangulation of polygons
          for (std::size_t t : {o, o + j, o + j + 1}) {
            const double id = idx->values[t];
            if (!(id >= 0 && id < double(n)))
              fail(Exit::data, name, "face " + std::to_string(i) + " refers to vertex " + format_double(id) +
                                         ", outside 0.." + std::to_string(n - 1));
            tri.push_back(static_cast<std::int32_t>(id));
          }
      }
      c.faces = Eigen::Map<const Faces>(tri.data(), Eigen::Index(tri.size() / 3), 3);
    }
  }
  validate(c, name, require_finite);
  return c;
}

ply::File cloud_to_ply(const Cloud& c, const PlyWriteOptions& opt) {
  ply::File doc;
  doc.format = opt.format;
  doc.comments = c.comments;
  for (const std::string& h : c.history) doc.comments.push_back(kHistoryTag + h);
  if (!c.parameters.empty()) doc.comments.push_back(kParametersTag + c.parameters);
  ply::Element v;
  v.name = "vertex";
  v.count = static_cast<std::size_t>(c.size());
  auto column = [&](const std::string& pname, ply::Type t, auto get) {
    ply::Property p;
    p.name = pname;
    p.type = t;
    p.values.resize(v.count);
    for (std::size_t i = 0; i < v.count; ++i) p.values[i] = get(Eigen::Index(i));
    v.properties.push_back(std::move(p));
  };
  const char* xyz[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) column(xyz[k], ply::Type::float64, [&](Eigen::Index i) { return c.points(i, k); });
  if (c.has_normals()) {
    const char* nn[3] = {"nx", "ny", "nz"};
    for (int k = 0; k < 3; ++k) column(nn[k], ply::Type::float64, [&](Eigen::Index i) { return c.normals(i, k); });
  }
  if (c.has_colors()) {
    const char* rgb[3] = {"red", "green", "blue"};
    for (int k = 0; k < 3; ++k) column(rgb[k], ply::Type::uint8, [&](Eigen::Index i) { return double(c.colors(i, k)); });
  }
  for (const Field& f : c.fields) {
    // A float field that would overflow to infinity is written as double instead.
    const ply::Type t = fits_float(f.values) ? opt.field_type : ply::Type::float64;
    column("scalar_" + f.name, t, [&](Eigen::Index i) {
      return t == ply::Type::float32 ? double(static_cast<float>(f.values[i])) : f.values[i];
    });
  }
  doc.elements.push_back(std::move(v));
  if (c.has_faces()) {
    ply::Element f;
    f.name = "face";
    f.count = static_cast<std::size_t>(c.faces.rows());
    ply::Property p;
    p.name = "vertex_indices";
    p.is_list = true;
    p.count_type = ply::Type::uint8;
    p.type = ply::Type::int32;
    p.offsets.reserve(f.count + 1);
    p.offsets.push_back(0);
    for (std::size_t i = 0; i < f.count; ++i) {
      for (int k = 0; k < 3; ++k) p.values.push_back(c.faces(Eigen::Index(i), k));
      p.offsets.push_back(p.values.size());
    }
    f.properties.push_back(std::move(p));
    doc.elements.push_back(std::move(f));
  }
  return doc;
}

}  // namespace tec
