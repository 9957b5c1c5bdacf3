#include "tec/commands/eval.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "tec/commands/context.hpp"
#include "tec/core/error.hpp"
#include "tec/core/strings.hpp"
#include "tec/eval/achieved.hpp"
#include "tec/eval/aggregate.hpp"
#include "tec/io/cloud_io.hpp"
#include "tec/io/h5.hpp"
#include "tec/io/output_set.hpp"
#include "tec/plot/figures.hpp"
#include "tec/eval/table.hpp"
#include "tec/eval/track.hpp"
#include "tec/target/build.hpp"

namespace tec::commands {
using namespace eval;
using namespace plot;

namespace {

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  for (std::string_view t : split_tokens(s, ",")) out.emplace_back(t);
  return out;
}

std::string csv_table(const std::vector<Group>& groups, const std::vector<Stats>& stats,
                      const std::vector<std::string>& keys) {
  std::ostringstream o;
  for (const std::string& k : keys) o << k << ",";
  o << "step,n,mean,std,median,q1,q3,min,max\n";
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const Stats& s = stats[g];
    for (Eigen::Index t = 0; t < s.mean.size(); ++t) {
      for (const std::string& k : keys) o << groups[g].key.at(k) << ",";
      o << t << "," << s.n;
      for (const Eigen::VectorXd* v : {&s.mean, &s.std, &s.median, &s.q1, &s.q3, &s.min, &s.max})
        o << "," << format_double((*v)[t]);
      o << "\n";
    }
  }
  return o.str();
}

// The options that must hold before any run is read.
void check(EvalCommand& cmd) {
  const std::vector<std::string>& names = series_names();
  if (std::find(names.begin(), names.end(), cmd.metric) == names.end())
    fail(Exit::usage, "", "unknown --metric '" + cmd.metric + "'");
  if (!cmd.box.empty() && cmd.box_by.empty()) fail(Exit::usage, "", "--box needs --box-by (e.g. n_M or alpha)");
  if (cmd.color_by != "p" && cmd.color_by != "c" && cmd.color_by != "u" && cmd.color_by != "dirt" && cmd.color_by != "arm" &&
      cmd.color_by != "reach")
    fail(Exit::usage, "", "--color-by must be p, c, u, dirt, arm or reach");
  if (cmd.color_by == "reach" && cmd.reach.empty()) fail(Exit::usage, "", "--color-by reach needs --reach REACH.h5 (tec-track reach's output)");
  if (cmd.color_by == "arm" && cmd.track.empty()) fail(Exit::usage, "", "--color-by arm (what the arm achieved) needs --track LOG.h5");
  parse_dose(cmd.dose);
  cmd.mo.spectral = cmd.metric == "spectral";
  cmd.mo.goal = cmd.goal > 0 ? cmd.goal : cmd.epsilon_goal;
  cmd.mo.goal_metric = cmd.goal > 0 ? cmd.metric : "epsilon";
  if (cmd.track.empty() && (!cmd.track_plot.empty() || !cmd.track_axis_plot.empty() || !cmd.track_distance_plot.empty()))
    fail(Exit::usage, "", "--track-plot, --track-axis-plot and --track-distance-plot need --track LOG.h5");
  if (!cmd.render.empty() && std::size_t(cmd.run_index) >= cmd.inputs.size())
    fail(Exit::usage, "", "--run " + std::to_string(cmd.run_index) + ": " +
                              (cmd.inputs.size() == 1 ? std::string("there is 1 run (one file; its agents are drawn together)")
                                                      : "there are " + std::to_string(cmd.inputs.size()) + " runs (files), from 0"));
}

// "md", "csv" or "tsv" by --table's extension (md for stdout).
std::string table_format_of(const std::string& table) {
  if (table.empty() || table == "-") return "md";
  const std::string ext = std::filesystem::path(table).extension().string();
  if (ext != ".md" && ext != ".csv" && ext != ".tsv") fail(Exit::usage, "", "--table " + table + ": want a .md, .csv or .tsv file");
  return ext.substr(1);
}

// The runs read, their metrics recomputed, grouped by the --group-by parameters.
struct Evaluation {
  std::vector<Run> runs;
  std::vector<Metrics> metrics;
  std::vector<std::string> keys;
  std::vector<Group> groups;
  std::vector<Stats> stats;
  std::vector<GroupRow> rows;
  std::vector<long> at_steps;

  const Eigen::VectorXd& series(std::size_t run, const std::string& metric) const { return metrics[run].series.values.at(metric); }
};

