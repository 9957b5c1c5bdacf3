#include "tec/eval/aggregate.hpp"

#include <algorithm>
#include <cmath>

#include "tec/core/error.hpp"

namespace tec::eval {

std::string Group::label() const {
  if (key.empty()) return "all";
  std::string s;
  for (const auto& [k, v] : key) s += (s.empty() ? "" : " ") + k + "=" + v;
  return s;
}

std::vector<Group> group_runs(const std::vector<Run>& runs, const std::vector<std::string>& keys) {
  if (runs.empty()) fail(Exit::usage, "", "no runs to evaluate");
  std::vector<Group> groups;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    std::map<std::string, std::string> key;
    for (const std::string& k : keys) key[k] = parameter(runs[i], k);
    auto it = std::find_if(groups.begin(), groups.end(), [&](const Group& g) { return g.key == key; });
    if (it == groups.end()) {
      groups.push_back({key, {}});
      it = groups.end() - 1;
    }
    if (!it->runs.empty() && runs[it->runs.front()].cloud_id != runs[i].cloud_id)
      fail(Exit::data, runs[i].path,
           "is on another cloud than " + runs[it->runs.front()].path + " but in the same group (" + it->label() +
               "): group by object, or evaluate them apart");
    it->runs.push_back(i);
  }
  return groups;
}

double quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return NAN;
  const double pos = q * double(sorted.size() - 1);
  const auto lo = std::size_t(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  const double frac = pos - double(lo);
  // Infinite values (a goal never reached) stay infinite instead of giving inf − inf = NaN,
  // and a position on a finite value is that value even beside an infinite one.
  if (frac == 0) return sorted[lo];
  if (std::isinf(sorted[hi])) return sorted[hi];
  if (std::isinf(sorted[lo])) return sorted[lo];
  return sorted[lo] + frac * (sorted[hi] - sorted[lo]);
}

Stats statistics(const std::vector<const Eigen::VectorXd*>& series) {
  Stats s;
  s.n = int(series.size());
  if (series.empty()) return s;
  Eigen::Index T = series.front()->size();
  for (const auto* v : series) T = std::min(T, v->size());
  for (Eigen::VectorXd* v : {&s.mean, &s.std, &s.median, &s.q1, &s.q3, &s.min, &s.max}) v->resize(T);
  std::vector<double> col(series.size());
  for (Eigen::Index t = 0; t < T; ++t) {
    double sum = 0;
    for (std::size_t r = 0; r < series.size(); ++r) sum += (col[r] = (*series[r])[t]);
    const double mean = sum / double(series.size());
    double ss = 0;
    for (double v : col) ss += (v - mean) * (v - mean);
    std::sort(col.begin(), col.end());
    s.mean[t] = mean;
    s.std[t] = series.size() > 1 ? std::sqrt(ss / double(series.size() - 1)) : 0.0;
    s.median[t] = quantile(col, 0.5);
    s.q1[t] = quantile(col, 0.25);
    s.q3[t] = quantile(col, 0.75);
    s.min[t] = col.front();
    s.max[t] = col.back();
  }
  return s;
}

}  // namespace tec::eval
