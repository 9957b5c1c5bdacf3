// tec-eval: metrics of coverage runs, tables over groups of runs, and the figures of a paper.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "tec/cli/tool.hpp"
#include "tec/core/error.hpp"
#include "tec/core/strings.hpp"
#include "tec/eval/aggregate.hpp"
#include "tec/eval/metrics.hpp"
#include "tec/eval/outputs.hpp"
#include "tec/eval/plot.hpp"
#include "tec/eval/table.hpp"
#include "tec/eval/track.hpp"
#include "tec/io/atomic.hpp"
#include "tec/target/build.hpp"

namespace {

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char ch : s + ",") {
    if (ch == ',') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  return out;
}

std::string csv_table(const std::vector<tec::eval::Group>& groups, const std::vector<tec::eval::Stats>& stats,
                      const std::vector<std::string>& keys) {
  std::ostringstream o;
  for (const std::string& k : keys) o << k << ",";
  o << "step,n,mean,std,median,q1,q3,min,max\n";
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const tec::eval::Stats& s = stats[g];
    for (Eigen::Index t = 0; t < s.mean.size(); ++t) {
      for (const std::string& k : keys) o << groups[g].key.at(k) << ",";
      o << t << "," << s.n;
      for (const Eigen::VectorXd* v : {&s.mean, &s.std, &s.median, &s.q1, &s.q3, &s.min, &s.max})
        o << "," << tec::format_double((*v)[t]);
      o << "\n";
    }
  }
  return o.str();
}

}  // namespace

