#include "tec/view/view.hpp"

#include <algorithm>
#include <cmath>

#include "tec/core/error.hpp"
#include "tec/core/limits.hpp"
#include "tec/core/strings.hpp"
#include "tec/eval/track.hpp"
#include "tec/geometry/axes.hpp"
#include "tec/geometry/kdtree.hpp"
#include "tec/io/cloud_io.hpp"
#include "tec/laplace/fans.hpp"

namespace tec::view {

using nlohmann::json;

std::string base64(const void* data, std::size_t bytes) {
  static const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* p = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((bytes + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes; i += 3) {
    const unsigned v = unsigned(p[i]) << 16 | unsigned(p[i + 1]) << 8 | p[i + 2];
    for (int s : {18, 12, 6, 0}) out += alphabet[(v >> s) & 63];
  }
  if (i < bytes) {
    const unsigned v = unsigned(p[i]) << 16 | (i + 1 < bytes ? unsigned(p[i + 1]) << 8 : 0u);
    out += alphabet[(v >> 18) & 63];
    out += alphabet[(v >> 12) & 63];
    out += i + 1 < bytes ? alphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

namespace {

template <typename T>
json buffer(const std::vector<T>& v, const char* dtype) {
  return {{"dtype", dtype}, {"length", v.size()}, {"b64", base64(v.data(), v.size() * sizeof(T))}};
}

struct Shown {
  std::vector<Eigen::Index> rows;  // the cloud's rows on the page
  std::size_t stride = 1;
};

std::vector<float> pick(const Eigen::VectorXd& v, const Shown& s) {
  std::vector<float> out;
  out.reserve(s.rows.size());
  for (Eigen::Index i : s.rows) out.push_back(float(v[i]));
  return out;
}

// A field for the selector: its values on the shown points and its range.
void add_field(json& fields, json& buffers, const std::string& name, const std::string& label, const Eigen::VectorXd& v,
               const Shown& s, const std::string& colormap) {
  if (v.size() == 0) return;
  const std::vector<float> vals = pick(v, s);
  const auto [lo, hi] = std::minmax_element(vals.begin(), vals.end());
  fields.push_back({{"name", name}, {"label", label}, {"min", *lo}, {"max", *hi}, {"colormap", colormap}});
  buffers["field:" + name] = buffer(vals, "f32");
}

// Every field the file has for the points shown: the target, a run's final c, u, s and dirt,
// the cloud's fields, the boundary, the camera colour; a bare cloud's height.
void add_fields(const h5::File& f, const Cloud& cloud, const Shown& shown, const Eigen::Vector3d& up, json& fields, json& buffers) {
  const Eigen::Index N = cloud.points.rows();
  if (f.has("/target/p")) add_field(fields, buffers, "target", "target p", f.read_vector("/target/p"), shown, "grey-red");
  if (f.has("/cover/projected")) {
    if (f.has("/cover/c")) add_field(fields, buffers, "coverage", "coverage c (final)", f.read_vector("/cover/c"), shown, "viridis");
    if (f.has("/cover/u")) add_field(fields, buffers, "potential", "potential u (final)", f.read_vector("/cover/u"), shown, "coolwarm");
    if (f.has("/cover/s")) add_field(fields, buffers, "source", "source s (final)", f.read_vector("/cover/s"), shown, "viridis");
    if (f.has("/cover/remaining")) add_field(fields, buffers, "remaining", "remaining (dirt)", f.read_vector("/cover/remaining"), shown, "grey-red");
  }
  for (const Field& fl : cloud.fields) add_field(fields, buffers, "fields/" + fl.name, fl.name, fl.values, shown, "viridis");
  if (f.has("/laplacian/boundary")) {
    const std::vector<std::uint8_t> b = f.read_u8("/laplacian/boundary");
    Eigen::VectorXd v = Eigen::VectorXd::Zero(N);  // a shorter dataset leaves the rest unflagged
    for (Eigen::Index i = 0; i < N && std::size_t(i) < b.size(); ++i) v[i] = b[std::size_t(i)];
    add_field(fields, buffers, "boundary", "boundary (fan not closed)", v, shown, "grey-red");
  }
  if (cloud.has_colors()) {
    std::vector<std::uint8_t> rgb;
    rgb.reserve(3 * shown.rows.size());
    for (Eigen::Index i : shown.rows)
      for (int c = 0; c < 3; ++c) rgb.push_back(cloud.colors(i, c));
    fields.push_back({{"name", "rgb"}, {"label", "camera colour"}, {"min", 0}, {"max", 255}, {"colormap", "rgb"}});
    buffers["field:rgb"] = buffer(rgb, "u8");
  }
  if (fields.empty()) {  // a bare cloud: height along the view's up
    Eigen::VectorXd height(N);
    for (Eigen::Index i = 0; i < N; ++i) height[i] = cloud.points.row(i).dot(up);
    add_field(fields, buffers, "height", "height", height, shown, "viridis");
  }
}

// A run's path (agent o.agent), the surface normals along it, the points each step touched
// (within r_a), and the metric; the run's attributes go to `params`.
void add_trajectory(const h5::File& f, const std::string& name, const Options& o, const KdTree& tree, double spacing, json& d,
                    json& buffers, json& params) {
  json attrs = json::object();
  for (const std::string& a : f.attr_names("/cover")) attrs[a] = f.attr("/cover", a);
  params["cover"] = attrs;
  std::vector<std::uint64_t> shape;
  const std::vector<double> proj = f.read_flat("/cover/projected", shape);
  if (shape.size() != 3 || shape[2] != 3) fail(Exit::data, name, "/cover/projected is not (steps, agents, 3)");
  const std::uint64_t T = shape[0], agents = shape[1];
  if (o.agent < 0 || std::uint64_t(o.agent) >= agents)
    fail(Exit::usage, name, "--agent " + std::to_string(o.agent) + ": the run has " + std::to_string(agents) + " agent(s)");
  std::vector<std::uint64_t> nshape;
  const std::vector<double> nor = f.has("/cover/normal") ? f.read_flat("/cover/normal", nshape) : std::vector<double>(proj.size(), 0.0);
  if (nor.size() != proj.size()) fail(Exit::data, name, "/cover/normal and /cover/projected differ in shape");
  const double radius = attrs.value("agent_radius", 5 * spacing);
  std::vector<float> path, normal;
  std::vector<std::uint32_t> ptr{0}, touched;
  std::vector<std::pair<std::uint32_t, double>> near;
  for (std::uint64_t t = 0; t < T; ++t) {
    const std::size_t at = std::size_t((t * agents + std::uint64_t(o.agent)) * 3);
    const Eigen::Vector3d x(proj[at], proj[at + 1], proj[at + 2]);
    for (int c = 0; c < 3; ++c) path.push_back(float(x[c])), normal.push_back(float(nor[at + std::size_t(c)]));
    tree.radius(x, radius, near);
    for (const auto& e : near) touched.push_back(e.first);
    ptr.push_back(std::uint32_t(touched.size()));
  }
  buffers["path"] = buffer(path, "f32");
  buffers["normal"] = buffer(normal, "f32");
  buffers["touch_ptr"] = buffer(ptr, "u32");
  buffers["touch_idx"] = buffer(touched, "u32");
  d["trajectory"] = {{"steps", T}, {"dt", attrs.value("dt", 1.0)}, {"radius", radius}, {"agents", agents}, {"agent", o.agent}};
  if (f.has("/cover/epsilon_normalized")) {
    const Eigen::VectorXd e = f.read_vector("/cover/epsilon_normalized");
    buffers["metric"] = buffer(std::vector<float>(e.data(), e.data() + e.size()), "f32");
    d["metric_name"] = "epsilon_t / epsilon_0";
  }
}

// The sponge's contact in the log's base frame, back onto the run's cloud; at most 20,000
// samples of those in contact.
void add_contacts(const h5::File& track, json& d, json& buffers) {
  if (!track.has("/track/contact_point") || !track.has_attr("/track", "object_pose"))
    fail(Exit::data, track.name(), "not a tec-track simulate log (no /track/contact_point or object_pose)");
  const Eigen::Isometry3d back = eval::log_to_cloud(track);
  const h5::RowMatrixXd C = track.read_matrix("/track/contact_point");
  const std::vector<std::uint8_t> in = track.read_u8("/track/in_contact");
  const Eigen::Index every = std::max<Eigen::Index>(1, (C.rows() + 19999) / 20000);
  std::vector<float> contact;
  for (Eigen::Index t = 0; t < C.rows(); t += every) {
    if (std::size_t(t) >= in.size() || !in[std::size_t(t)]) continue;
    const Eigen::Vector3d x = back * Eigen::Vector3d(C.row(t).transpose());
    for (int c = 0; c < 3; ++c) contact.push_back(float(x[c]));
  }
  buffers["contact"] = buffer(contact, "f32");
  d["contact"] = {{"samples", contact.size() / 3}, {"every", every}, {"log", track.name()}};
}

// The surface as triangles, so that it reads as a surface with no see-through gaps whatever the
// sampling (round splats close a capture's surface only where no gap is wider than they are, and
// a uniform random sampling has gaps three times its mean spacing): a mesh's own faces when every
// vertex is shown, else the union of the Delaunay fans of the shown points (the fans the robust
// Laplacian is built on, from its 30 neighbours: with 12, a uniform random 10k bowl kept holes
// where a Delaunay neighbour lies beyond the 12th nearest), each triangle once. Normals for the shading: the
// file's, else the mesh's area-weighted face normals or the fans' PCA normals (their sign does not
// matter: the page shades by |n · view|).
void add_surface(const Cloud& cloud, const Shown& shown, const Points& P, json& d, json& buffers) {
  const auto n = Eigen::Index(P.rows());
  std::vector<std::uint32_t> tri;
  Points normals;
  std::string from;
  if (cloud.has_faces() && shown.stride == 1) {
    from = "faces";
    normals = Points::Zero(n, 3);
    for (Eigen::Index f = 0; f < cloud.faces.rows(); ++f) {
      const auto a = cloud.faces(f, 0), b = cloud.faces(f, 1), c = cloud.faces(f, 2);
      const Eigen::RowVector3d area = (P.row(b) - P.row(a)).cross(P.row(c) - P.row(a));
      for (auto v : {a, b, c}) {
        tri.push_back(std::uint32_t(v));
        normals.row(v) += area;
      }
    }
  } else if (n >= 4) {
    from = "fans";
    const int k = int(std::min<Eigen::Index>(30, n - 1));
    const std::vector<std::uint32_t> nbr = laplace::nearest_neighbors(P, k);
    normals = laplace::neighbor_normals(P, nbr, k, laplace::Compat::none);
    std::vector<laplace::Triangle> soup = laplace::delaunay_fans(P, normals, nbr, k, laplace::Compat::none).triangles;
    for (auto& t : soup) std::sort(t.begin(), t.end());
    std::sort(soup.begin(), soup.end());
    soup.erase(std::unique(soup.begin(), soup.end()), soup.end());
    for (const auto& t : soup) tri.insert(tri.end(), t.begin(), t.end());
  } else {
    return;
  }
  if (cloud.normals.rows() == cloud.points.rows() && cloud.normals.rows() > 0)
    for (Eigen::Index k = 0; k < n; ++k) normals.row(k) = cloud.normals.row(shown.rows[std::size_t(k)]);
  std::vector<float> nf(std::size_t(3 * n));
  for (Eigen::Index k = 0; k < n; ++k) {
    const Eigen::RowVector3d v = normals.row(k).norm() > 0 ? Eigen::RowVector3d(normals.row(k).normalized()) : Eigen::RowVector3d(0, 0, 1);
    for (int c = 0; c < 3; ++c) nf[std::size_t(3 * k + c)] = float(v[c]);
  }
  buffers["triangles"] = buffer(tri, "u32");
  buffers["normals"] = buffer(nf, "f32");
  d["surface"] = {{"triangles", tri.size() / 3}, {"from", from}};
}

// --field, or the target, the camera colour or the first field; Exit::usage for one the file lacks.
std::string default_field(const Options& o, const h5::File& f, const Cloud& cloud, const json& fields, const std::string& name) {
  std::string def = o.field;
  if (def.empty()) def = f.has("/target/p") ? "target" : cloud.has_colors() ? "rgb" : fields[0]["name"].get<std::string>();
  if (std::none_of(fields.begin(), fields.end(), [&](const json& x) { return x["name"] == def; })) {
    std::string names;
    for (const json& x : fields) names += (names.empty() ? "" : ", ") + x["name"].get<std::string>();
    fail(Exit::usage, name, "--field '" + def + "': the file has " + names);
  }
  return def;
}

}  // namespace

json page_data(const h5::File& f, const std::string& name, const Options& o, const h5::File* track) {
  const Cloud cloud = with_file(name, [&] { return io::read_cloud_h5(f); });
  const Eigen::Index N = cloud.points.rows();
  if (N == 0) fail(Exit::data, name, "no points to show");
  Shown shown;
  shown.stride = o.max_points > 0 ? std::max<std::size_t>(1, (std::size_t(N) + o.max_points - 1) / o.max_points) : 1;
  for (Eigen::Index i = 0; i < N; i += Eigen::Index(shown.stride)) shown.rows.push_back(i);
  const auto n = Eigen::Index(shown.rows.size());
  Points P(n, 3);
  for (Eigen::Index k = 0; k < n; ++k) P.row(k) = cloud.points.row(shown.rows[std::size_t(k)]);

  json d, buffers = json::object(), fields = json::array();
  std::vector<float> pos;
  pos.reserve(std::size_t(3 * n));
  for (Eigen::Index k = 0; k < n; ++k)
    for (int c = 0; c < 3; ++c) pos.push_back(float(P(k, c)));
  buffers["positions"] = buffer(pos, "f32");
  // Where to look from: along the least spread, the most spread up (as tec-eval renders).
  const Eigen::RowVector3d centre = P.colwise().mean();
  const Eigen::Matrix3d axes = principal_axes(P);
  const Eigen::Vector3d view_dir = axes.col(0), up = axes.col(2);
  const double size = (P.colwise().maxCoeff() - P.colwise().minCoeff()).norm();
  // Point size: about the mean spacing of the shown points.
  double spacing = mean_spacing(P);
  if (!(spacing > 0)) spacing = size / std::sqrt(double(n));  // one point, or all coincident
  const KdTree tree(P);
  add_fields(f, cloud, shown, up, fields, buffers);
  json params = json::object();
  if (const auto p = f.attr_string("/", "parameters")) {
    // Too deep or not JSON: kept as the text it is (limits::parse_json refuses both).
    try {
      params["file"] = limits::parse_json(*p, name);
    } catch (const Error&) {
      params["file"] = *p;
    }
  }
  add_surface(cloud, shown, P, d, buffers);
  if (f.has("/cover/projected")) add_trajectory(f, name, o, tree, spacing, d, buffers, params);
  if (track) add_contacts(*track, d, buffers);
  d["fields"] = fields;
  d["default_field"] = default_field(o, f, cloud, fields, name);
  d["buffers"] = buffers;
  d["center"] = {centre[0], centre[1], centre[2]};
  d["size"] = size;
  d["view"] = {view_dir[0], view_dir[1], view_dir[2]};
  d["up"] = {up[0], up[1], up[2]};
  d["point_size"] = 2.4 * spacing;  // round splats this wide close a capture's surface
  d["points_total"] = N;
  d["points_shown"] = n;
  d["note"] = shown.stride > 1 ? "showing " + std::to_string(n) + " of " + std::to_string(N) + " points (every " +
                                     std::to_string(shown.stride) + "th; --max-points)"
                               : "all " + std::to_string(N) + " points";
  d["parameters"] = params;
  d["history"] = cloud.history;
  d["file"] = name;
  return d;
}

namespace {

// JSON inside <script>: "</" would end the element; "<\/" is the same JSON string.
std::string script_safe(std::string s) {
  for (std::size_t at = s.find("</"); at != std::string::npos; at = s.find("</", at + 3)) s.replace(at, 2, "<\\/");
  return s;
}

const char* kStyle = R"(
body { margin: 0; font: 13px sans-serif; display: flex; height: 100vh; overflow: hidden; }
#view { flex: 1; min-width: 0; position: relative; }
#side { width: 340px; padding: 10px; overflow-y: auto; overflow-x: hidden; border-left: 1px solid #ccc; box-sizing: border-box; }
#side canvas { max-width: 100%; }
#params { width: 100%; border-collapse: collapse; font-size: 11px; table-layout: fixed; }
#params td { border-bottom: 1px solid #eee; padding: 1px 3px; vertical-align: top; overflow-wrap: anywhere; }
#params td:first-child { color: #555; width: 45%; }
#size-row { display: flex; gap: 6px; align-items: center; margin: 6px 0; }
#point-size { flex: 1; }
#side h1 { font-size: 15px; margin: 0 0 6px; word-break: break-all; }
#side h2 { font-size: 13px; margin: 12px 0 4px; }
#history { font-size: 11px; padding-left: 16px; word-break: break-all; }
#timeline { margin: 8px 0; }
#step { width: 100%; }
#note { color: #555; }
)";

}  // namespace

std::string page(const json& data, const std::string& script, const std::string& notices, const std::string& title) {
  std::string h;
  h += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" + xml_escape(title) + "</title>\n";
  h += "<!-- Made by tec-view. It loads nothing: the viewer and the data are below.\n" + xml_escape(notices) + "\n-->\n";
  h += std::string("<style>") + kStyle + "</style>\n</head>\n<body>\n<div id=\"view\"></div>\n<div id=\"side\">\n";
  h += "<h1>" + xml_escape(title) + "</h1>\n<div id=\"note\"></div>\n";
  h += "<h2>Colour</h2>\n<select id=\"field\"></select>\n<canvas id=\"colorbar\" width=\"220\" height=\"220\"></canvas>\n";
  h += "<div id=\"draw-row\"><label for=\"draw\">draw</label> <select id=\"draw\"><option value=\"surface\">surface</option>"
       "<option value=\"points\">points</option></select></div>\n";
  h += "<div id=\"size-row\"><label for=\"point-size\">point size</label>"
       "<input id=\"point-size\" type=\"range\" min=\"0.25\" max=\"4\" step=\"0.05\" value=\"1\">"
       "<button id=\"png\">save PNG</button></div>\n";
  h += "<div id=\"timeline\"><h2>Time</h2><button id=\"play\">play</button> <span id=\"step-label\"></span>\n"
       "<input id=\"step\" type=\"range\" min=\"0\" max=\"0\" value=\"0\">\n"
       "<canvas id=\"metric\" width=\"320\" height=\"160\"></canvas></div>\n";
  h += "<h2>Parameters</h2>\n<table id=\"params\"></table>\n<h2>History</h2>\n<ol id=\"history\"></ol>\n</div>\n";
  h += "<script id=\"tec-data\" type=\"application/json\">" + script_safe(limits::json_text(data)) + "</script>\n";
  h += "<script>" + script + "</script>\n</body>\n</html>\n";
  return h;
}

}  // namespace tec::view