Evaluation evaluate_runs(const EvalCommand& cmd, RunContext& ctx) {
  Evaluation e;
  for (const std::string& in : cmd.inputs) {
    e.runs.push_back(load_run(in, cmd.mo.spectral));
    e.metrics.push_back(with_file(in, [&] { return evaluate(e.runs.back(), cmd.mo); }));
    if (!e.metrics.back().series.values.count(cmd.metric))
      fail(Exit::data, in, cmd.metric == "dirt" ? "has no dirt series (run tec-cover with --dirt-removal)"
                                                : "has no '" + cmd.metric + "' series");
  }
  ctx.mark("metrics");
  e.keys = split_list(cmd.group_by);
  e.groups = group_runs(e.runs, e.keys);
  for (const Group& g : e.groups) {
    std::vector<const Eigen::VectorXd*> series;
    for (std::size_t i : g.runs) series.push_back(&e.series(i, cmd.metric));
    e.stats.push_back(statistics(series));
  }
  for (const std::string& s : split_list(cmd.at)) {
    char* end = nullptr;
    const long t = std::strtol(s.c_str(), &end, 10);
    if (*end || t < 0) fail(Exit::usage, "", "--at '" + cmd.at + "': want STEP,STEP,...");
    e.at_steps.push_back(t);
  }
  e.rows = group_rows(e.groups, e.metrics, cmd.metric);
  return e;
}

// --plot: the metric over time per group, each run thin, the mean thick with its band.
nlohmann::json metric_figure(const EvalCommand& cmd, const Evaluation& e, const FigureStyle& fig, io::OutputSet& outputs) {
  std::vector<LineSet> sets;
  for (std::size_t g = 0; g < e.groups.size(); ++g) {
    LineSet s{e.groups[g].label(), {}, e.stats[g].mean, e.stats[g].std};
    for (std::size_t i : e.groups[g].runs) s.runs.push_back(e.series(i, cmd.metric));
    sets.push_back(std::move(s));
  }
  const std::string title = cmd.title.empty() ? cmd.metric + " over time" : cmd.title;
  return plot_metric(outputs.open(cmd.plot), sets, e.runs.front().dt(), cmd.metric, title, fig).to_json();
}

// --box: the final metric per value of --box-by (within the --group-by groups).
nlohmann::json box_figure(const EvalCommand& cmd, const Evaluation& e, const FigureStyle& fig, io::OutputSet& outputs) {
  std::vector<std::string> bkeys = e.keys;
  if (std::find(bkeys.begin(), bkeys.end(), cmd.box_by) == bkeys.end()) bkeys.push_back(cmd.box_by);
  std::vector<Box> boxes;
  for (const Group& g : group_runs(e.runs, bkeys)) {
    // Labelled by the x parameter alone when it is the only key.
    Box b{bkeys.size() == 1 ? g.key.at(cmd.box_by) : g.label(), {}};
    for (std::size_t i : g.runs) {
      const Eigen::VectorXd& v = e.series(i, cmd.metric);
      b.values.push_back(v[v.size() - 1]);
    }
    boxes.push_back(std::move(b));
  }
  // Numeric parameters in numeric order.
  std::stable_sort(boxes.begin(), boxes.end(), [](const Box& a, const Box& b) {
    char* ea = nullptr;
    char* eb = nullptr;
    const double x = std::strtod(a.label.c_str(), &ea), y = std::strtod(b.label.c_str(), &eb);
    return (*ea == 0 && *eb == 0) ? x < y : a.label < b.label;
  });
  const std::string title = cmd.title.empty() ? cmd.metric + " against " + cmd.box_by : cmd.title;
  return plot_boxes(outputs.open(cmd.box), boxes, cmd.box_by, cmd.metric + " (final)", title, fig).to_json();
}

// The title a render gets without --title: what the run was, from its parameters.
std::string run_title(const Run& r, const Metrics& m) {
  std::string t = r.attrs.value("controller", std::string("run"));
  if (r.radius() > 0) t += ", r_a " + format_significant(1000 * r.radius(), 3) + " mm";
  t += ", " + std::to_string(r.steps) + " steps";
  if (r.agents > 1) t += ", " + std::to_string(r.agents) + " agents";
  const auto eps = m.series.values.find("epsilon");
  if (eps != m.series.values.end() && eps->second.size() > 0 && eps->second[0] > 0)
    t += ", ε/ε" + std::string(1, kSub) + "0 " + format_significant(eps->second[eps->second.size() - 1] / eps->second[0], 2);
  return t;
}

