#include "tec/target/build.hpp"

#include <cmath>
#include <functional>
#include <memory>

#include "tec/core/error.hpp"
#include "tec/core/strings.hpp"
#include "tec/geodesic/heat.hpp"
#include "tec/geometry/filters.hpp"
#include "tec/geometry/kdtree.hpp"
#include "tec/io/cloud_io.hpp"
#include "tec/laplace/laplace.hpp"
#include "tec/spectral/eigs_h5.hpp"
#include "tec/target/target_h5.hpp"

namespace tec::target {
namespace {

bool is_color_rule(const std::string& kind) { return kind == "red-full" || kind == "hsv" || kind == "color"; }

// FILE:REST split at the last ':' (HDF5 paths start with '/', columns are names or numbers).
std::pair<std::string, std::string> file_and_part(const std::string& spec, const std::string& option) {
  const auto at = spec.rfind(':');
  if (at == std::string::npos || at == 0 || at + 1 == spec.size())
    fail(Exit::usage, "", option + " '" + spec + "': want FILE:" + (option == "--dataset" ? "/PATH" : "COLUMN"));
  return {spec.substr(0, at), spec.substr(at + 1)};
}

void check_length(const Eigen::VectorXd& v, Eigen::Index n, const std::string& file, const std::string& what) {
  if (v.size() != n)
    fail(Exit::data, file, what + " has " + std::to_string(v.size()) + " values for " + std::to_string(n) + " points");
}

Eigen::VectorXd color_rule(const Cloud& c, const Source& s, const BuildOptions& o, const std::string& name) {
  if (!c.has_colors()) fail(Exit::data, name, "has no colours: --" + s.kind + " needs red green blue per point");
  if (s.kind == "red-full") return red_full(c.colors);
  if (s.kind == "hsv") return hsv_select(c.colors, parse_hsv(s.value));
  const std::vector<double> rgb = parse_numbers(s.value, 3, "--color");
  const Eigen::Vector3d ref(rgb[0], rgb[1], rgb[2]);
  return o.color_sigma > 0 ? color_soft(c.colors, ref, o.color_sigma) : color_within(c.colors, ref, o.color_tolerance);
}

}  // namespace

std::vector<double> parse_numbers(const std::string& spec, std::size_t n, const std::string& option) {
  std::vector<double> v;
  std::string cur;
  for (std::size_t i = 0; i <= spec.size(); ++i) {
    if (i == spec.size() || spec[i] == ',') {
      char* end = nullptr;
      const double x = std::strtod(cur.c_str(), &end);
      if (cur.empty() || end != cur.c_str() + cur.size() || !std::isfinite(x))
        fail(Exit::usage, "", option + " '" + spec + "': '" + cur + "' is not a number");
      v.push_back(x);
      cur.clear();
    } else {
      cur += spec[i];
    }
  }
  if (v.size() != n) fail(Exit::usage, "", option + " '" + spec + "': want " + std::to_string(n) + " comma-separated numbers");
  return v;
}

namespace {

// What one source option gives, before the sources are combined; what it found goes to `r`.
struct SourceInput {
  const Cloud& c;
  const h5::File* file;  // the input when it is HDF5
  const BuildOptions& o;
  const std::string& name;
  double h;
  std::function<Eigen::VectorXd(const Eigen::Vector3d&)> distance;  // along the surface from the point nearest
};

// Distances along the surface as BuildOptions::distance says; the heat method's Laplacian and
// factorizations built at the first disk or Gaussian and reused for the others.
class SurfaceDistance {
 public:
  SurfaceDistance(const Cloud& c, const std::string& how, const std::string& name) : c_(c), name_(name) {
    if (how != "graph" && how != "heat") fail(Exit::usage, "", "--distance must be graph or heat, not '" + how + "'");
    heat_ = how == "heat";
  }
  Eigen::VectorXd operator()(const Eigen::Vector3d& from) {
    if (!heat_) return graph_distance(c_.points, from);
    if (!method_) {
      laplace::Options lo;
      lo.keep_faces = true;
      lap_ = with_file(name_, [&] {
        return c_.has_faces() ? laplace::mesh_laplacian(c_.points, c_.faces, lo) : laplace::point_cloud_laplacian(c_.points, lo);
      });
      method_ = with_file(name_, [&] { return std::make_unique<geodesic::HeatMethod>(c_.points, lap_, geodesic::Options{}); });
    }
    Eigen::Index nearest = 0;
    (c_.points.rowwise() - from.transpose()).rowwise().squaredNorm().minCoeff(&nearest);
    return method_->distance({std::uint32_t(nearest)});
  }

