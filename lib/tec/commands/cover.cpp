#include "tec/commands/cover.hpp"

#include <sys/statvfs.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "tec/commands/progress.hpp"
#include "tec/commands/context.hpp"
#include "tec/commands/units.hpp"
#include "tec/core/lengths.hpp"
#include "tec/core/error.hpp"
#include "tec/core/strings.hpp"
#include "tec/coverage/cover_h5.hpp"
#include "tec/io/atomic.hpp"
#include "tec/io/cloud_io.hpp"
#include "tec/io/derive.hpp"
#include "tec/target/build.hpp"
#include "tec/target/target_h5.hpp"

namespace tec::commands {
using namespace coverage;

namespace {

std::vector<Eigen::Vector3d> read_starts(const std::string& path, const std::string& which) {
  const Eigen::VectorXd x = target::read_text_column(path, "x"), y = target::read_text_column(path, "y"),
                        z = target::read_text_column(path, "z");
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
    if (item.empty() || *end || i < 0) fail(Exit::usage, "", "--start-index '" + which + "': want I, I,J,... or all");
    if (i >= long(all.size())) fail(Exit::usage, path, "has " + std::to_string(all.size()) + " starts, no index " + std::to_string(i));
    out.push_back(all[std::size_t(i)]);
    item.clear();
  }
  return out;
}

int choose(const std::string& v, const std::string& what, std::initializer_list<const char*> names) {
  int i = 0;
  std::string list;
  for (const char* n : names) {
    if (v == n) return i;
    list += (i ? ", " : "") + std::string(n);
    ++i;
  }
  fail(Exit::usage, "", "unknown " + what + " '" + v + "' (want " + list + ")");
}

const char* const kControllers[] = {"diffusion", "smc", "greedy", "random", "multiscale"};
const char* const kEdges[] = {"slide", "stop", "none"};

double radius_of(const Options& o, const Problem& pr) { return o.radius > 0 ? o.radius : 5 * pr.h; }

}  // namespace

const std::vector<std::string>& preset_names() {
  static const std::vector<std::string> names{"default", "tec-0.1", "notebook"};
  return names;
}