// --render-steps FROM:TO (inclusive, clamped to the run): the steps whose path is drawn.
std::pair<long, long> step_range(const std::string& spec, long steps) {
  if (spec.empty()) return {0, steps - 1};
  const auto colon = spec.find(':');
  const auto from = colon == std::string::npos ? std::nullopt : parse_int(spec.substr(0, colon));
  const auto to = colon == std::string::npos ? std::nullopt : parse_int(spec.substr(colon + 1));
  if (!from || !to || *from < 0 || *to < *from)
    fail(Exit::usage, "", "--render-steps '" + spec + "': want FROM:TO, 0 <= FROM <= TO");
  if (*from >= steps) fail(Exit::usage, "", "--render-steps '" + spec + "': the run has " + std::to_string(steps) + " steps");
  return {long(*from), std::min<long>(long(*to), steps - 1)};
}

// tec-track reach's `reachable` field, one value per point of the run's cloud.
Eigen::VectorXd reach_map(const std::string& file, Eigen::Index points) {
  const Cloud c = io::read_cloud(file);
  const Field* f = c.field("reachable");
  if (!f) fail(Exit::data, file, "has no field 'reachable' (tec-track reach writes it)");
  if (f->values.size() != points)
    fail(Exit::data, file, "holds " + std::to_string(f->values.size()) + " points, the run's cloud " + std::to_string(points) +
                               ": reach the run's own cloud");
  return f->values;
}

// --render: the surface of run --run coloured by --color-by, every agent's path over it.
nlohmann::json render_figure(const EvalCommand& cmd, const Evaluation& e, const FigureStyle& fig, io::OutputSet& outputs,
                             const Achieved* achieved) {
  const Eigen::VectorXd* arm = achieved ? &achieved->arm : nullptr;
  const Run& r = e.runs[std::size_t(cmd.run_index)];
  Render opt;
  opt.splat = cmd.splat;
  opt.path_width = cmd.path_width;
  opt.path_alpha = cmd.path_alpha;
  opt.scale_bar = !cmd.no_scale_bar;
  opt.focus = r.p;  // the automatic view shows the target and the path
  if (!cmd.view.empty()) set_view(opt, cmd.view);
  if (!cmd.up.empty()) {
    const auto v = target::parse_numbers(cmd.up, 3, "--up");
    opt.up = {v[0], v[1], v[2]};
  }
  opt.colormap = !cmd.cmap.empty() ? cmd.cmap : (cmd.color_by == "p" || cmd.color_by == "dirt") ? "grey-red" : "viridis";
  const Eigen::VectorXd reach = cmd.color_by == "reach" ? reach_map(cmd.reach, r.points.rows()) : Eigen::VectorXd();
  if (cmd.color_by == "reach") opt.value_min = 0, opt.value_max = 1;  // in reach or not, whatever the share
  const Eigen::VectorXd& value = cmd.color_by == "p" ? r.p : cmd.color_by == "c" ? r.c : cmd.color_by == "u" ? r.u
                                 : cmd.color_by == "arm" ? *arm : cmd.color_by == "reach" ? reach : r.remaining;
  opt.label = cmd.color_by == "p" ? "target p" : cmd.color_by == "c" ? "coverage c" : cmd.color_by == "u" ? "potential u"
              : cmd.color_by == "arm" ? "coverage the arm achieved" : cmd.color_by == "reach" ? "in the arm's reach (1) or not (0)" : "dirt left";
  opt.style = fig;
  opt.title = cmd.title.empty() ? run_title(r, e.metrics[std::size_t(cmd.run_index)]) : cmd.title;
  // Every agent's path, over the steps asked for; what the arm achieved, over the steps it reached.
  const bool to_arm = cmd.color_by == "arm" && cmd.render_steps.empty() && achieved && achieved->plan_step >= 0;
  const auto [from, to] = to_arm ? std::make_pair(0L, std::min<long>(long(achieved->plan_step), long(r.steps) - 1))
                                 : step_range(cmd.render_steps, r.steps);
  std::vector<std::vector<Eigen::Vector3d>> paths(r.agents);
  for (std::size_t a = 0; a < r.agents; ++a)
    for (long t = from; t <= to; ++t) paths[a].push_back(r.projected[std::size_t(t) * r.agents + a]);
  const Render used = render_cloud(outputs.open(cmd.render), r.points, value, paths, opt);
  return {{"file", cmd.render}, {"view", {used.view[0], used.view[1], used.view[2]}},
          {"up", {used.up[0], used.up[1], used.up[2]}}, {"colormap", used.colormap}, {"splat", used.splat},
          {"agents", r.agents}, {"steps", {from, to}}, {"title", used.title},
          {"visible_target_share", used.visible_focus}, {"visible_path_share", used.visible_path}};
}

