#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

#include "tec/commands/context.hpp"
#include "tec/commands/progress.hpp"
#include "tec/commands/track.hpp"
#include "tec/core/error.hpp"
#include "tec/core/strings.hpp"
#include "tec/geometry/normals.hpp"
#include "tec/io/cloud_io.hpp"
#include "tec/io/h5.hpp"
#include "tec/target/build.hpp"

namespace tec::commands {

namespace {

using namespace robot;

// The arm the command names: a shipped one by --arm, else the URDF with its links.
Chain arm_of(ReachCommand& c) {
  if (!c.arm.empty() && !shipped_arm(c.arm, c.robot, c.base, c.tip))
    fail(Exit::usage, "", "--arm must be panda or ur5e, not '" + c.arm + "' (or give --robot URDF --base LINK --tip LINK)");
  Chain chain = load_urdf(c.robot, c.base, c.tip);
  if (c.tool.empty()) c.tool = kDefaultToolOffset;
  chain.tool = parse_offset(c.tool);
  return chain;
}

void check(const ReachCommand& c) {
  const auto bad = [](const std::string& what) { fail(Exit::usage, "", what); };
  if (!(c.tilt_deg >= 0 && c.tilt_deg < 90)) bad("--tilt must be in [0, 90) degrees");
  if (!(c.o.margin >= 0 && std::isfinite(c.o.margin))) bad("--margin must be non-negative");
  if (!(c.o.manipulability >= 0 && c.o.manipulability < 1)) bad("--manipulability must be a share in [0, 1) of the arm's best");
  if (!(c.o.clearance >= 0 && std::isfinite(c.o.clearance))) bad("--clearance must be non-negative");
  if (!(c.o.contact_zone >= 0 && std::isfinite(c.o.contact_zone))) bad("--contact-zone must be non-negative");
  if (!std::isfinite(c.o.table_z)) bad("--table-height must be finite");
  if (c.o.restarts < 1 || c.o.restarts > 1000) bad("--restarts must be between 1 and 1000");
  if (c.o.brute_force < 0 || c.o.brute_force > 100000) bad("--brute-force must be between 0 and 100000");
}

// The target's mass per point when the input holds one (tec-target's /target/p), else empty.
Eigen::VectorXd target_of(const std::string& input) {
  const auto ends = [&](const std::string& x) { return input.size() >= x.size() && input.compare(input.size() - x.size(), x.size(), x) == 0; };
  if (!ends(".h5") && !ends(".hdf5")) return {};
  const h5::File f = h5::File::open(input);
  return f.has("/target/p") ? f.read_vector("/target/p") : Eigen::VectorXd();
}

// The sweep's options as the command's flags and the run's seed set them, the arm's best
// manipulability measured (reach and place alike).
ReachOptions in_effect(const ReachCommand& c, const Chain& chain, const RunContext& ctx) {
  ReachOptions o = c.o;
  o.tilt = c.tilt_deg * M_PI / 180, o.table = !c.no_table, o.cloud = !c.no_cloud, o.seed = ctx.seed();
  o.best = best_manipulability(chain, o.seed);
  return o;
}

// The cloud as read (normals estimated when it has none), its target's mass, and the same
// points and normals placed in the base frame.
struct Placed {
  Cloud cloud;
  Eigen::VectorXd p;
  Eigen::Isometry3d pose;
  Points P, N;
};

Placed place(const ReachCommand& c, RunContext& ctx) {
  const std::string name = display_input(c.input);
  Placed w;
  w.cloud = io::read_cloud(c.input);
  if (!w.cloud.has_normals()) {
    w.cloud.normals = estimate_normals(w.cloud.points);
    ctx.warn(c.input, {"has no normals: estimated (the least principal axis of 16 neighbours, oriented consistently from the "
                       "most level point turned to +z of the cloud's frame); give a cloud with normals if the sides come out wrong"});
  }
  w.p = with_file(c.input, [&] { return target_of(c.input); });
  if (w.p.size() && w.p.size() != w.cloud.size())
    fail(Exit::data, name, "/target/p has " + std::to_string(w.p.size()) + " values for " + std::to_string(w.cloud.size()) + " points");
  w.pose = c.object_pose.empty() ? object_in_front(w.cloud.points, w.cloud.normals.colwise().mean().transpose()) : parse_offset(c.object_pose);
  w.P = placed(w.cloud.points, w.pose), w.N = turned(w.cloud.normals, w.pose);
  return w;
}

// The per-point fields onto the cloud; the counts into the summary; the line saying what it did.
void report(const ReachCommand& c, const ReachOptions& o, Placed& w, const ReachResult& r, double seconds, RunContext& ctx) {
  const Eigen::Index n = w.P.rows();
  Eigen::VectorXd reachable(n), tilt(n), manip(n), margin(n), reason(n);
  long count = 0, reasons[5] = {0, 0, 0, 0, 0};
  double mass = 0, mass_in = 0;
  for (Eigen::Index k = 0; k < n; ++k) {
    const PointReach& q = r.points[std::size_t(k)];
    reachable[k] = q.reachable, tilt[k] = q.tilt, manip[k] = q.manipulability, margin[k] = q.margin, reason[k] = q.failed_on;
    count += q.reachable;
    ++reasons[q.failed_on];
    if (w.p.size()) mass += w.p[k], mass_in += q.reachable ? w.p[k] : 0.0;
  }
  w.cloud.set_field("reachable", reachable);
  w.cloud.set_field("reach_tilt", tilt);
  w.cloud.set_field("reach_manipulability", manip);
  w.cloud.set_field("reach_margin", margin);
  w.cloud.set_field("reach_reason", reason);
  auto& s = ctx.summary();
  s["output"] = c.output;
  s["points"] = n;
  s["reachable"] = count;
  s["reachable_share"] = n ? double(count) / double(n) : 0.0;
  s["target_mass_reachable"] = w.p.size() && mass > 0 ? nlohmann::json(mass_in / mass) : nlohmann::json(nullptr);
  s["unreachable"] = {{"no_ik", reasons[no_ik]}, {"singular", reasons[singular]}, {"collision", reasons[collision]}};
  s["from_neighbour"] = r.from_neighbour;
  s["points_per_second"] = seconds > 0 ? double(n) / seconds : 0.0;
  s["settings"] = {{"robot", c.robot}, {"base", c.base}, {"tip", c.tip}, {"tool", c.tool}, {"object_pose", pose_text(w.pose)},
                   {"tilt_deg", c.tilt_deg}, {"margin", o.margin}, {"manipulability", o.manipulability},
                   {"best_manipulability", o.best}, {"clearance", o.clearance}, {"contact_zone", o.contact_zone},
                   {"table", o.table ? nlohmann::json(o.table_z) : nlohmann::json(nullptr)}, {"cloud_checked", o.cloud},
                   {"restarts", o.restarts}, {"brute_force", o.brute_force}, {"seed", o.seed}};
  std::string what = display_output(c.output) + ": " + std::to_string(count) + " of " + std::to_string(n) + " points in reach (" +
                     format_significant(100.0 * double(count) / double(std::max<Eigen::Index>(n, 1)), 3) + " %)";
  if (w.p.size() && mass > 0) what += ", " + format_significant(100 * mass_in / mass, 3) + " % of the target's mass";
  ctx.done(what);
}

}  // namespace

void run_reach_command(ReachCommand& c, RunContext& ctx) {
  check(c);
  Chain chain = arm_of(c);
  if (!chain.notes.empty()) ctx.warn("", chain.notes);
  Progress progress = ctx.progress();
  progress.stage("read");
  Placed w = place(c, ctx);
  ctx.mark("read");
  const ReachOptions o = in_effect(c, chain, ctx);
  const auto n = std::uint64_t(w.P.rows());
  progress.stage("reach", n);
  const double t0 = ctx.elapsed();
  const ReachResult r = reach_cloud(chain, w.P, w.N, o, [&](double f) { progress.update(std::uint64_t(f * double(n))); });
  const double seconds = ctx.elapsed() - t0;
  ctx.mark("reach");
  report(c, o, w, r, seconds, ctx);
  ctx.stamp(w.cloud);
  io::WriteOptions wo;
  wo.ascii = c.ascii;
  io::write_cloud(c.output, w.cloud, wo);
  ctx.mark("write");
}

namespace {

// "A,B" with A ≤ B, finite, for --x and --y.
std::pair<double, double> range_of(const std::string& spec, const char* option) {
  const std::vector<double> v = target::parse_numbers(spec, 2, option);
  if (!(v[0] <= v[1])) fail(Exit::usage, "", std::string(option) + " " + spec + ": want MIN,MAX with MIN <= MAX");
  return {v[0], v[1]};
}

// The setups' fields on the whole cloud: reachable at the best pose, and per point the first
// setup that reaches it (1, 2, …; 0 none); the exact shares of the target's mass they reach.
std::vector<double> setup_fields(const Chain& chain, const ReachOptions& o, const robot::PlaceResult& pr, Placed& w) {
  const Eigen::Index n = w.cloud.points.rows();
  Eigen::VectorXd setup = Eigen::VectorXd::Zero(n), best = Eigen::VectorXd::Zero(n);
  std::vector<double> shares;
  const double total = w.p.size() ? w.p.sum() : double(n);
  double reached = 0;
  for (std::size_t s = 0; s < pr.setups.size(); ++s) {
    const Eigen::Isometry3d& T = pr.tried[pr.setups[s]].pose;
    const ReachResult r = reach_cloud(chain, placed(w.cloud.points, T), turned(w.cloud.normals, T), o);
    for (Eigen::Index i = 0; i < n; ++i) {
      if (!r.points[std::size_t(i)].reachable) continue;
      if (s == 0) best[i] = 1;
      if (setup[i] == 0) setup[i] = double(s + 1), reached += w.p.size() ? w.p[i] : 1.0;
    }
    shares.push_back(total > 0 ? std::min(1.0, reached / total) : 0.0);
  }
  w.cloud.set_field("reachable_best", best);
  w.cloud.set_field("setup", setup);
  return shares;
}

}  // namespace

void run_place_command(PlaceCommand& c, RunContext& ctx) {
  ReachCommand& rc = c.reach;
  check(rc);
  const auto [x0, x1] = range_of(c.x, "--x");
  const auto [y0, y1] = range_of(c.y, "--y");
  c.po.x0 = x0, c.po.x1 = x1, c.po.y0 = y0, c.po.y1 = y1;
  if (!(c.po.step > 0)) fail(Exit::usage, "", "--step must be positive");
  if (c.po.yaws < 1 || c.po.yaws > 360) fail(Exit::usage, "", "--yaws must be between 1 and 360");
  if (c.po.max_points < 1) fail(Exit::usage, "", "--max-points must be at least 1");
  if (!(c.po.cover > 0 && c.po.cover <= 1)) fail(Exit::usage, "", "--cover must be a share in (0, 1]");
  if ((x1 - x0) / c.po.step * (y1 - y0) / c.po.step * c.po.yaws > 1e6) fail(Exit::usage, "", "the grid has more than a million poses: a coarser --step");
  Chain chain = arm_of(rc);
  if (!chain.notes.empty()) ctx.warn("", chain.notes);
  Progress progress = ctx.progress();
  progress.stage("read");
  Placed w = place(rc, ctx);
  ctx.mark("read");
  const ReachOptions o = in_effect(rc, chain, ctx);
  progress.stage("search");
  const robot::PlaceResult pr = place_object(chain, w.cloud.points, w.cloud.normals, w.p, w.pose, o, c.po,
                                             [&](double f) { progress.fraction(f); });
  ctx.mark("search");
  progress.stage("setups");
  const std::vector<double> shares = setup_fields(chain, o, pr, w);
  ctx.mark("setups");
  ctx.stamp(w.cloud);
  io::WriteOptions wo;
  wo.ascii = rc.ascii;
  io::write_cloud(rc.output, w.cloud, wo);
  ctx.mark("write");
  auto& s = ctx.summary();
  s["output"] = rc.output;
  s["poses_tried"] = pr.tried.size();
  s["points_evaluated"] = pr.evaluated.size();
  s["best"] = {{"pose", pose_text(pr.tried[pr.best].pose)}, {"share", pr.tried[pr.best].share},
               {"share_all_points", shares.empty() ? 0.0 : shares[0]}};
  nlohmann::json setups = nlohmann::json::array();
  for (std::size_t k = 0; k < pr.setups.size(); ++k)
    setups.push_back({{"pose", pose_text(pr.tried[pr.setups[k]].pose)}, {"adds", pr.setup_adds[k]}, {"share_all_points", shares[k]}});
  s["setups"] = setups;
  s["reachable_by_some_pose"] = pr.any;
  s["settings"] = {{"robot", rc.robot}, {"tool", rc.tool}, {"orientation", pose_text(w.pose)}, {"x", {x0, x1}}, {"y", {y0, y1}},
                   {"step", c.po.step}, {"yaws", c.po.yaws}, {"max_points", c.po.max_points}, {"cover", c.po.cover},
                   {"tilt_deg", rc.tilt_deg}, {"margin", o.margin}, {"manipulability", o.manipulability}, {"seed", o.seed}};
  const double best_share = shares.empty() ? 0.0 : shares[0];
  ctx.done(display_output(rc.output) + ": the best of " + std::to_string(pr.tried.size()) + " poses reaches " +
           format_significant(100 * best_share, 3) + " % of the target" +
           (pr.setups.size() > 1 ? ", " + std::to_string(pr.setups.size()) + " setups " + format_significant(100 * shares.back(), 3) + " %"
                                 : std::string()));
}

}  // namespace tec::commands