std::vector<std::string> apply_preset(CoverCommand& c, const std::function<bool(const std::string&)>& given) {
  if (c.resolved) return c.notes;
  std::vector<std::string>& warnings = c.notes;
  if (c.preset == "paper") {
    warnings.push_back("--preset paper is tec 0.1's name for the defaults: use --preset default (or tec-0.1 for tec 0.1's)");
    c.preset = "default";
  }
  const auto set = [&](const char* option, std::string& value, const char* v) {
    if (!given(option)) value = v;
  };
  if (c.preset == "tec-0.1") {
    set("--controller", c.controller, "diffusion");
    set("--edge", c.edge, "stop");
    set("--transit", c.transit, "off");
    if (!given("--kappa")) c.o.auto_kappa = 0.6;
  } else if (c.preset == "notebook") {
    set("--controller", c.controller, "diffusion");
    set("--edge", c.edge, "none");  // the published loop has no edge rule
    set("--transit", c.transit, "off");  // nor transits
    set("--alpha", c.alpha, "100");
    set("--heat", c.heat, "memory");
    set("--gradient", c.gradient, "published");
    set("--tangent", c.tangent, "published");
    set("--footprint", c.footprint, "rbf");
    set("--drive", c.drive, "unit");
    set("--step-rule", c.step_rule, "published");
    if (!given("--modes")) c.o.modes = 200;
    if (!given("--steps")) c.o.steps = 500;
    // Their lengths in voxels (2.5 voxels, 1 voxel/step, 2 voxels/step²); the voxel is h unless given.
    const auto voxels = [&](double n) { return c.voxel > 0 ? format_double(n * c.voxel) : format_double(n) + "h"; };
    if (c.radius.empty()) c.radius = voxels(2.5);
    if (c.v_max.empty()) c.v_max = voxels(1);
    if (c.a_max.empty()) c.a_max = voxels(2);
  } else if (c.preset != "default") {
    fail(Exit::usage, "", "--preset must be default, tec-0.1 or notebook, not '" + c.preset + "'");
  }
  // The multiscale ladder diffuses in the eigenbasis: with another heat the default controller
  // is the paper's (one diffusion time).
  if (!given("--controller") && c.heat != "spectral") c.controller = "diffusion";
  Options& o = c.o;
  o.footprint = Footprint(choose(c.footprint, "--footprint", {"cga", "disk", "gaussian", "rbf"}));
  o.heat = Heat(choose(c.heat, "--heat", {"spectral", "implicit", "memory"}));
  o.controller = Controller(choose(c.controller, "--controller", {kControllers[0], kControllers[1], kControllers[2], kControllers[3], kControllers[4]}));
  o.edge = Edge(choose(c.edge, "--edge", {kEdges[0], kEdges[1], kEdges[2]}));
  o.gradient = Gradient(choose(c.gradient, "--gradient", {"agent", "nearest-unit", "published"}));
  o.tangent = Tangent(choose(c.tangent, "--tangent", {"cga", "published"}));
  o.second_order = choose(c.dynamics, "--dynamics", {"second", "first"}) == 0;
  o.step_rule = StepRule(choose(c.step_rule, "--step-rule", {"limited", "published"}));
  if (o.step_rule == StepRule::published && o.second_order)
    warnings.push_back("--step-rule published (the authors' update x + v dt + a dt^2/2): a step may move up to --v-max + --a-max/2");
  o.drive = Drive(choose(c.drive, "--drive", {"unit", "gain", "heat"}));
  o.transit = Transit(choose(c.transit, "--transit", {"on", "off"}));
  if (!(o.transit_depletion > 0 && o.transit_depletion <= 1)) fail(Exit::usage, "", "--transit-depletion must be in (0, 1]");
  if (!(o.transit_shortcut >= 0 && o.transit_shortcut <= 1)) fail(Exit::usage, "", "--transit-shortcut must be in [0, 1]");
  o.alpha = parse_alpha(c.alpha);
  o.incremental = !c.naive;
  const Options defaults;
  if (o.controller != Controller::multiscale &&
      (o.scale_ratio != defaults.scale_ratio || o.scale_levels != defaults.scale_levels || o.noise_ratio != defaults.noise_ratio ||
       o.depletion != defaults.depletion))
    warnings.push_back("--scale-ratio, --scale-levels, --noise-ratio and --depletion steer --controller multiscale only: ignored");
  if (c.radius.empty()) c.radius = "5h";
  if (c.v_max.empty()) c.v_max = "1h";
  if (c.a_max.empty()) c.a_max = "1h";
  c.resolved = true;
  return warnings;
}

nlohmann::json effective_parameters(CoverCommand& c, const std::function<bool(const std::string&)>& given) {
  apply_preset(c, given);
  return {{"preset", c.preset}, {"controller", c.controller}, {"edge", c.edge},        {"heat", c.heat},
          {"footprint", c.footprint}, {"gradient", c.gradient}, {"tangent", c.tangent}, {"dynamics", c.dynamics},
          {"drive", c.drive},         {"alpha", c.alpha},       {"kappa", c.o.auto_kappa}, {"modes", c.o.modes},
          {"step-rule", c.step_rule}, {"transit", c.transit},
          {"steps", c.o.steps},       {"degree", c.o.degree},   {"radius", c.radius},    {"v-max", c.v_max},
          {"a-max", c.a_max}};
}

double parse_length(const std::string& spec, const std::string& option, double h, double r) {
  const auto bad = [&] {
    fail(Exit::usage, "", option + " '" + spec + "': want a positive length in metres, or spacings (4h)" +
                              (r > 0 ? ", or agent radii (0.4r)" : ""));
  };
  if (spec.empty()) bad();
  double unit = 1;
  std::string number = spec;
  if (spec.back() == 'h') unit = h, number.pop_back();
  else if (spec.back() == 'r' && r > 0) unit = r, number.pop_back();
  char* end = nullptr;
  const double v = std::strtod(number.c_str(), &end);
  if (number.empty() || *end || !(v > 0) || !std::isfinite(v)) bad();
  return v * unit;
}

