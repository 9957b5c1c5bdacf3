#include "tec/eval/table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "tec/core/error.hpp"
#include "tec/core/strings.hpp"

namespace tec::eval {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The scalars a table shows, in its column order: name, heading, scale to the unit shown.
struct Column {
  const char* scalar;
  const char* heading;
  double scale;
};
const std::vector<Column>& scalar_columns() {
  static const std::vector<Column> c = {{"path_length_m", "path length (m)", 1.0},
                                        {"on_target_share", "time on target (%)", 100.0},
                                        {"mean_speed_m_s", "mean speed (mm/s)", 1000.0},
                                        {"edge_stop_share", "held at an edge (%)", 100.0}};
  return c;
}

std::string short_number(double v) {
  if (std::isinf(v)) return "never";
  return format_significant(v, 3);
}

std::string median_iqr(const Quartiles& q, double scale) {
  if (q.n == 1) return short_number(q.median * scale);
  return short_number(q.median * scale) + " [" + short_number(q.q1 * scale) + ", " + short_number(q.q3 * scale) + "]";
}

// A CSV/TSV field, quoted when it holds the separator (a start's "x,y,z"), a quote or a line
// break (RFC 4180; TSV the same way).
std::string field(const std::string& v, char sep) {
  if (v.find_first_of(std::string(1, sep) + "\"\r\n") == std::string::npos) return v;
  std::string q = "\"";
  for (char ch : v) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

// A Markdown table cell: '|' escaped, line breaks as spaces.
std::string cell(const std::string& v) {
  std::string out;
  for (char ch : v) out += ch == '|' ? std::string("\\|") : (ch == '\n' || ch == '\r') ? std::string(" ") : std::string(1, ch);
  return out;
}

std::string csv_number(double v) { return std::isinf(v) ? std::string("inf") : format_double(v); }

}  // namespace

Quartiles quartiles(std::vector<double> values) {
  Quartiles q;
  q.n = int(values.size());
  if (values.empty()) return q;
  std::sort(values.begin(), values.end());
  q.median = quantile(values, 0.5);
  q.q1 = quantile(values, 0.25);
  q.q3 = quantile(values, 0.75);
  double sum = 0;
  int finite = 0;
  for (double v : values)
    if (std::isfinite(v)) sum += v, ++finite;
  q.mean = finite > 0 ? sum / finite : kInf;
  return q;
}

std::vector<GroupRow> group_rows(const std::vector<Group>& groups, const std::vector<Metrics>& metrics,
                                 const std::string& metric) {
  std::vector<GroupRow> rows;
  for (const Group& g : groups) {
    GroupRow row;
    row.key = g.key;
    row.n = int(g.runs.size());
    std::vector<double> finals;
    std::map<std::string, std::vector<double>> values;
    for (std::size_t i : g.runs) {
      const Eigen::VectorXd& s = metrics[i].series.values.at(metric);
      finals.push_back(s[s.size() - 1]);
      for (const auto& [name, v] : metrics[i].scalars) {
        const bool unreached = name == "time_to_goal_s" && v < 0;
        values[name].push_back(unreached ? kInf : v);
        if (name == "time_to_goal_s" && !unreached) ++row.goal_reached;
      }
    }
    row.final_metric = quartiles(finals);
    for (auto& [name, v] : values) row.scalars[name] = quartiles(std::move(v));
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string format_table(const std::vector<GroupRow>& rows, const std::vector<std::string>& keys,
                         const std::string& metric, const MetricOptions& goal, const std::string& format) {
  if (format != "md" && format != "csv" && format != "tsv")
    fail(Exit::usage, "", "table format must be md, csv or tsv, not '" + format + "'");
  const bool with_goal = goal.goal > 0;
  std::ostringstream o;
  if (format == "md") {
    std::string head = "|", rule = "|";
    for (const std::string& k : keys) head += " " + cell(k) + " |", rule += "---|";
    head += " runs | " + metric + " final |";
    rule += "---:|---:|";
    if (with_goal)
      head += " time to " + goal.goal_metric + (rises(goal.goal_metric) ? " ≥ " : " ≤ ") + short_number(goal.goal) + " (s) | reached |",
          rule += "---:|---:|";
    for (const Column& c : scalar_columns()) head += std::string(" ") + c.heading + " |", rule += "---:|";
    o << head << "\n" << rule << "\n";
    for (const GroupRow& r : rows) {
      o << "|";
      for (const std::string& k : keys) o << " " << cell(r.key.at(k)) << " |";
      o << " " << r.n << " | " << median_iqr(r.final_metric, 1.0) << " |";
      if (with_goal)
        o << " " << median_iqr(r.scalars.at("time_to_goal_s"), 1.0) << " | " << r.goal_reached << "/" << r.n << " |";
      for (const Column& c : scalar_columns()) {
        const auto it = r.scalars.find(c.scalar);
        o << " " << (it != r.scalars.end() && it->second.n == r.n ? median_iqr(it->second, c.scale) : std::string("n/a")) << " |";
      }
      o << "\n";
    }
    return o.str();
  }
  const char sep = format == "csv" ? ',' : '\t';
  std::vector<std::string> head(keys);
  head.push_back("n");
  std::vector<std::string> stats = {metric + "_final"};
  if (with_goal) stats.push_back("time_to_goal_s");
  for (const Column& c : scalar_columns()) stats.push_back(c.scalar);
  for (const std::string& s : stats)
    for (const char* q : {"_median", "_q1", "_q3"}) head.push_back(s + q);
  if (with_goal) head.push_back("goal_reached");
  for (std::size_t i = 0; i < head.size(); ++i) o << (i ? std::string(1, sep) : "") << field(head[i], sep);
  o << "\n";
  for (const GroupRow& r : rows) {
    for (const std::string& k : keys) o << field(r.key.at(k), sep) << sep;
    o << r.n;
    for (const std::string& s : stats) {
      const auto it = r.scalars.find(s);
      if (s != metric + "_final" && (it == r.scalars.end() || it->second.n != r.n)) {  // not in every run of the group
        o << sep << sep << sep;
        continue;
      }
      const Quartiles& q = s == metric + "_final" ? r.final_metric : it->second;
      o << sep << csv_number(q.median) << sep << csv_number(q.q1) << sep << csv_number(q.q3);
    }
    if (with_goal) o << sep << r.goal_reached;
    o << "\n";
  }
  return o.str();
}

}  // namespace tec::eval