// --track: the arm's log against the first run: the coverage it achieved against the plan at
// the step it reached (any log with an object pose); for a simulated log also the contact
// force, tool axis and contact distance, and their plots.
nlohmann::json track_report(const EvalCommand& cmd, const Evaluation& e, const FigureStyle& fig, io::OutputSet& outputs,
                            Achieved& achieved) {
  const Run& run = e.runs.front();
  const bool simulated = h5::File::open(cmd.track).has("/track/contact_force");
  if (!simulated && (!cmd.track_plot.empty() || !cmd.track_axis_plot.empty() || !cmd.track_distance_plot.empty()))
    fail(Exit::usage, cmd.track, "--track-plot, --track-axis-plot and --track-distance-plot need a simulated log (its true contact)");
  nlohmann::json info = {{"file", cmd.track}};
  TrackSeries ts;
  if (simulated) {  // its series checked first: the true contact the figures draw
    ts = evaluate_track(cmd.track, run.radius());
    for (const auto& [k, v] : ts.summary.items()) info[k] = v;
  }
  AchievedOptions ao;
  ao.dose = parse_dose(cmd.dose);
  achieved = achieved_coverage(cmd.track, run, ao);
  info["achieved"] = achieved.to_json(run);
  info["achieved"]["dose"] = cmd.dose;
  if (!simulated) return info;
  // One quantity over the log's time against its bound (a flat line; none when NaN).
  const double sample_dt = ts.t.size() > 1 ? ts.t[1] - ts.t[0] : 1.0;
  const Eigen::VectorXd none = Eigen::VectorXd::Zero(ts.t.size());
  const auto against = [&](const std::string& file, const char* key, const std::string& label, const Eigen::VectorXd& v,
                           const std::string& bound_label, double bound, const std::string& ylabel, const std::string& heading) {
    if (file.empty()) return;
    std::vector<LineSet> sets{{label, {}, v, none}};
    if (std::isfinite(bound)) sets.push_back({bound_label, {}, Eigen::VectorXd::Constant(ts.t.size(), bound), none});
    plot_metric(outputs.open(file), sets, sample_dt, ylabel, heading, fig);
    info[key] = file;
  };
  against(cmd.track_plot, "plot", "contact force", ts.force, "f_d", ts.desired_force, "normal force (N)", "the sponge's contact force");
  against(cmd.track_axis_plot, "axis_plot", "tool axis", ts.axis_angle_deg, "3 degrees", 3.0, "angle to the surface normal (deg)",
          "the tool axis against the normal at the contact");
  const double r_a = run.radius();
  against(cmd.track_distance_plot, "distance_plot", "contact to agent", ts.distance * 1000, "r_a", r_a * 1000, "distance (mm)",
          "the sponge's contact against the agent");
  return info;
}

// The summary's runs and groups (final and --at statistics, the run scalars over each group).
void summarize(const EvalCommand& cmd, const Evaluation& e, nlohmann::json& s) {
  s["metric"] = cmd.metric;
  s["runs"] = nlohmann::json::array();
  for (std::size_t i = 0; i < e.runs.size(); ++i) {
    nlohmann::json j = {{"file", e.runs[i].path}, {"steps", e.runs[i].steps}, {"agents", e.runs[i].agents},
                        {"max_stored_difference", e.metrics[i].max_stored_difference}};
    for (const auto& [k, v] : e.metrics[i].scalars) j[k] = v;
    s["runs"].push_back(j);
  }
  s["groups"] = nlohmann::json::array();
  for (std::size_t g = 0; g < e.groups.size(); ++g) {
    const Stats& st = e.stats[g];
    const Eigen::Index last = st.mean.size() - 1;
    nlohmann::json j = {{"key", e.groups[g].key}, {"label", e.groups[g].label()}, {"n", st.n}, {"steps", st.mean.size()},
                        {"final", {{"mean", st.mean[last]}, {"std", st.std[last]}, {"median", st.median[last]},
                                   {"q1", st.q1[last]}, {"q3", st.q3[last]}}}};
    for (long t : e.at_steps) {
      if (t > last)
        fail(Exit::usage, "", "--at " + std::to_string(t) + ": group " + e.groups[g].label() + " has " + std::to_string(last + 1) + " steps");
      j["at"][std::to_string(t)] = {{"mean", st.mean[t]}, {"std", st.std[t]}, {"median", st.median[t]}, {"q1", st.q1[t]}, {"q3", st.q3[t]}};
    }
    // The run scalars over the group; an unreached goal's +inf is null in JSON.
    const auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
    for (const auto& [name, q] : e.rows[g].scalars)
      j["scalars"][name] = {{"median", number(q.median)}, {"q1", number(q.q1)}, {"q3", number(q.q3)}, {"mean", number(q.mean)}};
    if (cmd.mo.goal > 0) j["goal_reached"] = e.rows[g].goal_reached;
    s["groups"].push_back(j);
  }
}

}  // namespace