// A length typed in millimetres (--radius 7.5) covers the cloud at once, one in metres on a cloud
// in millimetres touches no point: both stop here, before the run (tec-formats(5), LENGTHS).
void check_lengths(const CoverCommand& c, const CloudScale& scale, const std::string& name, std::vector<std::string>& notes) {
  const Options& o = c.o;
  with_file(name, [&] {
    check_length("--radius", o.radius, scale, kFootprintLength, notes);
    check_length("--v-max", o.v_max, scale, kStepLength, notes);
    check_length("--a-max", o.a_max, scale, kStepLength, notes);
    check_length("--voxel", c.voxel, scale, kVoxelLength, notes);
    check_length("--clearance", o.clearance, scale, kFootprintLength, notes);
    check_length("--transit-speed", o.transit_speed, scale, kStepLength, notes);
    if (o.lookahead > 0) check_length("--lookahead", o.lookahead, {0, scale.extent}, kStepLength, notes);
  });
}

void resolve_lengths(CoverCommand& c, double h) {
  Options& o = c.o;
  o.radius = parse_length(c.radius, "--radius", h);
  o.v_max = parse_length(c.v_max, "--v-max", h, o.radius);
  o.a_max = parse_length(c.a_max, "--a-max", h, o.radius);
  if (!c.clearance.empty()) o.clearance = parse_length(c.clearance, "--clearance", h, o.radius);
  if (!c.transit_speed.empty()) o.transit_speed = parse_length(c.transit_speed, "--transit-speed", h, o.radius);
}

nlohmann::json settings_json(const CoverCommand& c, const Problem& pr, const Result& r) {
  const Options& o = c.o;
  const double radius = radius_of(o, pr);
  const double v_max = o.v_max > 0 ? o.v_max : pr.h, a_max = o.a_max > 0 ? o.a_max : pr.h;
  const double alpha0 = o.alpha.empty() ? o.auto_kappa * (radius / pr.h) * (radius / pr.h) : alpha_at(o.alpha, 0);
  nlohmann::json s = {{"preset", c.preset},
                      {"controller", kControllers[int(o.controller)]},
                      {"edge", kEdges[int(o.edge)]},
                      {"heat", c.heat},
                      {"footprint", c.footprint},
                      {"falloff", o.falloff},
                      {"gradient", c.gradient},
                      {"tangent", c.tangent},
                      {"degree", o.degree},
                      {"dynamics", c.dynamics},
                      {"drive", c.drive},
                      {"step_rule", c.step_rule},
                      {"alpha", c.alpha},
                      {"alpha_at_start", alpha0},
                      {"tau_at_start", alpha0 * pr.h * pr.h},
                      {"agent_radius", radius},
                      {"min_neighbors", o.min_neighbors},
                      {"v_max", v_max},
                      {"a_max", a_max},
                      {"dt", o.dt},
                      {"steps", o.steps},
                      {"stall_window", stall_window_of(o, radius, v_max)},
                      {"transit", o.transit == Transit::on ? "on" : "off"}};
  if (o.transit == Transit::on) {
    s["clearance"] = o.clearance > 0 ? o.clearance : radius;
    s["transit_speed"] = o.transit_speed > 0 ? o.transit_speed : v_max;
    s["transit_depletion"] = o.transit_depletion;
    s["transit_shortcut"] = o.transit_shortcut;
  }
  if (o.alpha.empty()) s["kappa"] = o.auto_kappa;
  if (o.drive == Drive::gain) s["gain"] = o.gain;
  if (o.controller == Controller::smc) s["smc_s"] = o.smc_s;
  if (o.controller == Controller::greedy) s["lookahead"] = o.lookahead > 0 ? o.lookahead : 5 * radius;
  if (o.controller == Controller::random) s["seed"] = o.seed;
  if (o.controller == Controller::multiscale) {
    s["scale_ratio"] = o.scale_ratio;
    s["noise_ratio"] = o.noise_ratio;
    s["scale_taus"] = r.scale_taus;
  }
  return s;
}

