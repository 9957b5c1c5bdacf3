#include "tec/eval/collect.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "tec/core/error.hpp"
#include "tec/core/limits.hpp"
#include "tec/core/strings.hpp"
#include "tec/io/bytes.hpp"

namespace tec::eval {

namespace fs = std::filesystem;

namespace {

void flatten_into(const nlohmann::json& j, const std::string& prefix, std::map<std::string, nlohmann::json>& out) {
  if (j.is_object() && !(j.empty() && !prefix.empty())) {
    for (const auto& [k, v] : j.items()) flatten_into(v, prefix.empty() ? k : prefix + "." + k, out);
    return;
  }
  out[prefix] = j;
}

std::string scalar_text(const nlohmann::json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) return format_double(v.get<double>());
  if (v.is_null()) return "";
  if (v.is_array()) {
    std::string s;
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + scalar_text(v[i]);
    return s;
  }
  return limits::json_text(v);
}

Record read_one(const std::string& path) {
  const std::string text = io::read_text(path, "a JSON summary");
  Record r;
  r.file = path;
  // Depth-limited: nlohmann's parser, flatten and dump recurse once per nesting level.
  r.summary = limits::parse_json(text, path);
  if (!r.summary.is_object()) fail(Exit::data, path, "not a JSON object (a tool's --summary)");
  r.flat = flatten(r.summary);
  return r;
}

// Labels in natural order: digit runs compare as numbers ("k=25" before "k=100").
bool natural_less(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) && std::isdigit(static_cast<unsigned char>(b[j]))) {
      std::size_t i2 = i, j2 = j;
      while (i2 < a.size() && std::isdigit(static_cast<unsigned char>(a[i2]))) ++i2;
      while (j2 < b.size() && std::isdigit(static_cast<unsigned char>(b[j2]))) ++j2;
      // Compared as digit strings: a run of hundreds of digits is beyond a double (std::stod throws).
      std::size_t ia = i, jb = j;
      while (ia + 1 < i2 && a[ia] == '0') ++ia;
      while (jb + 1 < j2 && b[jb] == '0') ++jb;
      if (i2 - ia != j2 - jb) return i2 - ia < j2 - jb;
      const int c = a.compare(ia, i2 - ia, b, jb, j2 - jb);
      if (c != 0) return c < 0;
      i = i2, j = j2;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i, ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

std::map<std::string, nlohmann::json> flatten(const nlohmann::json& j) {
  std::map<std::string, nlohmann::json> out;
  flatten_into(j, "", out);
  return out;
}

std::vector<Record> read_summaries(const std::vector<std::string>& paths) {
  std::vector<std::string> files;
  for (const std::string& p : paths) {
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      std::vector<std::string> found;
      for (fs::recursive_directory_iterator it(p, ec), end; it != end && !ec; it.increment(ec))
        if (it->is_regular_file() && it->path().extension() == ".json") found.push_back(it->path().string());
      if (ec) fail(Exit::io, p, "cannot list the folder: " + ec.message());
      std::sort(found.begin(), found.end());
      files.insert(files.end(), found.begin(), found.end());
    } else if (fs::exists(p, ec)) {
      files.push_back(p);
    } else {
      fail(Exit::no_input, p, "no such file or folder");
    }
  }
  std::vector<Record> out;
  out.reserve(files.size());
  for (const std::string& f : files) out.push_back(read_one(f));
  return out;
}

std::string text_of(const Record& r, const std::string& key) {
  if (key == "file") return r.file;
  if (key == "dir") return fs::path(r.file).parent_path().filename().string();
  const auto it = r.flat.find(key);
  return it == r.flat.end() ? std::string() : scalar_text(it->second);
}

Where parse_where(const std::string& spec) {
  Where w;
  for (auto alt : split_tokens(spec, "|")) {
    const std::string a(alt);
    Where::Term t;
    const auto eq = a.find('=');
    t.key = a.substr(0, eq);
    if (eq == std::string::npos) t.any = true;
    else t.value = a.substr(eq + 1);
    if (t.key.empty()) break;
    w.alternatives.push_back(t);
  }
  const bool empty_alternative = spec.empty() || spec.front() == '|' || spec.back() == '|' || spec.find("||") != std::string::npos;
  if (empty_alternative || w.alternatives.size() != split_tokens(spec, "|").size())
    fail(Exit::usage, "", "--where expects KEY=VALUE or KEY, alternatives joined by '|', got '" + spec + "'");
  return w;
}