int main(int argc, char** argv) {
  tec::cli::Tool tool("tec-eval", "Metrics, tables and figures of coverage runs (tec-cover outputs)");
  std::vector<std::string> inputs;
  std::string metric = "epsilon_p", group_by, at, csv, plot, box, box_by, render, color_by = "p", view, up, cmap;
  tec::eval::MetricOptions mo;
  int run_index = 0;
  auto& app = tool.app();
  app.add_option("runs", inputs, "tec-cover outputs (HDF5)")->required()->type_name("RUN.h5 ...");
  app.add_option("--metric", metric,
                 "epsilon (eq. 57) | epsilon_p (by ||p||: starts at 1) | untouched | judge | covered | spectral | dirt")
      ->capture_default_str();
  app.add_option("--group-by", group_by, "Parameters to group runs by, read from the files: n_M,alpha,r_a,object,start,heat,...")
      ->type_name("KEY,...");
  app.add_option("--at", at, "Also report the statistics at these steps")->type_name("STEP,...");
  app.add_option("--csv", csv, "Per-step statistics of the metric per group, as CSV ('-' = stdout)")->type_name("FILE");
  app.add_option("--judge-radius", mo.judge_radius, "The judge's disk radius (m; default: each run's agent radius)")
      ->check(tec::cli::positive());
  app.add_option("--sobolev", mo.sobolev_s, "Exponent s of the spectral metric")->check(tec::cli::positive())->capture_default_str();
  double goal = 0, epsilon_goal = 0;
  std::string table;
  app.add_option("--goal", goal, "Report the time each run takes for --metric to fall to this value (covered: to rise to it)")->check(tec::cli::positive());
  app.add_option("--epsilon-goal", epsilon_goal, "The same for epsilon (eq. 57), whatever --metric is")
      ->check(tec::cli::positive())
      ->excludes("--goal");
  app.add_option("--table", table, "One row per group: final metric, time to goal, path length, time on target (.md, .csv, .tsv; '-' = Markdown on stdout)")
      ->type_name("FILE");
  app.add_option("--plot", plot, "Metric against time, one line per run, mean +- std per group (.png, .pdf or .svg)")->type_name("FILE");
  app.add_option("--box", box, "Box plot of the final metric per value of --box-by (.png, .pdf or .svg)")->type_name("FILE");
  app.add_option("--box-by", box_by, "The parameter of --box's x axis (n_M, alpha, ...)")->capture_default_str();
  app.add_option("--render", render, "The cloud coloured by --color-by with the path of --run (.png, .pdf or .svg)")->type_name("FILE");
  app.add_option("--color-by", color_by, "p (target) | c (coverage) | u (potential) | dirt (remaining)")->capture_default_str();
  app.add_option("--run", run_index, "Which run --render draws (0 = the first)")->check(tec::cli::non_negative())->capture_default_str();
  app.add_option("--view", view, "--render: looking along DX,DY,DZ, or from AZIMUTH,ELEVATION in degrees (+z up; default: along the least spread)")
      ->type_name("DX,DY,DZ|AZ,EL");
  app.add_option("--up", up, "--render: image up (default: most spread)")->type_name("X,Y,Z");
  app.add_option("--colormap", cmap, "--render: coolwarm | viridis | grey-red (default: grey-red for p and dirt, viridis otherwise)");
  std::string track, track_plot, track_axis_plot, track_distance_plot, title;
  app.add_option("--title", title, "Title of --plot, --box and --render (default: what they show)");
  std::string fig_size;
  double font_pt = 8, dpi = 300;
  app.add_option("--size", fig_size, "Figure size W,H with a unit in|cm|mm|pt (default 3.5,2.5in; --render 3.5,3in)")
      ->type_name("W,H[UNIT]");
  app.add_option("--font-size", font_pt, "Text size of the figures (pt)")->capture_default_str();
  app.add_option("--dpi", dpi, "Pixels per inch of PNG figures")->capture_default_str();
  app.add_option("--track", track, "A tec-track simulate log of the first run: force, contact, and the sponge's actual coverage")
      ->type_name("LOG.h5");
  app.add_option("--track-plot", track_plot, "--track: the normal contact force against f_d over time (.png, .pdf or .svg)")->type_name("FILE");
  app.add_option("--track-axis-plot", track_axis_plot, "--track: the tool axis's angle to the surface normal over time")->type_name("FILE");
  app.add_option("--track-distance-plot", track_distance_plot, "--track: the contact's distance to the agent over time")->type_name("FILE");
  for (std::string* out : {&csv, &table, &plot, &box, &render, &track_plot, &track_axis_plot, &track_distance_plot}) tool.watch_output(*out);
  return tool.run(argc, argv, [&] {
    const tec::eval::FigureStyle fig = tec::eval::FigureStyle::parse(fig_size, font_pt, dpi);
    tec::eval::FigureStyle render_fig = fig;
    if (fig_size.empty()) render_fig.height_pt = 216;  // a render wants a squarer page
    nlohmann::json figures = {{"style", fig.to_json()}};
    // Every output goes to its temporary; all are renamed at the end, once nothing can fail.
    tec::eval::OutputSet outputs;
    const std::vector<std::string>& names = tec::eval::series_names();
    if (std::find(names.begin(), names.end(), metric) == names.end())
      tec::fail(tec::Exit::usage, "", "unknown --metric '" + metric + "'");
    if (!box.empty() && box_by.empty()) tec::fail(tec::Exit::usage, "", "--box needs --box-by (e.g. n_M or alpha)");
    if (color_by != "p" && color_by != "c" && color_by != "u" && color_by != "dirt")
      tec::fail(tec::Exit::usage, "", "--color-by must be p, c, u or dirt");
    mo.spectral = metric == "spectral";
    mo.goal = goal > 0 ? goal : epsilon_goal;
    mo.goal_metric = goal > 0 ? metric : "epsilon";
    if (track.empty() && (!track_plot.empty() || !track_axis_plot.empty() || !track_distance_plot.empty()))
      tec::fail(tec::Exit::usage, "", "--track-plot, --track-axis-plot and --track-distance-plot need --track LOG.h5");
    if (!render.empty() && std::size_t(run_index) >= inputs.size())
      tec::fail(tec::Exit::usage, "", "--run " + std::to_string(run_index) + ": there are " + std::to_string(inputs.size()) + " runs");
    std::string table_format = "md";
    if (!table.empty() && table != "-") {
      const std::string ext = std::filesystem::path(table).extension().string();
      if (ext != ".md" && ext != ".csv" && ext != ".tsv") tec::fail(tec::Exit::usage, "", "--table " + table + ": want a .md, .csv or .tsv file");
      table_format = ext.substr(1);
    }
    std::vector<tec::eval::Run> runs;
    std::vector<tec::eval::Metrics> metrics;
    for (const std::string& in : inputs) {
      runs.push_back(tec::eval::load_run(in, mo.spectral));
      metrics.push_back(tec::with_file(in, [&] { return tec::eval::evaluate(runs.back(), mo); }));
      if (!metrics.back().series.values.count(metric))
        tec::fail(tec::Exit::data, in, metric == "dirt" ? "has no dirt series (run tec-cover with --dirt-removal)"
                                                       : "has no '" + metric + "' series");
    }
    tool.mark("metrics");
    std::vector<std::string> keys = split_list(group_by);
    const std::vector<tec::eval::Group> groups = tec::eval::group_runs(runs, keys);
    std::vector<tec::eval::Stats> stats;
    for (const tec::eval::Group& g : groups) {
      std::vector<const Eigen::VectorXd*> series;
      for (std::size_t i : g.runs) series.push_back(&metrics[i].series.values.at(metric));
      stats.push_back(tec::eval::statistics(series));
    }
    std::vector<long> at_steps;
    for (const std::string& s : split_list(at)) {
      char* end = nullptr;
      const long t = std::strtol(s.c_str(), &end, 10);
      if (*end || t < 0) tec::fail(tec::Exit::usage, "", "--at '" + at + "': want STEP,STEP,...");
      at_steps.push_back(t);
    }
    if (!csv.empty()) outputs.write(csv, csv_table(groups, stats, keys));
    const std::vector<tec::eval::GroupRow> rows = tec::eval::group_rows(groups, metrics, metric);
    if (!table.empty()) outputs.write(table, tec::eval::format_table(rows, keys, metric, mo, table_format));
    const double dt = runs.front().dt();
    if (!plot.empty()) {
      std::vector<tec::eval::LineSet> sets;
      for (std::size_t g = 0; g < groups.size(); ++g) {
        tec::eval::LineSet s{groups[g].label(), {}, stats[g].mean, stats[g].std};
        for (std::size_t i : groups[g].runs) s.runs.push_back(metrics[i].series.values.at(metric));
        sets.push_back(std::move(s));
      }
      figures["plot"] =
          tec::eval::plot_metric(outputs.open(plot), sets, dt, metric, title.empty() ? metric + " over time" : title, fig).to_json();
    }
    if (!box.empty()) {
      std::vector<std::string> bkeys = keys;
      if (std::find(bkeys.begin(), bkeys.end(), box_by) == bkeys.end()) bkeys.push_back(box_by);
      std::vector<tec::eval::Box> boxes;
      for (const tec::eval::Group& g : tec::eval::group_runs(runs, bkeys)) {
        // Labelled by the x parameter alone when it is the only key.
        tec::eval::Box b{bkeys.size() == 1 ? g.key.at(box_by) : g.label(), {}};
        for (std::size_t i : g.runs) {
          const Eigen::VectorXd& v = metrics[i].series.values.at(metric);
          b.values.push_back(v[v.size() - 1]);
        }
        boxes.push_back(std::move(b));
      }
      // Numeric parameters in numeric order.
      std::stable_sort(boxes.begin(), boxes.end(), [](const tec::eval::Box& a, const tec::eval::Box& b) {
        char* ea = nullptr;
        char* eb = nullptr;
        const double x = std::strtod(a.label.c_str(), &ea), y = std::strtod(b.label.c_str(), &eb);
        return (*ea == 0 && *eb == 0) ? x < y : a.label < b.label;
      });
      figures["box"] = tec::eval::plot_boxes(outputs.open(box), boxes, box_by, metric + " (final)",
                                             title.empty() ? metric + " against " + box_by : title, fig)
                           .to_json();
    }
    nlohmann::json render_info;
    if (!render.empty()) {
      if (std::size_t(run_index) >= runs.size()) tec::fail(tec::Exit::usage, "", "--run " + std::to_string(run_index) + ": there are " + std::to_string(runs.size()) + " runs");
      const tec::eval::Run& r = runs[std::size_t(run_index)];
      tec::eval::Render opt;
      if (!view.empty()) tec::eval::set_view(opt, view);
      if (!up.empty()) {
        const auto v = tec::target::parse_numbers(up, 3, "--up");
        opt.up = {v[0], v[1], v[2]};
      }
      opt.colormap = !cmap.empty() ? cmap : (color_by == "p" || color_by == "dirt") ? "grey-red" : "viridis";
      const Eigen::VectorXd& value = color_by == "p" ? r.p : color_by == "c" ? r.c : color_by == "u" ? r.u : r.remaining;
      opt.label = color_by == "p" ? "target p" : color_by == "c" ? "coverage c" : color_by == "u" ? "potential u" : "dirt left";
      opt.style = render_fig;
      opt.title = title.empty() ? r.path.substr(r.path.find_last_of('/') + 1) : title;
      std::vector<Eigen::Vector3d> path;
      for (long t = 0; t < r.steps; ++t) path.push_back(r.projected[std::size_t(t) * r.agents]);
      const tec::eval::Render used = tec::eval::render_cloud(outputs.open(render), r.points, value, path, opt);
      render_info = {{"file", render}, {"view", {used.view[0], used.view[1], used.view[2]}},
                     {"up", {used.up[0], used.up[1], used.up[2]}}, {"colormap", used.colormap}};
    }
    nlohmann::json track_info;
    if (!track.empty()) {
      const tec::eval::TrackSeries ts = tec::eval::evaluate_track(track, runs.front().radius());
      const tec::eval::ActualCoverage ac = tec::eval::actual_coverage(ts, runs.front(), runs.front().radius());
      track_info = ts.summary;
      track_info["file"] = track;
      track_info["actual_coverage"] = {{"epsilon_p", ac.epsilon_p}, {"virtual_epsilon_p", ac.virtual_epsilon_p},
                                       {"total_variation_to_virtual", ac.difference}};
      // One quantity over the log's time against its bound (a flat line; none when NaN).
      const double sample_dt = ts.t.size() > 1 ? ts.t[1] - ts.t[0] : 1.0;
      const Eigen::VectorXd none = Eigen::VectorXd::Zero(ts.t.size());
      const auto against = [&](const std::string& file, const char* key, const std::string& label, const Eigen::VectorXd& v,
                               const std::string& bound_label, double bound, const std::string& ylabel, const std::string& heading) {
        if (file.empty()) return;
        std::vector<tec::eval::LineSet> sets{{label, {}, v, none}};
        if (std::isfinite(bound)) sets.push_back({bound_label, {}, Eigen::VectorXd::Constant(ts.t.size(), bound), none});
        tec::eval::plot_metric(outputs.open(file), sets, sample_dt, ylabel, heading, fig);
        track_info[key] = file;
      };
      against(track_plot, "plot", "contact force", ts.force, "f_d", ts.desired_force, "normal force (N)", "the sponge's contact force");
      against(track_axis_plot, "axis_plot", "tool axis", ts.axis_angle_deg, "3 degrees", 3.0, "angle to the surface normal (deg)",
              "the tool axis against the normal at the contact");
      const double r_a = runs.front().radius();
      against(track_distance_plot, "distance_plot", "contact to agent", ts.distance * 1000, "r_a", r_a * 1000, "distance (mm)",
              "the sponge's contact against the agent");
    } else if (!track_plot.empty() || !track_axis_plot.empty() || !track_distance_plot.empty()) {
      tec::fail(tec::Exit::usage, "", "--track-plot, --track-axis-plot and --track-distance-plot need --track LOG.h5");
    }
    tool.mark("output");
    auto& s = tool.summary();
    if (!track_info.is_null()) s["track"] = track_info;
    s["metric"] = metric;
    s["runs"] = nlohmann::json::array();
    for (std::size_t i = 0; i < runs.size(); ++i) {
      nlohmann::json j = {{"file", runs[i].path}, {"steps", runs[i].steps}, {"agents", runs[i].agents},
                          {"max_stored_difference", metrics[i].max_stored_difference}};
      for (const auto& [k, v] : metrics[i].scalars) j[k] = v;
      s["runs"].push_back(j);
    }
    s["groups"] = nlohmann::json::array();
    for (std::size_t g = 0; g < groups.size(); ++g) {
      const tec::eval::Stats& st = stats[g];
      const Eigen::Index last = st.mean.size() - 1;
      nlohmann::json j = {{"key", groups[g].key}, {"label", groups[g].label()}, {"n", st.n}, {"steps", st.mean.size()},
                          {"final", {{"mean", st.mean[last]}, {"std", st.std[last]}, {"median", st.median[last]},
                                     {"q1", st.q1[last]}, {"q3", st.q3[last]}}}};
      for (long t : at_steps) {
        if (t > last) tec::fail(tec::Exit::usage, "", "--at " + std::to_string(t) + ": group " + groups[g].label() + " has " + std::to_string(last + 1) + " steps");
        j["at"][std::to_string(t)] = {{"mean", st.mean[t]}, {"std", st.std[t]}, {"median", st.median[t]}, {"q1", st.q1[t]}, {"q3", st.q3[t]}};
      }
      // The run scalars over the group; an unreached goal's +inf is null in JSON.
      const auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
      for (const auto& [name, q] : rows[g].scalars)
        j["scalars"][name] = {{"median", number(q.median)}, {"q1", number(q.q1)}, {"q3", number(q.q3)}, {"mean", number(q.mean)}};
      if (mo.goal > 0) j["goal_reached"] = rows[g].goal_reached;
      s["groups"].push_back(j);
    }
    if (!render_info.is_null()) s["render"] = render_info;
    if (!plot.empty()) s["plot"] = plot;
    if (!plot.empty() || !box.empty()) s["figures"] = figures;
    if (!box.empty()) s["box"] = box;
    if (!csv.empty()) s["csv"] = csv;
    if (!table.empty()) s["table"] = table;
    if (mo.goal > 0) s["goal"] = {{"metric", mo.goal_metric}, {"value", mo.goal}};
    outputs.commit();
  });
}
