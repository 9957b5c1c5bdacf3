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

}  // namespace

void run_reach_command(ReachCommand& c, RunContext& ctx) {
  check(c);
  Chain chain = arm_of(c);
  if (!chain.notes.empty()) ctx.warn("", chain.notes);
  const std::string name = display_input(c.input);
  Progress progress = ctx.progress();
  progress.stage("read");
  Cloud cloud = io::read_cloud(c.input);
  if (!cloud.has_normals()) {
    cloud.normals = estimate_normals(cloud.points);
    ctx.warn(c.input, {"has no normals: estimated (the least principal axis of 16 neighbours, oriented consistently from the "
                       "most level point turned to +z of the cloud's frame); give a cloud with normals if the sides come out wrong"});
  }
  const Eigen::VectorXd p = with_file(c.input, [&] { return target_of(c.input); });
  if (p.size() && p.size() != cloud.size()) fail(Exit::data, name, "/target/p has " + std::to_string(p.size()) + " values for " + std::to_string(cloud.size()) + " points");
  const Eigen::Isometry3d pose = c.object_pose.empty() ? object_in_front(cloud.points, cloud.normals.colwise().mean().transpose())
                                                        : parse_offset(c.object_pose);
  Points P(cloud.points.rows(), 3), N(cloud.points.rows(), 3);
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    P.row(i) = (pose * Eigen::Vector3d(cloud.points.row(i).transpose())).transpose();
    N.row(i) = (pose.linear() * Eigen::Vector3d(cloud.normals.row(i).transpose())).transpose();
  }
  ctx.mark("read");
  ReachOptions o = c.o;
  o.tilt = c.tilt_deg * M_PI / 180, o.table = !c.no_table, o.cloud = !c.no_cloud, o.seed = ctx.seed();
  o.best = best_manipulability(chain, o.seed);
  progress.stage("reach", std::uint64_t(P.rows()));
  const double t0 = ctx.elapsed();
  const ReachResult r = reach_cloud(chain, P, N, o, [&](double f) { progress.update(std::uint64_t(f * double(P.rows()))); });
  const double seconds = ctx.elapsed() - t0;
  ctx.mark("reach");
  const auto n = std::size_t(P.rows());
  Eigen::VectorXd reachable(P.rows()), tilt(P.rows()), w(P.rows()), margin(P.rows()), reason(P.rows());
  long count = 0, reasons[5] = {0, 0, 0, 0, 0};
  double mass = 0, mass_in = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const PointReach& q = r.points[i];
    const auto k = Eigen::Index(i);
    reachable[k] = q.reachable, tilt[k] = q.tilt, w[k] = q.manipulability, margin[k] = q.margin, reason[k] = q.failed_on;
    count += q.reachable;
    ++reasons[q.failed_on];
    if (p.size()) mass += p[k], mass_in += q.reachable ? p[k] : 0.0;
  }
  cloud.set_field("reachable", reachable);
  cloud.set_field("reach_tilt", tilt);
  cloud.set_field("reach_manipulability", w);
  cloud.set_field("reach_margin", margin);
  cloud.set_field("reach_reason", reason);
  ctx.stamp(cloud);
  io::WriteOptions wo;
  wo.ascii = c.ascii;
  io::write_cloud(c.output, cloud, wo);
  ctx.mark("write");
  auto& s = ctx.summary();
  s["output"] = c.output;
  s["points"] = n;
  s["reachable"] = count;
  s["reachable_share"] = n ? double(count) / double(n) : 0.0;
  s["target_mass_reachable"] = p.size() && mass > 0 ? nlohmann::json(mass_in / mass) : nlohmann::json(nullptr);
  s["unreachable"] = {{"no_ik", reasons[no_ik]}, {"singular", reasons[singular]}, {"collision", reasons[collision]}};
  s["from_neighbour"] = r.from_neighbour;
  s["points_per_second"] = seconds > 0 ? double(n) / seconds : 0.0;
  s["settings"] = {{"robot", c.robot},
                   {"base", c.base},
                   {"tip", c.tip},
                   {"tool", c.tool},
                   {"object_pose", pose_text(pose)},
                   {"tilt_deg", c.tilt_deg},
                   {"margin", o.margin},
                   {"manipulability", o.manipulability},
                   {"best_manipulability", o.best},
                   {"clearance", o.clearance},
                   {"contact_zone", o.contact_zone},
                   {"table", o.table ? nlohmann::json(o.table_z) : nlohmann::json(nullptr)},
                   {"cloud_checked", o.cloud},
                   {"restarts", o.restarts},
                   {"brute_force", o.brute_force},
                   {"seed", o.seed}};
  std::string what = display_output(c.output) + ": " + std::to_string(count) + " of " + std::to_string(n) + " points in reach (" +
                     format_significant(100.0 * double(count) / double(std::max<std::size_t>(n, 1)), 3) + " %)";
  if (p.size() && mass > 0) what += ", " + format_significant(100 * mass_in / mass, 3) + " % of the target's mass";
  ctx.done(what);
}

}  // namespace tec::commands
