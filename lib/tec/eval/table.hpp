#pragma once
// One row per group of runs: the final metric and the run scalars (time to a goal, path
// length, time on target, …) as median and quartiles — the comparison tables of a study.
#include <map>
#include <string>
#include <vector>

#include "tec/eval/aggregate.hpp"
#include "tec/eval/metrics.hpp"

namespace tec::eval {

struct Quartiles {
  double median = 0, q1 = 0, q3 = 0, mean = 0;
  int n = 0;
};
// Of values where +∞ stands for "never happened" (a goal not reached): quantiles through an
// infinite value are infinite, not NaN, and the mean counts only the finite values.
Quartiles quartiles(std::vector<double> values);

struct GroupRow {
  std::map<std::string, std::string> key;
  int n = 0;
  Quartiles final_metric;
  std::map<std::string, Quartiles> scalars;  // per run scalar; time_to_goal_s with +∞ for unreached
  int goal_reached = 0;                      // runs that reached the goal (when one was asked)
};

// The rows of groups, in the groups' order. A time_to_goal_s of −1 (never reached) counts
// as +∞, so a median that needs an unreached run is +∞.
std::vector<GroupRow> group_rows(const std::vector<Group>& groups, const std::vector<Metrics>& metrics,
                                 const std::string& metric);

// As a Markdown table (format "md": median [q1, q3], times in steps of dt) or a CSV/TSV with
// one column per statistic ("csv", "tsv"). Columns: the group keys, n, the final metric, then
// the time to goal.goal on goal.goal_metric (when goal.goal > 0), path length, time on target,
// mean speed.
std::string format_table(const std::vector<GroupRow>& rows, const std::vector<std::string>& keys,
                         const std::string& metric, const MetricOptions& goal, const std::string& format);

}  // namespace tec::eval
