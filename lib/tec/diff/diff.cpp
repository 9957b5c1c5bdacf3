#include "tec/diff/diff.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "tec/core/error.hpp"
#include "tec/core/limits.hpp"
#include "tec/core/strings.hpp"
#include "tec/io/bytes.hpp"
#include "tec/io/cloud_io.hpp"
#include "tec/io/ply.hpp"

namespace tec::diff {
namespace {

using nlohmann::json;
using Diffs = std::vector<Difference>;

class Comparer {
 public:
  explicit Comparer(const Options& o) : opt_(o) {}

  bool ignored(const std::string& name) const {
    return std::find(opt_.ignore.begin(), opt_.ignore.end(), name) != opt_.ignore.end();
  }

  Tolerance tol_for(const std::string& where) const {
    Tolerance t = opt_.tol;
    std::size_t best = 0;
    for (const auto& [prefix, pt] : opt_.per_path)
      if (starts_with(where, prefix) && prefix.size() >= best) {
        best = prefix.size();
        t = pt;
      }
    return t;
  }

  static std::string index_text(std::size_t flat, const std::vector<std::uint64_t>& shape) {
    if (shape.size() <= 1) return "[" + std::to_string(flat) + "]";
    std::vector<std::uint64_t> idx(shape.size());
    for (std::size_t d = shape.size(); d-- > 0;) {
      idx[d] = flat % shape[d];
      flat /= shape[d];
    }
    std::string s = "[";
    for (std::size_t d = 0; d < idx.size(); ++d) s += (d ? "," : "") + std::to_string(idx[d]);
    return s + "]";
  }

  void values(const std::string& where, const std::vector<double>& a, const std::vector<double>& b,
              const std::vector<std::uint64_t>& shape) {
    if (a.size() != b.size()) {
      add(where, "has " + std::to_string(a.size()) + " values, expected " + std::to_string(b.size()));
      return;
    }
    const Tolerance t = tol_for(where);
    std::size_t bad = 0, worst = 0;
    double worst_excess = -1;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (a[i] == b[i] || (std::isnan(a[i]) && std::isnan(b[i]))) continue;  // equal infinities too
      const double d = std::abs(a[i] - b[i]), allowed = t.atol + t.rtol * std::abs(b[i]);
      // A tolerance relative to an infinity would accept anything: non-finite values must match.
      if (std::isfinite(a[i]) && std::isfinite(b[i]) && d <= allowed) continue;
      ++bad;
      const double excess = std::isnan(d) ? INFINITY : d - allowed;
      if (excess > worst_excess) {
        worst_excess = excess;
        worst = i;
      }
    }
    if (bad == 0) return;
    add(where, std::to_string(bad) + " of " + std::to_string(a.size()) + " values differ; worst at " +
                   index_text(worst, shape) + ": " + format_double(a[worst]) + " vs expected " + format_double(b[worst]) +
                   " (|diff| " + format_double(std::abs(a[worst] - b[worst])) + ", tolerance rtol " +
                   format_double(t.rtol) + " atol " + format_double(t.atol) + ")");
  }

  void json_values(const std::string& where, const json& a, const json& b) {
    if (a.is_number() && b.is_number()) {
      values(where, {a.get<double>()}, {b.get<double>()}, {});
      return;
    }
    if (a.is_object() && b.is_object()) {
      std::set<std::string> keys;
      for (const auto& [k, v] : a.items()) keys.insert(k);
      for (const auto& [k, v] : b.items()) keys.insert(k);
      for (const std::string& k : keys) {
        if (ignored(k)) continue;
        const std::string w = where + "/" + k;
        if (!a.contains(k)) add(w, "missing (expected " + limits::json_text(b[k]).substr(0, 80) + ")");
        else if (!b.contains(k)) add(w, "unexpected (not in the expected file)");
        else json_values(w, a[k], b[k]);
      }
      return;
    }
    if (a.is_array() && b.is_array()) {
      bool numeric = a.size() == b.size();
      for (const auto& x : a) numeric = numeric && x.is_number();
      for (const auto& x : b) numeric = numeric && x.is_number();
      if (numeric) {
        std::vector<double> va, vb;
        for (const auto& x : a) va.push_back(x.get<double>());
        for (const auto& x : b) vb.push_back(x.get<double>());
        values(where, va, vb, {va.size()});
        return;
      }
      if (a.size() != b.size()) {
        add(where, "has " + std::to_string(a.size()) + " items, expected " + std::to_string(b.size()));
        return;
      }
      for (std::size_t i = 0; i < a.size(); ++i) json_values(where + "/" + std::to_string(i), a[i], b[i]);
      return;
    }
    if (a != b) add(where, limits::json_text(a).substr(0, 80) + " vs expected " + limits::json_text(b).substr(0, 80));
  }

