#include "tec/info/info.hpp"

#include <algorithm>
#include <filesystem>
#include <set>
#include <sstream>

#include "tec/core/error.hpp"
#include "tec/core/limits.hpp"
#include "tec/core/strings.hpp"
#include "tec/geometry/pieces.hpp"
#include "tec/geometry/kdtree.hpp"
#include "tec/io/bytes.hpp"
#include "tec/io/cloud_io.hpp"
#include "tec/laplace/laplace.hpp"

namespace tec::info {
namespace {

using nlohmann::json;

json parsed_parameters(const std::string& text) {
  if (text.empty()) return nullptr;
  // Nested too deep to parse without deep recursion: shown as text, like any non-JSON.
  if (limits::json_depth(text) > limits::kMaxNesting) return json(text);
  json j = json::parse(text, nullptr, false);
  return j.is_discarded() ? json(text) : j;
}

json range_of(const Eigen::Ref<const Eigen::VectorXd>& v) {
  if (v.size() == 0) return {{"min", nullptr}, {"max", nullptr}, {"mean", nullptr}};
  return {{"min", v.minCoeff()}, {"max", v.maxCoeff()}, {"mean", v.mean()}};
}

json cloud_report(const Cloud& c, const Options& opt, const Eigen::VectorXd* target) {
  json r;
  r["points"] = c.size();
  r["faces"] = c.faces.rows();
  const Eigen::Vector3d lo = c.points.colwise().minCoeff(), hi = c.points.colwise().maxCoeff();
  r["bbox"] = {{"min", {lo.x(), lo.y(), lo.z()}}, {"max", {hi.x(), hi.y(), hi.z()}}};
  // Two lengths, two names: the mean distance to the nearest point, and h, the mean distance to
  // the 3 nearest — what tec-laplace stores as /laplacian/h and every default scales with.
  r["mean_spacing"] = opt.spacing ? json(mean_spacing(c.points)) : json(nullptr);
  const double h = opt.spacing ? laplace::neighbor_spacing(c.points) : 0.0;
  r["h"] = opt.spacing ? json(h) : json(nullptr);
  if (opt.spacing || opt.tool_radius > 0) {
    const Field* painted = c.field("target");
    const Eigen::VectorXd* p = target && target->size() == c.size() ? target : painted ? &painted->values : nullptr;
    r["pieces"] = pieces_report(c.points, opt.tool_radius > 0 ? opt.tool_radius : 5 * h, p);
  }
  r["normals"] = c.has_normals();
  r["colors"] = c.has_colors();
  if (c.has_normals()) r["normal_length"] = range_of(c.normals.rowwise().norm());
  if (c.has_colors()) {
    json ch;
    const char* names[3] = {"red", "green", "blue"};
    for (int k = 0; k < 3; ++k) ch[names[k]] = range_of(c.colors.col(k).cast<double>());
    // The paper's marker rule: points whose red channel is full.
    ch["full_red"] = (c.colors.col(0).array() == 255).count();
    r["color_channels"] = ch;
  }
  json fields = json::object();
  for (const Field& f : c.fields) fields[f.name] = range_of(f.values);
  r["fields"] = fields;
  return r;
}

// Hard links can make a group its own descendant or reach it by several paths: each group is
// listed under its first path only, and nesting is bounded (the walk recurses per level).
void walk_h5(const h5::File& f, const std::string& group, json& objects, const Options& opt, std::set<std::string>& seen,
             int depth = 0) {
  if (!seen.insert(f.object_id(group)).second) return;
  if (depth > limits::kMaxNesting)
    fail(Exit::data, f.name(), "HDF5 groups nested deeper than " + std::to_string(limits::kMaxNesting) + " levels at " + group.substr(0, 200));
  for (const std::string& child : f.children(group)) {
    const std::string path = (group == "/" ? "" : group) + "/" + child;
    json o;
    o["path"] = path;
    const h5::Kind k = f.kind(path);
    json attrs = json::object();
    for (const std::string& a : f.attr_names(path)) attrs[a] = f.attr(path, a);
    if (k == h5::Kind::dataset) {
      const auto di = f.info(path);
      o["kind"] = "dataset";
      o["shape"] = di.shape;
      o["dtype"] = di.dtype;
      std::uint64_t total = 1;
      for (auto d : di.shape) total *= d;
      if (di.dtype != "str" && di.dtype != "?" && total > 0 && total <= opt.range_limit) {
        std::vector<std::uint64_t> shape;  // any rank (tec-cover's per-agent (T, agents, 3))
        const std::vector<double> v = f.read_flat(path, shape);
        const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
        o["min"] = *lo;
        o["max"] = *hi;
      }
    } else {
      o["kind"] = k == h5::Kind::group ? "group" : "other";
    }
    if (!attrs.empty()) o["attrs"] = attrs;
    objects.push_back(o);
    if (k == h5::Kind::group) walk_h5(f, path, objects, opt, seen, depth + 1);
  }
}

json inspect_h5(const h5::File& f, const std::string& name, std::uintmax_t size, const Options& opt) {
  json r;
  r["file"] = name;
  r["bytes"] = size;
  r["format"] = io::format_name(io::Format::hdf5);
  json objects = json::array();
  std::set<std::string> seen;
  walk_h5(f, "/", objects, opt, seen);
  r["hdf5"]["objects"] = objects;
  json root = json::object();
  for (const std::string& a : f.attr_names("/"))
    if (a != "history" && a != "parameters") root[a] = f.attr("/", a);
  r["hdf5"]["attrs"] = root;
  r["history"] = io::read_history(f);
  r["file_parameters"] = parsed_parameters(f.attr_string("/", "parameters").value_or(""));
  if (f.kind("/points") == h5::Kind::dataset) {
    const Eigen::VectorXd p = f.kind("/target/p") == h5::Kind::dataset ? f.read_vector("/target/p") : Eigen::VectorXd();
    r.update(cloud_report(io::read_cloud_h5(f), opt, p.size() ? &p : nullptr));
  }
  return r;
}

}  // namespace

json inspect(const std::string& path, const Options& opt) {
  const std::string name = display_input(path);
  // A named HDF5 file is opened in place: eigenvector files run to gigabytes.
  if (io::is_regular_file(path)) {
    const io::Format f = opt.format != io::Format::unknown ? opt.format : io::detect_input_format(path, io::read_head(path, 4096));
    if (f == io::Format::hdf5) {
      const h5::File file = h5::File::open(path);  // its size too: the file opened, not what the name holds by now
      return inspect_h5(file, name, file.bytes_on_disk(), opt);
    }
  }
  // A stream (stdin, a FIFO, /dev/zero) once, bounded: an unknown start fails at once.
  const std::string bytes = io::is_regular_file(path) ? io::read_all(path) : io::read_all(path, io::cloud_stream_limits(path, opt.format));
  const io::Format fmt = opt.format != io::Format::unknown ? opt.format : io::detect_input_format(path, bytes.substr(0, 4096));
  if (fmt == io::Format::hdf5) return inspect_h5(h5::File::from_image(bytes, name, false), name, bytes.size(), opt);
  json r;
  r["file"] = name;
  r["bytes"] = bytes.size();
  r["format"] = io::format_name(fmt);
  if (fmt == io::Format::unknown) {
    if (bytes.empty()) fail(Exit::data, name, "empty file");
    fail(Exit::data, name, "unknown format (expected PLY, HDF5, PCD, XYZ/CSV, OBJ, STL, OFF or glTF)");
  }
  Cloud c;
  if (fmt == io::Format::ply) {
    const ply::File doc = ply::parse(bytes, name);
    json elems = json::array();
    for (const ply::Element& e : doc.elements) {
      json props = json::array();
      for (const ply::Property& p : e.properties)
        props.push_back({{"name", p.name},
                         {"type", p.is_list ? std::string("list ") + ply::type_name(p.count_type) + " " + ply::type_name(p.type)
                                            : std::string(ply::type_name(p.type))}});
      elems.push_back({{"name", e.name}, {"count", e.count}, {"properties", props}});
    }
    r["ply"] = {{"encoding", ply::format_name(doc.format)}, {"elements", elems}};
    c = cloud_from_ply(doc, name);
    r["comments"] = c.comments;
  } else {
    c = io::parse_cloud(bytes, path, fmt);
  }
  r["history"] = c.history;
  r["file_parameters"] = parsed_parameters(c.parameters);
  r.update(cloud_report(c, opt, nullptr));
  return r;
}

namespace {

std::string num(const json& v) {
  if (v.is_null()) return "-";
  if (v.is_number_integer() || v.is_number_unsigned()) return v.dump();
  return format_significant(v.get<double>(), 6);
}

}  // namespace

json pieces_report(const Points& points, double tool_radius, const Eigen::VectorXd* p) {
  if (p && !(p->sum() > 0)) p = nullptr;  // a target field with nothing painted says nothing
  const Pieces pieces = pieces_at(points, 2 * tool_radius);
  const std::vector<double> mass = p ? mass_per_piece(pieces, *p) : std::vector<double>();
  const double total = p ? p->sum() : 0.0;
  json list = json::array();
  for (int k = 0; k < pieces.count(); ++k) {
    const bool holds = p && mass[std::size_t(k)] > 0;
    if (k >= 20 && !holds) continue;
    json e = {{"points", pieces.points[std::size_t(k)]}, {"extent", pieces.extent[std::size_t(k)]}};
    if (p) e["target_mass"] = total > 0 ? mass[std::size_t(k)] / total : 0.0;
    list.push_back(e);
  }
  return {{"tool_radius", tool_radius}, {"join", pieces.join}, {"count", pieces.count()}, {"list", list}};
}

std::string to_text(const json& r) {
  std::ostringstream s;
  s << r["file"].get<std::string>() << ": " << r["format"].get<std::string>() << ", " << r["bytes"].dump() << " bytes\n";
  if (r.contains("ply")) {
    s << "  encoding     " << r["ply"]["encoding"].get<std::string>() << "\n";
    for (const auto& e : r["ply"]["elements"]) {
      s << "  element      " << e["name"].get<std::string>() << " " << e["count"].dump() << ":";
      for (const auto& p : e["properties"]) s << " " << p["name"].get<std::string>();
      s << "\n";
    }
  }
  if (r.contains("points")) {
    s << "  points       " << r["points"].dump() << "\n";
    if (r["faces"].get<long long>() > 0) s << "  faces        " << r["faces"].dump() << "\n";
    const auto& b = r["bbox"];
    s << "  bbox         [" << num(b["min"][0]) << ", " << num(b["min"][1]) << ", " << num(b["min"][2]) << "] .. ["
      << num(b["max"][0]) << ", " << num(b["max"][1]) << ", " << num(b["max"][2]) << "]\n";
    s << "  nearest      " << num(r["mean_spacing"]) << " (mean distance to the nearest point)\n";
    s << "  h            " << num(r["h"]) << " (mean distance to the 3 nearest: /laplacian/h, what the tools' defaults scale with)\n";
    if (r.contains("pieces")) {
      const json& pc = r["pieces"];
      s << "  pieces       " << pc["count"].dump() << " for a tool of radius " << num(pc["tool_radius"]) << " (points closer than "
        << num(pc["join"]) << " joined):";
      std::size_t shown = 0;
      for (const auto& e : pc["list"]) {
        if (++shown > 5) {
          s << " ...";
          break;
        }
        s << " " << e["points"].dump() << (e.contains("target_mass") ? " (target " + format_significant(e["target_mass"].get<double>(), 3) + ")" : "");
      }
      s << "\n";
    }
    s << "  normals      " << (r["normals"].get<bool>() ? "yes" : "no") << "\n";
    s << "  colors       " << (r["colors"].get<bool>() ? "yes" : "no");
    if (r.contains("color_channels")) s << " (" << r["color_channels"]["full_red"].dump() << " with full red)";
    s << "\n";
    for (const auto& [k, v] : r["fields"].items())
      s << "  field        " << k << " [" << num(v["min"]) << " .. " << num(v["max"]) << "], mean " << num(v["mean"]) << "\n";
  }
  if (r.contains("hdf5")) {
    for (const auto& o : r["hdf5"]["objects"]) {
      s << "  " << (o["kind"] == "group" ? "group   " : "dataset ") << " " << o["path"].get<std::string>();
      if (o["kind"] == "dataset") {
        s << " " << o["dtype"].get<std::string>() << " (";
        for (std::size_t i = 0; i < o["shape"].size(); ++i) s << (i ? "," : "") << o["shape"][i].dump();
        s << ")";
        if (o.contains("min")) s << " [" << num(o["min"]) << " .. " << num(o["max"]) << "]";
      }
      s << "\n";
    }
    for (const auto& [k, v] : r["hdf5"]["attrs"].items())
      s << "  attr         " << k << " = " << (v.is_string() ? v.get<std::string>() : limits::json_text(v)) << "\n";
  }
  for (const auto& h : r["history"]) s << "  history      " << h.get<std::string>() << "\n";
  if (r.contains("file_parameters") && !r["file_parameters"].is_null())
    s << "  parameters   " << limits::json_text(r["file_parameters"]) << "\n";
  return s.str();
}

}  // namespace tec::info