 private:
  const Cloud& c_;
  const std::string& name_;
  bool heat_ = false;
  laplace::Result lap_;
  std::unique_ptr<geodesic::HeatMethod> method_;
};

// --image: a mask seen by one camera, projected onto the points that face it.
Eigen::VectorXd image_term(const SourceInput& in, const Source& s, nlohmann::json& r) {
  const BuildOptions& o = in.o;
  if (o.ortho.has_value() == o.pinhole.has_value())
    fail(Exit::usage, "", "--image needs one camera: --ortho DX,DY,DZ (with --image-width) or --pinhole FX,FY,CX,CY");
  const Image img = read_image(s.value);
  const Projection pr = with_file(s.value, [&] { return o.ortho ? project(in.c, img, *o.ortho, in.h) : project(in.c, img, *o.pinhole, in.h); });
  r["width"] = img.width;
  r["height"] = img.height;
  r["visible_points"] = pr.visible;
  r["points_in_image"] = pr.in_image;
  return pr.values;
}

// --measured: the closed loop; the marker left in a new capture (by the colour rules given,
// else the red-full rule), moved onto the reference cloud over the previous target.
Eigen::VectorXd measured_term(const SourceInput& in, const Source& s, std::vector<Source>& rules, nlohmann::json& r) {
  const BuildOptions& o = in.o;
  const Eigen::Index n = in.c.size();
  const Cloud m = o.measured_voxel > 0 ? voxel_average(io::read_cloud(s.value), o.measured_voxel) : io::read_cloud(s.value);
  Eigen::VectorXd marker = Eigen::VectorXd::Zero(m.size());
  if (rules.empty()) rules.push_back(Source{"red-full", ""});
  for (const Source& q : rules) marker = marker.cwiseMax(color_rule(m, q, o, s.value));
  Eigen::VectorXd previous = Eigen::VectorXd::Zero(n);
  if (in.file && in.file->has("/target/p")) previous = read_target(*in.file).raw;
  const double radius = o.radius > 0 ? o.radius : 2 * in.h;
  const Transfer tr = transfer(in.c.points, previous, m.points, marker, radius);
  r["capture_points"] = m.size();
  r["capture_marked"] = Eigen::Index((marker.array() > 0).count());
  r["seen"] = tr.seen;
  r["unseen_kept"] = n - tr.seen;
  r["radius"] = radius;
  r["previous_mass"] = previous.sum();
  return tr.values;
}

Eigen::VectorXd source_term(const SourceInput& in, const Source& s, std::vector<Source>& rules, nlohmann::json& r) {
  const Eigen::Index n = in.c.size();
  if (is_color_rule(s.kind)) return color_rule(in.c, s, in.o, in.name);
  if (s.kind == "field") {
    const Field* f = in.c.field(s.value);
    if (!f) fail(Exit::data, in.name, "has no per-point field '" + s.value + "'");
    return f->values;
  }
  if (s.kind == "dataset" || s.kind == "column") {
    const auto [path, part] = file_and_part(s.value, "--" + s.kind);
    const Eigen::VectorXd t = s.kind == "dataset" ? h5::File::open(path).read_vector(part) : read_text_column(path, part);
    check_length(t, n, path, s.kind == "dataset" ? part : "column " + part);
    return t;
  }
  if (s.kind == "image") return image_term(in, s, r);
  if (s.kind == "disk" || s.kind == "gaussian") {
    const std::vector<double> v = parse_numbers(s.value, 4, "--" + s.kind);
    const Eigen::Vector3d at(v[0], v[1], v[2]);
    if (!(v[3] > 0)) fail(Exit::usage, "", s.kind == "disk" ? "--disk: the radius must be positive" : "--gaussian: sigma must be positive");
    const Eigen::VectorXd d = in.distance(at);
    return s.kind == "disk" ? disk_of(d, v[3]) : gaussian_of(d, v[3]);
  }
  if (s.kind == "remaining") {
    Eigen::VectorXd t = h5::File::open(s.value).read_vector("/cover/remaining", "write it with tec-cover");
    check_length(t, n, s.value, "/cover/remaining");
    return t;
  }
  if (s.kind == "measured") return measured_term(in, s, rules, r);
  fail(Exit::internal, "", "unknown target source " + s.kind);
}

// --smooth: the target diffused in the file's eigenbasis.
Eigen::VectorXd smoothed(const Eigen::VectorXd& raw, const h5::File* file, const BuildOptions& o, const std::string& name, double h) {
  if (!file || !file->has("/eigs/values") || !file->has("/laplacian/M"))
    fail(Exit::data, name, "--smooth needs /laplacian and /eigs (run tec-laplace and tec-eigs first)");
  const spectral::StoredEigs e = spectral::read_eigs(*file);
  const Eigen::VectorXd M = file->read_vector("/laplacian/M");
  check_length(M, raw.size(), name, "/laplacian/M");
  if (e.vectors.rows() != raw.size()) fail(Exit::data, name, "/eigs/vectors does not have one row per point");
  return smooth(raw, M, e.values, e.vectors, o.smooth_alpha * h * h);
}

}  // namespace

// --reach: the target kept where the arm reaches; what that leaves out, measured on the
// target before.
ReachMask mask_by_reach(Eigen::VectorXd& raw, const std::string& file, const std::string& name, std::string& description) {
  const Cloud r = io::read_cloud(file);
  if (r.size() != raw.size())
    fail(Exit::data, file, "--reach: " + std::to_string(r.size()) + " points for the " + std::to_string(raw.size()) + " of " + name +
                               " (give tec-track reach's output for this cloud)");
  const Field* f = r.field("reachable");
  if (!f) fail(Exit::data, file, "--reach: no field 'reachable' (give tec-track reach's output)");
  ReachMask m;
  m.applied = true;
  const double total = raw.sum();
  double out2 = 0, out = 0;
  for (Eigen::Index i = 0; i < raw.size(); ++i) {
    if (f->values[i] > 0) {
      ++m.reachable;
      continue;
    }
    out += raw[i], out2 += raw[i] * raw[i];
    raw[i] = 0;
  }
  m.left_out = total > 0 ? out / total : 0.0;
  m.epsilon_achievable = total > 0 ? std::sqrt(out2) / total : 0.0;
  description += " --reach " + file;
  return m;
}

Built build_target(const Cloud& c, const h5::File* file, const BuildOptions& o, const std::string& name) {
  Built b;
  const Eigen::Index n = c.size();
  if (n == 0) fail(Exit::data, name, "has no points");
  b.h = file && file->has_attr("/laplacian", "h") ? file->attr("/laplacian", "h").get<double>() : laplace::neighbor_spacing(c.points);
  const bool closed_loop = std::any_of(o.sources.begin(), o.sources.end(), [](const Source& s) { return s.kind == "measured"; });
  SurfaceDistance distance(c, o.distance, name);
  const SourceInput in{c, file, o, name, b.h, std::ref(distance)};
  std::vector<Eigen::VectorXd> terms;
  std::vector<Source> rules;  // colour rules applied to the capture in the closed loop
  for (const Source& s : o.sources) {
    if (closed_loop && is_color_rule(s.kind)) {
      rules.push_back(s);
      continue;
    }
    nlohmann::json r = {{"kind", s.kind}};
    if (!s.value.empty()) r["value"] = s.value;
    Eigen::VectorXd t = source_term(in, s, rules, r);
    if ((t.array() < 0).any() || !t.allFinite())
      fail(Exit::data, s.kind == "field" ? name : s.value, "--" + s.kind + " gives negative or non-finite values");
    r["selected"] = Eigen::Index((t.array() > 0).count());
    r["mass"] = t.sum();
    b.report.push_back(r);
    terms.push_back(std::move(t));
    b.description += (b.description.empty() ? "" : " ") + ("--" + s.kind) + (s.value.empty() ? "" : " " + s.value);
  }
  b.raw = combine(terms, o.weights, o.how);
  if (o.threshold > 0) b.raw = threshold(std::move(b.raw), o.threshold);
  if (o.smooth_alpha > 0) b.raw = smoothed(b.raw, file, o, name, b.h);
  if (!o.reach.empty()) b.reach = mask_by_reach(b.raw, o.reach, name, b.description);
  std::string why;
  for (const auto& r : b.report)
    why += (why.empty() ? "" : "; ") + ("--" + r["kind"].get<std::string>()) +
           (r.contains("value") ? " " + r["value"].get<std::string>() : "") + " selected " +
           std::to_string(r["selected"].get<Eigen::Index>()) + " of " + std::to_string(n) + " points";
  if (o.threshold > 0) why += ", threshold " + format_double(o.threshold);
  if (b.reach.applied) why += ", " + std::to_string(b.reach.reachable) + " points in reach (--reach)";
  b.p = normalize(b.raw, why);
  return b;
}

}  // namespace tec::target