namespace {

// Bytes the run will write: per agent and step the trajectory, velocity, projection, normal
// (3 doubles each) and a few scalars; per snapshot c and u over the points. An over-estimate
// by design: it guards against --steps 2147483648, not a close call.
double expected_output_bytes(long steps, std::size_t agents, std::size_t points, long snapshot_every) {
  const double per_step = 128.0 * double(agents) + 32.0;
  const double snapshots = snapshot_every > 0 ? std::ceil(double(steps) / double(snapshot_every)) : 0.0;
  return double(steps) * per_step + snapshots * double(points) * 16.0;
}

std::string gigabytes(double bytes) {
  char buf[32];
  if (bytes >= 1e9) std::snprintf(buf, sizeof buf, "%.1f GB", bytes / 1e9);
  else std::snprintf(buf, sizeof buf, "%.1f MB", bytes / 1e6);
  return buf;
}

// A run whose output cannot fit is refused before it starts (it would otherwise run for hours
// and then fail with 74).
void check_output_room(const std::string& output, double bytes) {
  if (output == "-") return;  // stdout: the reader's business
  const auto slash = output.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : slash == 0 ? "/" : output.substr(0, slash);
  struct statvfs fs {};
  if (::statvfs(dir.c_str(), &fs) != 0) return;
  const double free_bytes = double(fs.f_bavail) * double(fs.f_frsize);
  if (bytes > free_bytes)
    fail(Exit::cant_create, output, "the run would write about " + gigabytes(bytes) + " and the disk has " +
                                        gigabytes(free_bytes) + " free (fewer --steps, or a larger --snapshot-every)");
}

// The starts given (--start, or rows of --starts); the step count checked.
std::vector<Eigen::Vector3d> starts_of(const CoverCommand& c) {
  if (c.start.empty() == c.starts_file.empty()) fail(Exit::usage, "", "give the start(s): --start X,Y,Z (repeatable) or --starts FILE");
  std::vector<Eigen::Vector3d> starts;
  for (const std::string& s : c.start) {
    const std::vector<double> v = target::parse_numbers(s, 3, "--start");
    starts.emplace_back(v[0], v[1], v[2]);
  }
  if (!c.starts_file.empty()) starts = read_starts(c.starts_file, c.start_index);
  // 10⁹ steps are days of running at a microsecond each: beyond it is a typo.
  if (c.o.steps > 1000000000L) fail(Exit::usage, "", "--steps " + std::to_string(c.o.steps) + " is more than 10⁹");
  return starts;
}

// The run's attributes on /cover: what a reader needs to interpret it, and the settings in effect.
nlohmann::json cover_attributes(const CoverCommand& c, const Problem& pr, const Result& r, const nlohmann::json& settings,
                                Eigen::Index modes_in_file, std::size_t agents) {
  const Options& o = c.o;
  nlohmann::json attrs = {{"dt", o.dt}, {"agent_radius", radius_of(o, pr)}, {"alpha", c.alpha}, {"alpha_at_start", settings["alpha_at_start"]},
                          {"h", pr.h}, {"heat", c.heat}, {"footprint", c.footprint}, {"agents", std::int64_t(agents)},
                          {"steps", std::int64_t(r.steps)}, {"falloff", o.falloff}, {"min_neighbors", std::int64_t(o.min_neighbors)},
                          {"modes", std::int64_t(o.modes > 0 ? o.modes : modes_in_file)}, {"dirt_removal", o.dirt_removal},
                          {"pause", std::int64_t(o.pause)}, {"preset", c.preset}, {"controller", settings["controller"]},
                          {"edge", settings["edge"]}, {"edge_stops", std::int64_t(r.edge_stops)},
                          {"edge_contacts", std::int64_t(r.edge_contacts)}, {"stalls", std::int64_t(r.stalls)},
                          {"transit", o.transit == Transit::on ? "on" : "off"}, {"transits", std::int64_t(r.transits)},
                          {"glides", std::int64_t(r.glides)},
                          {"epsilon", "||max(p - c_t, 0)||_2 / sum(p)"}};
  if (o.controller == Controller::multiscale) attrs["scale_taus"] = nlohmann::json(r.scale_taus).dump();
  if (!c.tag.empty()) attrs["tag"] = c.tag;  // only when given: untagged runs keep their bytes
  return attrs;
}

// The surface's pieces (at the tool's scale) and parts (what an agent slides within), the
// target on each, and the transits between them.
void summarize_parts(const Options& o, const Problem& pr, const Result& r, double agent_steps, nlohmann::json& s) {
  const auto count = [](const std::vector<std::int32_t>& of) { return of.empty() ? 0 : *std::max_element(of.begin(), of.end()) + 1; };
  const int parts = count(r.part);
  std::vector<double> mass(std::size_t(parts), 0.0), left(std::size_t(parts), 0.0);
  std::vector<std::size_t> points(std::size_t(parts), 0);
  for (std::size_t i = 0; i < r.part.size(); ++i) {
    const auto k = std::size_t(r.part[i]);
    mass[k] += pr.p[Eigen::Index(i)], ++points[k];
    left[k] += r.remaining.size() ? r.remaining[Eigen::Index(i)] : 0.0;
  }
  nlohmann::json list = nlohmann::json::array();
  int reachable = 0;
  for (int k = 0; k < parts; ++k) {
    reachable += r.part_reachable[std::size_t(k)];
    // The largest twenty, and any other that holds target.
    if (k >= 20 && !(mass[std::size_t(k)] > 0)) continue;
    list.push_back({{"points", points[std::size_t(k)]}, {"target_mass", mass[std::size_t(k)]},
                    {"target_left", left[std::size_t(k)]}, {"reachable", bool(r.part_reachable[std::size_t(k)])}});
  }
  s["pieces"] = {{"count", count(r.piece)}, {"join", 2 * radius_of(o, pr)}};
  s["parts"] = {{"count", parts}, {"reachable", reachable}, {"unreachable_target_mass", r.unreachable_mass}, {"list", list}};
  s["transits"] = {{"count", r.transits},
                   {"glides", r.glides},
                   {"shortcuts", r.shortcuts},
                   {"steps", r.transit_steps},
                   {"share", agent_steps > 0 ? double(r.transit_steps) / agent_steps : 0.0},
                   {"time_s", double(r.transit_steps) * o.dt},
                   {"length_m", r.transit_length},
                   {"min_clearance_m", std::isfinite(r.transit_min_clearance) ? nlohmann::json(r.transit_min_clearance) : nlohmann::json(nullptr)}};
}

// The summary's figures of the run: ε, edges, stalls, the multiscale shares, the cost per step.
void summarize(const CoverCommand& c, const Problem& pr, const Result& r, Eigen::Index modes_in_file, std::size_t agents,
               nlohmann::json& s) {
  const Options& o = c.o;
  s["points"] = pr.p.size();
  if (!c.tag.empty()) s["tag"] = c.tag;
  if (r.smc_metric >= 0) s["smc_metric"] = r.smc_metric;
  if (o.heat != Heat::implicit) s["modes"] = o.modes > 0 ? o.modes : modes_in_file;  // eigenpairs used
  s["agents"] = agents;
  s["steps"] = r.steps;
  s["h"] = pr.h;
  s["agent_radius"] = radius_of(o, pr);
  s["epsilon0"] = r.epsilon0;
  s["epsilon"] = r.epsilon;
  s["epsilon_normalized"] = r.epsilon0 > 0 ? r.epsilon / r.epsilon0 : 0.0;
  s["incremental"] = o.incremental && o.heat != Heat::implicit;
  s["max_incremental_drift"] = r.max_incremental_drift;
  s["remeasures"] = r.remeasures;
  const double agent_steps = double(r.steps) * double(agents);
  s["edge_stops"] = r.edge_stops;
  s["edge_contacts"] = r.edge_contacts;
  s["edge_stop_share"] = agent_steps > 0 ? double(r.edge_stops) / agent_steps : 0.0;
  s["crease_share"] = agent_steps > 0 ? double(r.crease_steps) / agent_steps : 0.0;
  s["stalls"] = r.stalls;
  s["stall_steps"] = r.stall_steps;
  if (o.controller == Controller::multiscale) {
    nlohmann::json share = nlohmann::json::array();
    for (long k : r.scale_steps) share.push_back(agent_steps > 0 ? double(k) / agent_steps : 0.0);
    s["scale_share"] = share;  // of agent-steps steered by each level, finest first
    s["goal_share"] = agent_steps > 0 ? double(r.goal_steps) / agent_steps : 0.0;
    s["exact_share"] = agent_steps > 0 ? double(r.exact_steps) / agent_steps : 0.0;
  }
  summarize_parts(o, pr, r, agent_steps, s);
  const double cover_s = s["timings"].value("cover_s", 0.0);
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
}

}  // namespace