namespace {
bool holds(const Record& r, const Where::Term& t) {
  const bool present = t.key == "file" || t.key == "dir" || r.flat.count(t.key);
  return t.any ? present : present && text_of(r, t.key) == t.value;
}
}  // namespace

std::vector<Record> select(std::vector<Record> records, const std::vector<Where>& where) {
  records.erase(std::remove_if(records.begin(), records.end(),
                               [&](const Record& r) {
                                 for (const Where& w : where)
                                   if (std::none_of(w.alternatives.begin(), w.alternatives.end(), [&](const Where::Term& t) { return holds(r, t); }))
                                     return true;
                                 return false;
                               }),
                records.end());
  return records;
}

nlohmann::json results_index(const std::vector<Record>& records) {
  nlohmann::json runs = nlohmann::json::array(), tools = nlohmann::json::object();
  for (const Record& r : records) {
    // A summary is untrusted: "tool" may be anything (value() would throw on a number).
    const auto t = r.summary.find("tool");
    const std::string tool = t != r.summary.end() && t->is_string() ? t->get<std::string>() : std::string();
    tools[tool.empty() ? "(none)" : tool] = tools.value(tool.empty() ? "(none)" : tool, 0) + 1;
    runs.push_back({{"file", r.file}, {"tool", tool}, {"output", r.summary.value("output", nlohmann::json())}, {"summary", r.summary}});
  }
  return {{"count", records.size()}, {"tools", tools}, {"runs", runs}};
}

std::string table(const std::vector<Record>& records, const std::vector<std::string>& columns, char sep) {
  const auto field = [&](const std::string& s) {
    if (s.find_first_of(std::string(1, sep) + "\"\n\r") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  };
  std::string out;
  for (std::size_t c = 0; c < columns.size(); ++c) out += (c ? std::string(1, sep) : "") + field(columns[c]);
  out += "\n";
  for (const Record& r : records) {
    for (std::size_t c = 0; c < columns.size(); ++c) out += (c ? std::string(1, sep) : "") + field(text_of(r, columns[c]));
    out += "\n";
  }
  return out;
}

std::vector<XYSeries> xy_series(const std::vector<Record>& records, const std::string& x_key,
                                const std::vector<std::string>& y_specs, const std::vector<std::string>& series_keys,
                                bool first_y) {
  std::vector<std::string> y_keys, y_labels;
  for (const std::string& spec : y_specs) {
    const auto eq = spec.find('=');
    y_keys.push_back(spec.substr(0, eq));
    y_labels.push_back(eq == std::string::npos ? spec : spec.substr(eq + 1));
  }
  const auto numeric = [](const Record& r, const std::string& k) {
    const auto it = r.flat.find(k);
    return it != r.flat.end() && it->second.is_number();
  };
  std::vector<XYSeries> out;
  for (std::size_t yi_index = 0; yi_index < y_keys.size(); ++yi_index) {
    const std::string& yk = y_keys[yi_index];
    // label -> x -> y values, labels in the order first seen
    std::vector<std::string> order;
    std::map<std::string, std::map<double, std::vector<double>>> points;
    for (const Record& r : records) {
      const auto xi = r.flat.find(x_key), yi = r.flat.find(yk);
      if (xi == r.flat.end() || yi == r.flat.end() || !xi->second.is_number() || !yi->second.is_number()) continue;
      if (first_y && std::any_of(y_keys.begin(), y_keys.begin() + std::ptrdiff_t(yi_index), [&](const std::string& k) { return numeric(r, k); }))
        continue;
      // "y-label name=value …": the y label only when there are several, the series keys by
      // their last component.
      std::string label = y_keys.size() > 1 || series_keys.empty() ? y_labels[yi_index] : "";
      for (const std::string& sk : series_keys) {
        const std::string v = text_of(r, sk);
        if (!v.empty()) label += (label.empty() ? "" : " ") + sk.substr(sk.rfind('.') + 1) + "=" + v;
      }
      if (!points.count(label)) order.push_back(label);
      points[label][xi->second.get<double>()].push_back(yi->second.get<double>());
    }
    std::stable_sort(order.begin(), order.end(), natural_less);
    for (const std::string& label : order) {
      XYSeries s;
      s.label = label;
      for (const auto& [x, ys] : points[label]) {
        s.x.push_back(x);
        s.y.push_back(median(ys));
        s.samples.push_back(int(ys.size()));
      }
      out.push_back(std::move(s));
    }
  }
  return out;
}

}  // namespace tec::eval