  void h5_attrs(const h5::File& a, const h5::File& b, const std::string& obj) {
    std::set<std::string> names;
    for (const auto& n : a.attr_names(obj)) names.insert(n);
    for (const auto& n : b.attr_names(obj)) names.insert(n);
    for (const std::string& n : names) {
      if (ignored(n)) continue;
      const std::string w = obj + "@" + n;
      if (!a.has_attr(obj, n)) add(w, "attribute missing");
      else if (!b.has_attr(obj, n)) add(w, "unexpected attribute");
      else json_values(w, a.attr(obj, n), b.attr(obj, n));
    }
  }

  void h5_group(const h5::File& a, const h5::File& b, const std::string& group, int depth = 0) {
    // Hard links can make a group its own descendant, or reach one group by many paths: each
    // pair of groups is compared once, and nesting is bounded (the walk recurses per level).
    if (!visited_.insert(a.object_id(group) + "|" + b.object_id(group)).second) return;
    if (depth > limits::kMaxNesting)
      fail(Exit::data, a.name(), "HDF5 groups nested deeper than " + std::to_string(limits::kMaxNesting) + " levels at " + group.substr(0, 200));
    h5_attrs(a, b, group);
    std::set<std::string> names;
    for (const auto& n : a.children(group)) names.insert(n);
    for (const auto& n : b.children(group)) names.insert(n);
    for (const std::string& n : names) {
      const std::string path = (group == "/" ? "" : group) + "/" + n;
      const h5::Kind ka = a.kind(path), kb = b.kind(path);
      if (ka == h5::Kind::none) { add(path, "missing"); continue; }
      if (kb == h5::Kind::none) { add(path, "unexpected (not in the expected file)"); continue; }
      if (ka != kb) { add(path, "is a group in one file and a dataset in the other"); continue; }
      if (ka == h5::Kind::group) { h5_group(a, b, path, depth + 1); continue; }
      const auto ia = a.info(path), ib = b.info(path);
      h5_attrs(a, b, path);
      if (ia.shape != ib.shape) {
        add(path, "shape " + json(ia.shape).dump() + ", expected " + json(ib.shape).dump());
        continue;
      }
      if (ia.dtype != ib.dtype) add(path, "dtype " + ia.dtype + ", expected " + ib.dtype);
      if (ia.dtype == "str" && ib.dtype == "str") {
        if (a.read_strings(path) != b.read_strings(path)) add(path, "string values differ");
        continue;
      }
      if (ia.dtype == "str" || ia.dtype == "?" || ib.dtype == "str" || ib.dtype == "?") continue;
      std::vector<std::uint64_t> sa, sb;
      const auto va = a.read_flat(path, sa), vb = b.read_flat(path, sb);
      values(path, va, vb, sa);
    }
  }

  void ply_docs(const ply::File& a, const ply::File& b) {
    std::set<std::string> names;
    for (const auto& e : a.elements) names.insert(e.name);
    for (const auto& e : b.elements) names.insert(e.name);
    for (const std::string& n : names) {
      const ply::Element *ea = a.find(n), *eb = b.find(n);
      if (!ea) { add(n, "element missing"); continue; }
      if (!eb) { add(n, "unexpected element"); continue; }
      if (ea->count != eb->count) {
        add(n, "count " + std::to_string(ea->count) + ", expected " + std::to_string(eb->count));
        continue;
      }
      std::set<std::string> props;
      for (const auto& p : ea->properties) props.insert(p.name);
      for (const auto& p : eb->properties) props.insert(p.name);
      for (const std::string& pn : props) {
        const std::string w = n + "." + pn;
        const ply::Property *pa = ea->find(pn), *pb = eb->find(pn);
        if (!pa) { add(w, "property missing"); continue; }
        if (!pb) { add(w, "unexpected property"); continue; }
        if (pa->type != pb->type || pa->is_list != pb->is_list)
          add(w, std::string("type ") + ply::type_name(pa->type) + ", expected " + ply::type_name(pb->type));
        if (pa->is_list && pa->offsets != pb->offsets) {
          add(w, "list lengths differ");
          continue;
        }
        values(w, pa->values, pb->values, {pa->values.size()});
      }
    }
    if (!ignored("comments") && a.comments != b.comments) add("comments", "PLY comments differ");
    if (!ignored("obj_info") && a.obj_info != b.obj_info) add("obj_info", "PLY obj_info lines differ");
  }

