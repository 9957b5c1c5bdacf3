// XYZ / CSV point text: "x y z [nx ny nz] [r g b]" columns, or any columns named in a header.
#include <algorithm>
#include <cmath>

#include "tec/core/error.hpp"
#include "tec/core/strings.hpp"
#include "tec/io/cloud_io.hpp"

namespace tec::io {
namespace {

constexpr std::string_view kHistory = "# tec-history: ";
constexpr std::string_view kParameters = "# tec-parameters: ";

bool is_comment(std::string_view line) { return line.empty() || line[0] == '#' || starts_with(line, "//"); }

std::string canonical(std::string n) {
  n = to_lower(n);
  if (n == "r") return "red";
  if (n == "g") return "green";
  if (n == "b") return "blue";
  if (n == "normal_x") return "nx";
  if (n == "normal_y") return "ny";
  if (n == "normal_z") return "nz";
  return n;
}

// Without a header the column count decides; 6 columns are normals unless they look like
// 0–255 integers, which is how colour-only exports write them.
std::vector<std::string> default_columns(std::size_t n, const std::vector<std::vector<double>>& sample) {
  std::vector<std::string> c = {"x", "y", "z"};
  if (n == 6) {
    bool colour = true;
    for (const auto& row : sample)
      for (std::size_t k = 3; k < 6; ++k)
        if (!(row[k] >= 0 && row[k] <= 255 && row[k] == std::floor(row[k]))) colour = false;
    bool unit = true;
    for (const auto& row : sample)
      if (std::abs(std::hypot(row[3], row[4], row[5]) - 1.0) > 1e-3) unit = false;
    if (colour && !unit) c.insert(c.end(), {"red", "green", "blue"});
    else c.insert(c.end(), {"nx", "ny", "nz"});
  } else if (n >= 9) {
    c.insert(c.end(), {"nx", "ny", "nz", "red", "green", "blue"});
  } else if (n == 4) {
    c.push_back("value");
  }
  for (std::size_t k = c.size(); k < n; ++k) c.push_back("column" + std::to_string(k));
  c.resize(n);
  return c;
}

// CSV cells are split exactly on the file's delimiter (an empty cell is an error, not a
// shifted column); XYZ splits on any run of blanks or commas.
std::vector<std::string_view> split_cells(std::string_view line, char csv_delim) {
  if (!csv_delim) return split_tokens(line, " \t,;\r");
  std::vector<std::string_view> out;
  std::size_t i = 0;
  for (;;) {
    const std::size_t j = line.find(csv_delim, i);
    out.push_back(trim(line.substr(i, j == std::string_view::npos ? std::string_view::npos : j - i)));
    if (j == std::string_view::npos) break;
    i = j + 1;
  }
  return out;
}

char csv_delimiter(const std::string& bytes) {
  const std::string_view head = std::string_view(bytes).substr(0, 65536);
  for (auto line : split_tokens(head, "\n")) {
    line = trim(line);
    if (is_comment(line)) continue;
    for (char c : {',', ';', '\t'})
      if (line.find(c) != std::string_view::npos) return c;
    return 0;
  }
  return ',';
}

}  // namespace

// Long because it is one pass over the lines: the comment lines that carry tec's history and
// parameters, the header, the delimiter, each row's count and numbers checked as it is read,
// with the line number every error names; split, each part would need the whole cursor.
Cloud parse_text_cloud(const std::string& bytes, const std::string& name, Format f, bool require_finite) {
  if (bytes.empty()) fail(Exit::data, name, "empty file");
  const char csv = f == Format::csv ? csv_delimiter(bytes) : 0;
  const std::string_view delims = " \t,;\r";
  std::vector<std::string> header;
  std::vector<std::string> history;
  std::string parameters;
  std::vector<std::vector<double>> rows;
  std::size_t line_no = 0, pos = 0;
  while (pos < bytes.size()) {
    std::size_t eol = bytes.find('\n', pos);
    if (eol == std::string::npos) eol = bytes.size();
    const std::string_view line = trim(std::string_view(bytes).substr(pos, eol - pos));
    pos = eol + 1;
    ++line_no;
    if (is_comment(line)) {
      if (starts_with(line, kHistory)) {
        history.emplace_back(line.substr(kHistory.size()));
        continue;
      }
      if (starts_with(line, kParameters)) {
        parameters = std::string(line.substr(kParameters.size()));
        continue;
      }
      // "# x y z …" before the data names the columns (our XYZ writer emits it).
      if (header.empty() && rows.empty() && starts_with(line, "#")) {
        std::vector<std::string> names;
        for (auto t : split_tokens(line.substr(1), delims)) names.push_back(canonical(std::string(t)));
        const auto has = [&](const char* n) { return std::find(names.begin(), names.end(), n) != names.end(); };
        if (has("x") && has("y") && has("z")) header = names;
      }
      continue;
    }
    const auto tok = split_cells(line, csv);
    if (tok.empty()) continue;
    std::vector<double> row;
    row.reserve(tok.size());
    bool numeric = true;
    for (auto t : tok) {
      if (t.empty())
        fail(Exit::data, name, "line " + std::to_string(line_no) + ": empty cell in '" + std::string(line.substr(0, 60)) + "'");
      auto v = parse_double(t);
      if (!v) {
        numeric = false;
        break;
      }
      row.push_back(*v);
    }
    if (!numeric) {
      if (rows.empty() && header.empty()) {
        for (auto t : tok) header.push_back(canonical(std::string(t)));
        continue;
      }
      fail(Exit::data, name, "line " + std::to_string(line_no) + ": not a number in '" + std::string(line.substr(0, 60)) + "'");
    }
    const std::size_t want = header.empty() ? (rows.empty() ? row.size() : rows[0].size()) : header.size();
    if (row.size() != want)
      fail(Exit::data, name, "line " + std::to_string(line_no) + ": " + std::to_string(row.size()) + " columns, expected " + std::to_string(want));
    if (want < 3) fail(Exit::data, name, "line " + std::to_string(line_no) + ": fewer than 3 columns (x y z)");
    rows.push_back(std::move(row));
  }
  if (rows.empty()) fail(Exit::data, name, "no points");
  if (header.empty()) {
    const std::vector<std::vector<double>> sample(rows.begin(), rows.begin() + std::min<std::size_t>(rows.size(), 1000));
    header = default_columns(rows[0].size(), sample);
  }
  auto col = [&](const std::string& n) -> int {
    for (std::size_t k = 0; k < header.size(); ++k)
      if (header[k] == n) return int(k);
    return -1;
  };
  const int ix = col("x"), iy = col("y"), iz = col("z");
  if (ix < 0 || iy < 0 || iz < 0) fail(Exit::data, name, "header names no x, y and z columns");
  const auto n = Eigen::Index(rows.size());
  Cloud c;
  c.points.resize(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) c.points.row(i) << rows[i][ix], rows[i][iy], rows[i][iz];
  const int inx = col("nx"), iny = col("ny"), inz = col("nz");
  if (inx >= 0 && iny >= 0 && inz >= 0) {
    c.normals.resize(n, 3);
    for (Eigen::Index i = 0; i < n; ++i) c.normals.row(i) << rows[i][inx], rows[i][iny], rows[i][inz];
  }
  const int ir = col("red"), ig = col("green"), ib = col("blue");
  if (ir >= 0 && ig >= 0 && ib >= 0) {
    c.colors.resize(n, 3);
    for (Eigen::Index i = 0; i < n; ++i)
      for (int k = 0; k < 3; ++k) {
        const double v = rows[i][k == 0 ? ir : k == 1 ? ig : ib];
        if (!(v >= 0 && v <= 255))
          fail(Exit::data, name, "point " + std::to_string(i) + ": colour " + format_double(v) + " outside 0..255");
        c.colors(i, k) = std::uint8_t(std::lround(v));
      }
  }
  for (std::size_t k = 0; k < header.size(); ++k) {
    const std::string& h = header[k];
    if (h == "x" || h == "y" || h == "z" || h == "nx" || h == "ny" || h == "nz") continue;
    if (c.has_colors() && (h == "red" || h == "green" || h == "blue")) continue;
    Eigen::VectorXd v(n);
    for (Eigen::Index i = 0; i < n; ++i) v[i] = rows[i][k];
    c.set_field(starts_with(h, "scalar_") ? h.substr(7) : h, std::move(v));
  }
  c.history = std::move(history);
  c.parameters = std::move(parameters);
  validate(c, name, require_finite);
  return c;
}

std::string format_text_cloud(const Cloud& c, Format f) {
  const char sep = f == Format::csv ? ',' : ' ';
  std::vector<std::string> names = {"x", "y", "z"};
  if (c.has_normals()) names.insert(names.end(), {"nx", "ny", "nz"});
  if (c.has_colors()) names.insert(names.end(), {"red", "green", "blue"});
  for (const Field& fl : c.fields) names.push_back(fl.name);
  std::string out;
  if (f == Format::xyz) {  // provenance as comments; plain CSV stays plain for spreadsheets
    for (const auto& h : c.history) out += std::string(kHistory) + h + "\n";
    if (!c.parameters.empty()) out += std::string(kParameters) + c.parameters + "\n";
  }
  // CSV always names its columns; XYZ only when the columns are not the default layout.
  const bool plain_xyz = c.fields.empty() && !(c.has_normals() != c.has_colors() && c.has_colors());
  if (f == Format::csv || !plain_xyz) {
    if (f != Format::csv) out += "# ";
    for (std::size_t k = 0; k < names.size(); ++k) out += (k ? std::string(1, sep) : "") + names[k];
    out += '\n';
  }
  for (Eigen::Index i = 0; i < c.size(); ++i) {
    std::string line;
    auto put = [&](const std::string& s) {
      if (!line.empty()) line += sep;
      line += s;
    };
    for (int k = 0; k < 3; ++k) put(format_double(c.points(i, k)));
    if (c.has_normals())
      for (int k = 0; k < 3; ++k) put(format_double(c.normals(i, k)));
    if (c.has_colors())
      for (int k = 0; k < 3; ++k) put(std::to_string(int(c.colors(i, k))));
    for (const Field& fl : c.fields) put(format_double(fl.values[i]));
    out += line + '\n';
  }
  return out;
}

}  // namespace tec::io
