// tec-eval: metrics of coverage runs, tables over groups of runs, and the figures of a paper.
// The options are declared here; what they do is tec::commands::run_eval_command
// (lib/tec/commands/eval).
#include "tec/cli/tool.hpp"
#include "tec/commands/eval.hpp"

int main(int argc, char** argv) {
  tec::cli::Tool tool("tec-eval", "Metrics, tables and figures of coverage runs (tec-cover outputs)");
  tec::commands::EvalCommand c;
  auto& app = tool.app();
  app.add_option("runs", c.inputs, "tec-cover outputs (HDF5)")->required()->type_name("RUN.h5 ...");
  app.add_option("--metric", c.metric,
                 "epsilon (eq. 57) | epsilon_p (by ||p||: starts at 1) | untouched | judge | covered | spectral | dirt")
      ->capture_default_str();
  app.add_option("--group-by", c.group_by, "Parameters to group runs by, read from the files: n_M,alpha,r_a,object,start,heat,...")
      ->type_name("KEY,...");
  app.add_option("--at", c.at, "Also report the statistics at these steps")->type_name("STEP,...");
  app.add_option("--csv", c.csv, "Per-step statistics of the metric per group, as CSV ('-' = stdout)")->type_name("FILE");
  app.add_option("--judge-radius", c.mo.judge_radius, "The judge's disk radius (m; default: each run's agent radius)")
      ->check(tec::cli::positive());
  app.add_option("--sobolev", c.mo.sobolev_s, "Exponent s of the spectral metric")->check(tec::cli::positive())->capture_default_str();
  app.add_option("--goal", c.goal, "Report the time each run takes for --metric to fall to this value (covered: to rise to it)")->check(tec::cli::positive());
  app.add_option("--epsilon-goal", c.epsilon_goal, "The same for epsilon (eq. 57), whatever --metric is")
      ->check(tec::cli::positive())
      ->excludes("--goal");
  app.add_option("--table", c.table, "One row per group: final metric, time to goal, path length, time on target (.md, .csv, .tsv; '-' = Markdown on stdout)")
      ->type_name("FILE");
  app.add_option("--plot", c.plot, "Metric against time, one line per run, mean +- std per group (.png, .pdf or .svg)")->type_name("FILE");
  app.add_option("--box", c.box, "Box plot of the final metric per value of --box-by (.png, .pdf or .svg)")->type_name("FILE");
  app.add_option("--box-by", c.box_by, "The parameter of --box's x axis (n_M, alpha, ...)")->capture_default_str();
  app.add_option("--render", c.render, "The cloud coloured by --color-by with the path of --run (.png, .pdf or .svg)")->type_name("FILE");
  app.add_option("--color-by", c.color_by, "p (target) | c (coverage) | u (potential) | dirt (remaining) | arm (what --track's arm achieved) | "
                 "reach (--reach's map)")->capture_default_str();
  app.add_option("--reach", c.reach, "tec-track reach's output on the run's cloud, for --color-by reach")->type_name("FILE");
  app.add_option("--run", c.run_index, "Which run (input file) --render draws (0 = the first); all its agents are drawn")
      ->check(tec::cli::non_negative())->capture_default_str();
  app.add_option("--render-steps", c.render_steps, "--render: draw the path of steps FROM:TO only")->type_name("FROM:TO");
  app.add_option("--path-width", c.path_width, "--render: the path's width, times the default")->check(tec::cli::positive())
      ->capture_default_str();
  app.add_option("--path-alpha", c.path_alpha, "--render: the path's opacity (0..1)")->check(tec::cli::within(0.05, 1))
      ->capture_default_str();
  app.add_flag("--no-scale-bar", c.no_scale_bar, "--render: no scale bar");
  app.add_option("--view", c.view, "--render: looking along DX,DY,DZ, or from AZIMUTH,ELEVATION in degrees (+z up; default: the view that shows most of "
                                  "the target and the path)")
      ->type_name("DX,DY,DZ|AZ,EL");
  app.add_option("--up", c.up, "--render: image up (default: most spread)")->type_name("X,Y,Z");
  app.add_option("--colormap", c.cmap, "--render: coolwarm | viridis | grey-red (default: grey-red for p and dirt, viridis otherwise)");
  app.add_option("--splat", c.splat, "--render: each point's disk radius, in units of its distance to its 3rd nearest neighbour (capped at 3 mean spacings)")
      ->check(tec::cli::within(0.05, 5.0))->capture_default_str();
  app.add_option("--title", c.title, "Title of --plot, --box and --render (default: what they show)");
  app.add_option("--size", c.fig_size, "Figure size W,H with a unit in|cm|mm|pt (default 3.5,2.5in; --render 3.5,3in)")
      ->type_name("W,H[UNIT]");
  app.add_option("--font-size", c.font_pt, "Text size of the figures (pt)")->capture_default_str();
  app.add_option("--dpi", c.dpi, "Pixels per inch of PNG figures")->capture_default_str();
  app.add_option("--track", c.track, "The arm's log of the first run (tec-track simulate, or a robot's from tec-bag log): the coverage it "
                 "achieved against the plan at the step it reached; a simulated log's force and contact too")
      ->type_name("LOG.h5");
  app.add_option("--dose", c.dose, "--track: what a contact gives the points under it: time | force (force x time) | preston "
                                   "(pressure x speed x time, Preston's removal)")
      ->capture_default_str();
  app.add_option("--track-plot", c.track_plot, "--track: the normal contact force against f_d over time (.png, .pdf or .svg)")->type_name("FILE");
  app.add_option("--track-axis-plot", c.track_axis_plot, "--track: the tool axis's angle to the surface normal over time")->type_name("FILE");
  app.add_option("--track-distance-plot", c.track_distance_plot, "--track: the contact's distance to the agent over time")->type_name("FILE");
  for (std::string* out : {&c.csv, &c.table, &c.plot, &c.box, &c.render, &c.track_plot, &c.track_axis_plot, &c.track_distance_plot}) tool.watch_output(*out);
  return tool.run(argc, argv, [&] { tec::commands::run_eval_command(c, tool); });
}