  void clouds(const Cloud& a, const Cloud& b) {
    auto mat = [&](const std::string& w, const auto& ma, const auto& mb) {
      if (ma.rows() != mb.rows() || ma.cols() != mb.cols()) {
        add(w, "shape (" + std::to_string(ma.rows()) + "," + std::to_string(ma.cols()) + "), expected (" +
                   std::to_string(mb.rows()) + "," + std::to_string(mb.cols()) + ")");
        return;
      }
      std::vector<double> va(std::size_t(ma.size())), vb(std::size_t(mb.size()));
      for (Eigen::Index i = 0; i < ma.rows(); ++i)
        for (Eigen::Index k = 0; k < ma.cols(); ++k) {
          va[std::size_t(i * ma.cols() + k)] = double(ma(i, k));
          vb[std::size_t(i * ma.cols() + k)] = double(mb(i, k));
        }
      values(w, va, vb, {std::uint64_t(ma.rows()), std::uint64_t(ma.cols())});
    };
    mat("points", a.points, b.points);
    mat("normals", a.normals, b.normals);
    mat("colors", a.colors, b.colors);
    mat("faces", a.faces, b.faces);
    std::set<std::string> names;
    for (const auto& f : a.fields) names.insert(f.name);
    for (const auto& f : b.fields) names.insert(f.name);
    for (const std::string& n : names) {
      const Field *fa = a.field(n), *fb = b.field(n);
      if (!fa) add("fields/" + n, "missing");
      else if (!fb) add("fields/" + n, "unexpected");
      else mat("fields/" + n, fa->values, fb->values);
    }
  }

  Diffs result() { return std::move(diffs_); }

 private:
  void add(const std::string& where, const std::string& what) { diffs_.push_back({where, what}); }
  const Options& opt_;
  Diffs diffs_;
  std::set<std::string> visited_;
};

}  // namespace

std::vector<Difference> compare_files(const std::string& actual, const std::string& expected, const Options& opt) {
  const std::string ba = io::read_all(actual), bb = io::read_all(expected);
  const std::string na = display_input(actual), nb = display_input(expected);
  const io::Format fa = io::detect_input_format(actual, ba.substr(0, 4096));
  const io::Format fb = io::detect_input_format(expected, bb.substr(0, 4096));
  // JSON by name or by content (a summary piped to a file of any name).
  auto looks_json = [](const std::string& path, const std::string& bytes) {
    const std::string_view t = trim(std::string_view(bytes).substr(0, 64));
    return ends_with(path, ".json") || (!t.empty() && (t[0] == '{' || t[0] == '['));
  };
  const bool ja = fa == io::Format::unknown && looks_json(actual, ba), jb = fb == io::Format::unknown && looks_json(expected, bb);
  Comparer c(opt);
  if (ja || jb) {
    // Depth-limited: the parser and json_values recurse once per nesting level.
    const json a = limits::parse_json(ba, na), b = limits::parse_json(bb, nb);
    c.json_values("", a, b);
    return c.result();
  }
  if (fa != fb)
    return {{"file", std::string("format ") + io::format_name(fa) + ", expected " + io::format_name(fb)}};
  if (fa == io::Format::hdf5) {
    const h5::File a = h5::File::from_image(ba, na, false), b = h5::File::from_image(bb, nb, false);
    c.h5_group(a, b, "/");
  } else if (fa == io::Format::ply) {
    c.ply_docs(ply::parse(ba, na), ply::parse(bb, nb));
  } else {
    c.clouds(io::parse_cloud(ba, actual, fa), io::parse_cloud(bb, expected, fb));
  }
  return c.result();
}

}  // namespace tec::diff
