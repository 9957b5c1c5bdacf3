#pragma once
// tec-eval as a library function: tools/tec-eval.cpp declares the options into an
// EvalCommand and calls run_eval_command, which reads the runs, writes the tables and figures
// asked for (all or none: each to a temporary, renamed once nothing can fail) and fills the
// JSON summary from the values it used.
#include <string>
#include <vector>

#include "tec/eval/metrics.hpp"

namespace tec::commands {

class RunContext;

struct EvalCommand {
  std::vector<std::string> inputs;
  std::string metric = "epsilon_p", group_by, at, csv, table, plot, box, box_by, title;
  eval::MetricOptions mo;
  double goal = 0, epsilon_goal = 0;
  // --render
  std::string render, color_by = "p", view, up, cmap, render_steps;  // render_steps: FROM:TO (empty: all)
  std::string reach;  // tec-track reach's output on the run's cloud, for --color-by reach
  int run_index = 0;
  double splat = 1.2, path_width = 1, path_alpha = 1;
  bool no_scale_bar = false;
  // Figures: --size, --font-size, --dpi
  std::string fig_size;
  double font_pt = 8, dpi = 300;
  // --track LOG.h5 and its plots; what the arm achieved (--dose)
  std::string track, track_plot, track_axis_plot, track_distance_plot, dose = "force";
};

void run_eval_command(EvalCommand& cmd, RunContext& ctx);

}  // namespace tec::commands