void run_cover_command(CoverCommand& c, RunContext& ctx, const std::function<bool(const std::string&)>& given) {
  std::vector<std::string> notes = apply_preset(c, given);  // (once: the tool may have resolved them for --print-config)
  Options& o = c.o;
  o.seed = ctx.seed();
  const std::vector<Eigen::Vector3d> starts = starts_of(c);
  io::require_h5_name(c.output, ctx.name());
  io::AtomicOutput out(c.output);
  io::PlySideOutput ply_out(c.ply);
  io::DerivedH5 derived(c.input, out, false, c.lean ? std::vector<std::string>{"/eigs", "/laplacian"} : std::vector<std::string>{});
  const std::string name = display_input(c.input);
  if (!derived.from_hdf5()) fail(Exit::data, name, "is not HDF5: run tec-laplace, tec-eigs and tec-target first");
  std::unique_ptr<h5::File> tfile;
  if (!c.target_file.empty()) tfile = std::make_unique<h5::File>(h5::File::open(c.target_file));
  const std::unique_ptr<Loaded> L = with_file(name, [&] { return load_problem(derived.source(), tfile.get()); });
  const Problem& pr = L->problem;
  if (c.lean) derived.file().write_vector("/laplacian/M", pr.M);  // the metrics' mass weights
  resolve_lengths(c, pr.h);
  check_lengths(c, {pr.h, extent(*pr.points)}, name, notes);
  // Before the run, which may be long: a mistyped option can be stopped.
  ctx.warn(name, notes);
  ctx.mark("read");
  Progress progress = ctx.progress();
  progress.stage("steps", std::uint64_t(o.steps));
  check_output_room(c.output, expected_output_bytes(o.steps, starts.size(), std::size_t(pr.p.size()), c.snapshot_every));
  CoverWriter writer(derived.file(), starts.size(), std::size_t(pr.p.size()), c.snapshot_every > 0, o.controller == Controller::multiscale,
                     o.dt);
  double eps0 = -1;
  const Result r = with_file(name, [&] {
    return run_coverage(
        pr, starts, o,
        [&](const StepRecord& rec) {
          if (eps0 < 0) eps0 = rec.epsilon;
          writer.step(rec, eps0);
          if (rec.t % 64 == 0) progress.update(std::uint64_t(rec.t));
        },
        [&](long t, const Eigen::VectorXd& cv, const Eigen::VectorXd& u) { writer.snapshot(t, cv, u); }, c.snapshot_every);
  });
  ctx.mark("cover");
  progress.update(std::uint64_t(r.steps));
  progress.stage("write");
  ctx.warn(name, r.warnings);
  notes.insert(notes.end(), r.warnings.begin(), r.warnings.end());
  const nlohmann::json settings = settings_json(c, pr, r);
  writer.finish(r, cover_attributes(c, pr, r, settings, L->phi.cols(), starts.size()));
  if (ply_out) {
    Cloud v = derived.cloud();
    v.set_field("coverage", r.c);
    v.set_field("potential", r.u);
    v.set_field("source", r.s);
    v.set_field("target", pr.p);
    ctx.stamp(v);
    ply_out.write(v, c.ascii);
  }
  ctx.commit(c.output, derived, &ply_out);
  auto& s = ctx.summary();
  s["controller"] = settings["controller"];
  s["settings"] = settings;
  s["warnings"] = notes;
  summarize(c, pr, r, L->phi.cols(), starts.size(), s);
  if (L->reach_left_out >= 0)  // the target was kept where the arm reaches (tec-target --reach)
    s["reach"] = {{"target_mass_left_out", L->reach_left_out}, {"epsilon_achievable", L->epsilon_achievable}};
  const long flights = r.transits + r.glides;
  ctx.done(display_output(c.output) + ": " + std::to_string(r.steps) + " steps, ε/ε₀ " +
           format_significant(s["epsilon_normalized"].get<double>(), 2) + ", " + std::to_string(starts.size()) +
           (starts.size() == 1 ? " agent" : " agents sharing one coverage") +
           (flights > 0 ? ", " + std::to_string(flights) + (flights == 1 ? " transit" : " transits") : std::string()) +
           (r.shortcuts > 0 ? " (" + std::to_string(r.shortcuts) + (r.shortcuts == 1 ? " a shortcut)" : " shortcuts)") : std::string()));
}

}  // namespace tec::commands
