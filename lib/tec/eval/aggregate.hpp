#pragma once
// Runs grouped by their parameters (read from the files), and per-step statistics over each
// group: the tables behind the paper's Figs. 7–9.
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tec/eval/run.hpp"

namespace tec::eval {

struct Group {
  std::map<std::string, std::string> key;  // parameter → value
  std::vector<std::size_t> runs;           // indices into the run list
  std::string label() const;               // "alpha=10 n_M=200" ("all" for no keys)
};

// Groups in order of first appearance. A group whose runs are on different clouds fails
// (Exit::data, naming two of the files) unless "object" is among the keys.
std::vector<Group> group_runs(const std::vector<Run>& runs, const std::vector<std::string>& keys);

struct Stats {
  int n = 0;
  Eigen::VectorXd mean, std, median, q1, q3, min, max;  // per step, over the group's runs
};
// Over series of possibly different lengths: the common (shortest) length. Sample standard
// deviation (n − 1; 0 for one run); quartiles by linear interpolation (as numpy's default).
Stats statistics(const std::vector<const Eigen::VectorXd*>& series);

// Quantile q of sorted values by linear interpolation; +∞ values (never reached) stay +∞.
double quantile(const std::vector<double>& sorted, double q);

}  // namespace tec::eval
