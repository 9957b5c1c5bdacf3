#include "tec/target/target_h5.hpp"

#include <cmath>
#include <sstream>

#include "tec/core/error.hpp"
#include "tec/io/bytes.hpp"

namespace tec::target {

void write_target(h5::File& f, const Eigen::VectorXd& p, const Eigen::VectorXd& raw, const std::string& sources) {
  f.write_vector("/target/p", p);
  f.write_vector("/target/raw", raw);
  f.set_attr("/target", "sources", sources);
  f.set_attr("/target", "mass", raw.sum());
  f.set_attr("/target", "normalization", std::string("sum of p over points = 1 (not mass weighted)"));
}

Stored read_target(const h5::File& f, const std::string& hint) {
  Stored s;
  s.p = f.read_vector("/target/p", hint);
  s.raw = f.has("/target/raw") ? f.read_vector("/target/raw") : s.p;
  if (s.raw.size() != s.p.size()) fail(Exit::data, f.name(), "/target/raw and /target/p differ in length");
  return s;
}

namespace {

// Comma-separated when the line has a comma (fields trimmed), else whitespace-separated.
std::vector<std::string> fields_of(const std::string& line) {
  std::vector<std::string> out;
  const bool csv = line.find(',') != std::string::npos;
  std::string cur;
  auto flush = [&](bool keep_empty) {
    const auto b = cur.find_first_not_of(" \t\r"), e = cur.find_last_not_of(" \t\r");
    cur = b == std::string::npos ? std::string() : cur.substr(b, e - b + 1);
    if (keep_empty || !cur.empty()) out.push_back(cur);
    cur.clear();
  };
  for (char ch : line) {
    if (csv ? ch == ',' : (ch == ' ' || ch == '\t' || ch == '\r')) flush(csv);
    else cur += ch;
  }
  flush(csv && !out.empty());
  return out;
}

bool number(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

}  // namespace

Eigen::VectorXd read_text_column(const std::string& path, const std::string& column) {
  std::istringstream in(io::read_text(path, "a CSV file"));
  std::string line;
  std::vector<double> values;
  long col = -1;
  double tmp = 0;
  if (number(column, tmp) && tmp >= 1 && tmp == std::floor(tmp)) col = long(tmp) - 1;
  std::size_t line_no = 0;
  bool first = true;
  while (std::getline(in, line)) {
    ++line_no;
    const std::size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    const std::vector<std::string> f = fields_of(line);
    if (f.empty()) continue;
    if (first) {
      first = false;
      if (!number(f[0], tmp) || (col < 0 && !number(f.back(), tmp))) {  // a header
        if (col < 0) {
          for (std::size_t i = 0; i < f.size(); ++i)
            if (f[i] == column) col = long(i);
          if (col < 0) fail(Exit::data, path, "has no column named '" + column + "'");
        }
        continue;
      }
      if (col < 0) fail(Exit::data, path, "has no header line, so column '" + column + "' must be a number (1 = first)");
    }
    if (std::size_t(col) >= f.size())
      fail(Exit::data, path, "line " + std::to_string(line_no) + " has " + std::to_string(f.size()) + " columns, fewer than " +
                                 std::to_string(col + 1));
    if (!number(f[std::size_t(col)], tmp))
      fail(Exit::data, path, "line " + std::to_string(line_no) + ": '" + f[std::size_t(col)] + "' is not a number");
    values.push_back(tmp);
  }
  if (values.empty()) fail(Exit::data, path, "has no values");
  return Eigen::Map<const Eigen::VectorXd>(values.data(), Eigen::Index(values.size()));
}

}  // namespace tec::target
