// tec-cover: the paper's virtual coverage agents on a captured surface; streams the
// trajectory, the surface normals the controller tracks, and the coverage metric.
#include <iostream>

#include "tec/cli/progress.hpp"
#include "tec/cli/tool.hpp"
#include "tec/core/error.hpp"
#include "tec/coverage/cover_h5.hpp"
#include "tec/io/atomic.hpp"
#include "tec/io/cloud_io.hpp"
#include "tec/io/derive.hpp"
#include "tec/target/build.hpp"
#include "tec/target/target_h5.hpp"

namespace {

std::vector<Eigen::Vector3d> read_starts(const std::string& path, const std::string& which) {
  const Eigen::VectorXd x = tec::target::read_text_column(path, "x"), y = tec::target::read_text_column(path, "y"),
                        z = tec::target::read_text_column(path, "z");
  std::vector<Eigen::Vector3d> all;
  for (Eigen::Index i = 0; i < x.size(); ++i) all.emplace_back(x[i], y[i], z[i]);
  if (which == "all") return all;
  std::vector<Eigen::Vector3d> out;
  std::string item;
  for (std::size_t k = 0; k <= which.size(); ++k) {
    if (k < which.size() && which[k] != ',') {
      item += which[k];
      continue;
    }
    char* end = nullptr;
    const long i = std::strtol(item.c_str(), &end, 10);
    if (item.empty() || *end || i < 0) tec::fail(tec::Exit::usage, "", "--start-index '" + which + "': want I, I,J,... or all");
    if (i >= long(all.size()))
      tec::fail(tec::Exit::usage, path, "has " + std::to_string(all.size()) + " starts, no index " + std::to_string(i));
    out.push_back(all[std::size_t(i)]);
    item.clear();
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  tec::cli::Tool tool("tec-cover", "Tactile ergodic coverage: virtual agents on the surface, the paper's loop");
  std::string input, output, target_file, starts_file, start_index = "0", ply, preset = "paper";
  std::string footprint = "cga", heat = "spectral", gradient = "agent", dynamics = "second", drive = "unit", alpha = "auto";
  std::vector<std::string> start;
  tec::coverage::Options o;
  double voxel = 0;
  long snapshot_every = 0;
  bool naive = false, ascii = false, lean = false;
  auto& app = tool.app();
  app.add_option("input", input, "HDF5 with points, /laplacian, /eigs and /target (tec-laplace, tec-eigs, tec-target; '-' = stdin)")
      ->required()->type_name("FILE");
  tool.add_output(output, "HDF5 output: everything the input holds, plus /cover ('-' = stdout)");
  app.add_option("--target", target_file, "Take /target/p from this file instead")->type_name("FILE");
  app.add_option("--start", start, "Agent start X,Y,Z (m); repeat for several agents")->type_name("X,Y,Z");
  app.add_option("--starts", starts_file, "CSV of starts with header x,y,z (the paper's *.starts.csv)")->type_name("FILE");
  app.add_option("--start-index", start_index, "Which rows of --starts: I, I,J,... or all")->capture_default_str();
  app.add_option("--preset", preset, "paper (defaults) | notebook (the authors' published settings)")->capture_default_str();
  app.add_option("--voxel", voxel, "Voxel size (m) the notebook preset's lengths are in (default: h)")->check(tec::cli::positive());
  app.add_option("--radius", o.radius, "Agent radius r_a (m; default 5 h)")->check(tec::cli::positive());
  app.add_option("--min-neighbors", o.min_neighbors, "Fewer within r_a: the nearest this many")->check(CLI::Range(10, 100000))->capture_default_str();
  app.add_option("--footprint", footprint, "cga (eq. 37) | disk | gaussian | rbf (the published code's)")->capture_default_str();
  app.add_option("--falloff", o.falloff, "epsilon of the CGA footprint exp(-eps^2 r^2)")->check(tec::cli::non_negative())->capture_default_str();
  std::string controller = "diffusion";
  app.add_option("--controller", controller, "diffusion (the paper: the diffusion potential's gradient) | smc (spectral multiscale coverage on the eigenbasis) | greedy | random (baselines)")
      ->capture_default_str();
  std::string tag;
  app.add_option("--tag", tag, "A label stored with the run (/cover attribute tag): what a study groups by (tec-eval --group-by tag)")
      ->type_name("TEXT");
  app.add_option("--lookahead", o.lookahead, "--controller greedy: radius searched for the largest source (m; default 5 r_a)")
      ->check(tec::cli::non_negative());
  tool.add_seed(1);
  app.add_option("--smc-s", o.smc_s, "--controller smc: weights (1 + lambda_k)^(-s)")->check(tec::cli::positive())->capture_default_str();
  app.add_option("--heat", heat, "spectral (eq. 28) | implicit (backward Euler) | memory (the published code)")->capture_default_str();
  app.add_option("--alpha", alpha, "tau = alpha h^2: a number, a schedule STEP:ALPHA,... (e.g. 0:100,300:10), or auto (alpha = KAPPA (r_a/h)^2)")->capture_default_str();
  app.add_option("--kappa", o.auto_kappa, "--alpha auto: tau = KAPPA r_a^2")->check(tec::cli::positive())->capture_default_str();
  app.add_option("--modes", o.modes, "Eigenpairs used (0 = all the file has)")->check(tec::cli::non_negative())->capture_default_str();
  app.add_option("--gradient", gradient, "agent (cubic fit at the agent) | nearest-unit (the published code)")->capture_default_str();
  app.add_option("--degree", o.degree, "Degree of the polynomial fit for the gradient (eq. 41: 3)")
      ->check(CLI::Range(1, 3))->capture_default_str();
  app.add_option("--dynamics", dynamics, "second (acceleration) | first (velocity) order agent")->capture_default_str();
  app.add_option("--drive", drive, "unit (a_max along the gradient) | gain (gain x gradient) | heat (unit gradient x u at the nearest point); clipped to a_max")->capture_default_str();
  app.add_option("--gain", o.gain, "--drive gain: acceleration per unit gradient")->check(tec::cli::positive())->capture_default_str();
  app.add_option("--v-max", o.v_max, "Speed limit (m/step; default h)")->check(tec::cli::positive());
  app.add_option("--a-max", o.a_max, "Acceleration limit (m/step^2; default h)")->check(tec::cli::positive());
  app.add_option("--dt", o.dt, "Seconds per step")->check(tec::cli::positive())->capture_default_str();
  app.add_option("--steps", o.steps, "Steps to run")->check(tec::cli::positive())->capture_default_str();
  app.add_option("--until-epsilon", o.until_epsilon, "Stop once epsilon_t is at or below this")->check(tec::cli::non_negative());
  app.add_flag("--lean", lean, "Leave the input's /eigs and /laplacian (but its mass M) out of the output: sweeps on large clouds");
  app.add_flag("--naive", naive, "Project the source from scratch every step (O(N n_M)) instead of incrementally");
  app.add_option("--refresh-every", o.refresh_every, "Incremental sums recomputed every this many steps (default max(1000, N/10))")
      ->check(tec::cli::positive());
  app.add_option("--dirt-removal", o.dirt_removal, "Dirt model: fraction of the dirt under the footprint removed per step")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--pause", o.pause, "Dirt model: re-measure the target as the remaining dirt every this many steps")
      ->check(tec::cli::positive());
  app.add_option("--max-start-distance", o.max_start_distance, "A start farther from the surface fails (default 10 r_a)")
      ->check(tec::cli::positive());
  app.add_option("--snapshot-every", snapshot_every, "Store c and u every this many steps in /cover/snapshots")
      ->check(tec::cli::positive());
  app.add_option("--ply", ply, "Also write the cloud with scalar_coverage, scalar_potential, scalar_source, scalar_target")
      ->type_name("FILE");
  app.add_flag("--ascii", ascii, "Text PLY for --ply");
  tool.watch_output(ply);
  return tool.run(argc, argv, [&] {
    using namespace tec::coverage;
    if (preset != "paper" && preset != "notebook") tec::fail(tec::Exit::usage, "", "--preset must be paper or notebook, not '" + preset + "'");
    const auto choose = [](const std::string& v, const std::string& what, std::initializer_list<const char*> names) {
      int i = 0;
      for (const char* n : names) {
        if (v == n) return i;
        ++i;
      }
      tec::fail(tec::Exit::usage, "", "unknown " + what + " '" + v + "'");
    };
    const auto given = [&](const char* name) { return app.count(name) > 0; };
    if (preset == "notebook") {  // overridden by what the command line gives
      if (!given("--alpha")) alpha = "100";
      if (!given("--modes")) o.modes = 200;
      if (!given("--heat")) heat = "memory";
      if (!given("--gradient")) gradient = "nearest-unit";
      if (!given("--steps")) o.steps = 500;
      if (!given("--footprint")) footprint = "rbf";
      if (!given("--drive")) drive = "heat";
      // The published fit is cubic in name, but in unscaled metres the pseudo-inverse's cutoff
      // drops its higher terms: in effect a plane through the values.
      if (!given("--degree")) o.degree = 1;
    }
    o.footprint = Footprint(choose(footprint, "--footprint", {"cga", "disk", "gaussian", "rbf"}));
    o.heat = Heat(choose(heat, "--heat", {"spectral", "implicit", "memory"}));
    o.controller = Controller(choose(controller, "--controller", {"diffusion", "smc", "greedy", "random"}));
    o.seed = tool.seed();
    o.gradient = Gradient(choose(gradient, "--gradient", {"agent", "nearest-unit"}));
    o.second_order = choose(dynamics, "--dynamics", {"second", "first"}) == 0;
    o.drive = Drive(choose(drive, "--drive", {"unit", "gain", "heat"}));
    o.alpha = parse_alpha(alpha);
    o.incremental = !naive;
    if (start.empty() == starts_file.empty()) tec::fail(tec::Exit::usage, "", "give the start(s): --start X,Y,Z (repeatable) or --starts FILE");
    std::vector<Eigen::Vector3d> starts;
    for (const std::string& s : start) {
      const std::vector<double> v = tec::target::parse_numbers(s, 3, "--start");
      starts.emplace_back(v[0], v[1], v[2]);
    }
    if (!starts_file.empty()) starts = read_starts(starts_file, start_index);
    tec::io::require_h5_name(output, tool.name());
    tec::io::AtomicOutput out(output);
    tec::io::PlySideOutput ply_out(ply);
    tec::io::DerivedH5 derived(input, out, false, lean ? std::vector<std::string>{"/eigs", "/laplacian"} : std::vector<std::string>{});
    if (!derived.from_hdf5()) tec::fail(tec::Exit::data, tec::display_input(input), "is not HDF5: run tec-laplace, tec-eigs and tec-target first");
    const std::string name = tec::display_input(input);
    std::unique_ptr<tec::h5::File> tfile;
    if (!target_file.empty()) tfile = std::make_unique<tec::h5::File>(tec::h5::File::open(target_file));
    const std::unique_ptr<Loaded> L =
        tec::with_file(name, [&] { return load_problem(derived.source(), tfile.get(), o.heat == Heat::implicit); });
    const Problem& pr = L->problem;
    if (lean) derived.file().write_vector("/laplacian/M", pr.M);  // the metrics' mass weights
    if (preset == "notebook") {
      const double vox = voxel > 0 ? voxel : pr.h;
      if (!given("--radius")) o.radius = 2.5 * vox;
      if (!given("--v-max")) o.v_max = vox;
      if (!given("--a-max")) o.a_max = 2 * vox;
    }
    tool.mark("read");
    tec::cli::Progress progress(tool.interactive(), "tec-cover", std::size_t(o.steps));
    CoverWriter writer(derived.file(), starts.size(), std::size_t(pr.p.size()), snapshot_every > 0);
    double eps0 = -1;
    const Result r = tec::with_file(name, [&] {
      return run_coverage(
          pr, starts, o,
          [&](const StepRecord& rec) {
            if (eps0 < 0) eps0 = rec.epsilon;
            writer.step(rec, eps0);
            if (rec.t % 64 == 0) progress.update(std::size_t(rec.t));
          },
          [&](long t, const Eigen::VectorXd& c, const Eigen::VectorXd& u) { writer.snapshot(t, c, u); }, snapshot_every);
    });
    tool.mark("cover");
    for (const std::string& w : r.warnings)
      if (!tool.quiet()) std::cerr << "tec-cover: warning: " << name << ": " << w << "\n";
    const double radius = o.radius > 0 ? o.radius : 5 * pr.h;
    const double alpha0 = o.alpha.empty() ? o.auto_kappa * (radius / pr.h) * (radius / pr.h) : alpha_at(o.alpha, 0);
    nlohmann::json attrs = {{"dt", o.dt}, {"agent_radius", radius}, {"alpha", alpha}, {"alpha_at_start", alpha0}, {"h", pr.h}, {"heat", heat},
                            {"footprint", footprint}, {"agents", std::int64_t(starts.size())}, {"steps", std::int64_t(r.steps)},
                            {"falloff", o.falloff}, {"min_neighbors", std::int64_t(o.min_neighbors)},
                            {"modes", std::int64_t(o.modes > 0 ? o.modes : L->phi.cols())}, {"dirt_removal", o.dirt_removal},
                            {"pause", std::int64_t(o.pause)}, {"preset", preset}, {"controller", controller},
                            {"epsilon", "||max(p - c_t, 0)||_2 / sum(p)"}};
    if (!tag.empty()) attrs["tag"] = tag;  // only when given: untagged runs keep their bytes
    writer.finish(r, attrs);
    if (ply_out) {
      tec::Cloud v = derived.cloud();
      v.set_field("coverage", r.c);
      v.set_field("potential", r.u);
      v.set_field("source", r.s);
      v.set_field("target", pr.p);
      tool.stamp(v);
      ply_out.write(v, ascii);
    }
    derived.commit(tool.history_line(), tool.provenance());
    if (ply_out) ply_out.commit();
    tool.mark("write");
    auto& s = tool.summary();
    s["output"] = output;
    s["points"] = pr.p.size();
    s["controller"] = controller;
    if (!tag.empty()) s["tag"] = tag;
    if (r.smc_metric >= 0) s["smc_metric"] = r.smc_metric;
    if (o.heat != Heat::implicit) s["modes"] = o.modes > 0 ? o.modes : L->phi.cols();  // eigenpairs used
    s["agents"] = starts.size();
    s["steps"] = r.steps;
    s["h"] = pr.h;
    s["agent_radius"] = radius;
    s["epsilon0"] = r.epsilon0;
    s["epsilon"] = r.epsilon;
    s["epsilon_normalized"] = r.epsilon0 > 0 ? r.epsilon / r.epsilon0 : 0.0;
    s["incremental"] = o.incremental && o.heat != Heat::implicit;
    s["max_incremental_drift"] = r.max_incremental_drift;
    s["remeasures"] = r.remeasures;
    s["edge_stops"] = r.edge_stops;
    s["warnings"] = r.warnings;
    const double cover_s = tool.summary()["timings"].value("cover_s", 0.0);
    s["us_per_step"] = r.steps > 0 ? 1e6 * cover_s / double(r.steps) : 0.0;
    // The loop alone, without the setup and the implicit step's factorization: what one more
    // step costs (the paper's Fig. 5).
    s["timings"]["setup_s"] = r.setup_s;
    s["us_per_step_loop"] = r.steps > 0 ? 1e6 * (cover_s - r.setup_s - r.factorize_s) / double(r.steps) : 0.0;
    if (o.heat == Heat::implicit) {
      // The implicit step's preprocessing (the paper's Fig. 4) apart from its per-step cost (Fig. 5).
      s["timings"]["factorize_s"] = r.factorize_s;
      s["factorizations"] = r.factorizations;
      s["us_per_step_after_factorization"] = r.steps > 0 ? 1e6 * (cover_s - r.factorize_s) / double(r.steps) : 0.0;
    }
  });
}
