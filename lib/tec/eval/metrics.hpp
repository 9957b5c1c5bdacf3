#pragma once
// The metrics of one coverage run, recomputed from its trajectory alone (the footprints the
// loop laid, replayed), per step.
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tec/eval/run.hpp"

namespace tec::eval {

struct MetricOptions {
  double judge_radius = 0;  // the neutral judge's disk; 0: the run's agent radius
  double sobolev_s = 1.5;   // exponent of the spectral metric ((d + 1)/2 for a surface)
  double goal = 0;                      // time for goal_metric to reach this (fall to it, or rise: rises()), 0: not asked
  std::string goal_metric = "epsilon";  // one of series_names()
  bool spectral = false;    // needs the eigenbasis
};

// Per-step series, each of length steps.
struct Series {
  std::map<std::string, Eigen::VectorXd> values;
};

struct Metrics {
  Series series;
  // epsilon     ε_t = ‖max(p − c_t, 0)‖₂ / Σp (eq. 57), as tec-cover reports it
  // epsilon_p   ‖max(p − c_t, 0)‖₂ / ‖p‖₂: starts at 1 (the published code's residual)
  // untouched   share of the target mass no footprint has touched yet
  // judge       the coverage issue's neutral judge: coverage as step counts within a disk
  // covered     fraction of the target's points touched
  // spectral    Σ_k (1 + λ_k)^(−s) (c_k − p_k)², c_k, p_k the M-projections on φ_k
  // dirt        total remaining dirt (runs with the dirt model)
  std::map<std::string, double> scalars;  // path_length_m, time_on_target_s, peak/mean speed, time_to_goal_s (−1: never), …
  double max_stored_difference = 0;       // |recomputed ε − stored ε|, the replay's check
};

Metrics evaluate(const Run& r, const MetricOptions& o);

// The names evaluate() produces as series, in a fixed order.
const std::vector<std::string>& series_names();

// Whether a series grows as coverage proceeds (covered), so that its goal is reached at ≥ the
// value instead of ≤.
bool rises(const std::string& series);

}  // namespace tec::eval