// "3 runs, epsilon final 0.12 (median)[, the arm's ε_p 0.2 against the plan's 0.18 at step 60] → plot.pdf".
std::string outcome_line(const EvalCommand& cmd, const Evaluation& e, const nlohmann::json& track_info) {
  std::string line = std::to_string(e.runs.size()) + (e.runs.size() == 1 ? " run" : " runs");
  if (e.groups.size() > 1) line += " in " + std::to_string(e.groups.size()) + " groups";
  if (e.groups.size() == 1 && e.stats[0].median.size() > 0)
    line += ", " + cmd.metric + " final " + format_significant(e.stats[0].median[e.stats[0].median.size() - 1], 3) +
            (e.runs.size() > 1 ? " (median)" : "");
  if (track_info.contains("achieved") && track_info["achieved"].contains("epsilon_p"))
    line += ", the arm's ε_p " + format_significant(track_info["achieved"]["epsilon_p"].get<double>(), 3) + " against the plan's " +
            format_significant(track_info["achieved"]["plan_epsilon_p"].get<double>(), 3) + " at step " +
            track_info["achieved"]["plan_step"].dump();
  std::string wrote;
  for (const std::string* f : {&cmd.plot, &cmd.box, &cmd.csv, &cmd.table, &cmd.render, &cmd.track_plot})
    if (!f->empty()) wrote += (wrote.empty() ? "" : ", ") + display_output(*f);
  return line + (wrote.empty() ? "" : " → " + wrote);
}

void run_eval_command(EvalCommand& cmd, RunContext& ctx) {
  const FigureStyle fig = FigureStyle::parse(cmd.fig_size, cmd.font_pt, cmd.dpi);
  FigureStyle render_fig = fig;
  if (cmd.fig_size.empty()) render_fig.height_pt = 216;  // a render wants a squarer page
  nlohmann::json figures = {{"style", fig.to_json()}};
  // Every output goes to its temporary; all are renamed at the end, once nothing can fail.
  io::OutputSet outputs;
  check(cmd);
  const std::string table_format = table_format_of(cmd.table);
  const Evaluation e = evaluate_runs(cmd, ctx);
  if (!cmd.csv.empty()) outputs.write(cmd.csv, csv_table(e.groups, e.stats, e.keys));
  if (!cmd.table.empty()) outputs.write(cmd.table, format_table(e.rows, e.keys, cmd.metric, cmd.mo, table_format));
  if (!cmd.plot.empty()) figures["plot"] = metric_figure(cmd, e, fig, outputs);
  if (!cmd.box.empty()) figures["box"] = box_figure(cmd, e, fig, outputs);
  nlohmann::json render_info, track_info;
  Achieved achieved;
  if (!cmd.track.empty()) track_info = track_report(cmd, e, fig, outputs, achieved);
  if (!cmd.render.empty()) render_info = render_figure(cmd, e, render_fig, outputs, cmd.track.empty() ? nullptr : &achieved);
  ctx.mark("output");
  auto& s = ctx.summary();
  if (!track_info.is_null()) s["track"] = track_info;
  summarize(cmd, e, s);
  if (!render_info.is_null()) s["render"] = render_info;
  if (!cmd.plot.empty()) s["plot"] = cmd.plot;
  if (!cmd.plot.empty() || !cmd.box.empty()) s["figures"] = figures;
  if (!cmd.box.empty()) s["box"] = cmd.box;
  if (!cmd.csv.empty()) s["csv"] = cmd.csv;
  if (!cmd.table.empty()) s["table"] = cmd.table;
  if (cmd.mo.goal > 0) s["goal"] = {{"metric", cmd.mo.goal_metric}, {"value", cmd.mo.goal}};
  outputs.commit();
  ctx.done(outcome_line(cmd, e, track_info));
}

}  // namespace tec::commands
