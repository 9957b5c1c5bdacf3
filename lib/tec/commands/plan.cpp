#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>

#include "tec/commands/context.hpp"
#include "tec/commands/track.hpp"
#include "tec/core/error.hpp"
#include "tec/core/strings.hpp"
#include "tec/io/atomic.hpp"
#include "tec/io/cloud_io.hpp"
#include "tec/io/h5.hpp"
#include "tec/robot/simulate.hpp"
#include "tec/target/build.hpp"

namespace tec::commands {

namespace {

using namespace robot;

std::vector<double> accelerations(const std::string& spec, int dof) {
  if (spec.empty()) return {};
  const std::size_t count = std::size_t(std::count(spec.begin(), spec.end(), ',')) + 1;
  if (count != 1 && count != std::size_t(dof))
    fail(Exit::usage, "", "--acceleration: one limit for every joint, or " + std::to_string(dof) + " (one per joint), not " + std::to_string(count));
  const std::vector<double> a = target::parse_numbers(spec, count, "--acceleration");
  for (double v : a)
    if (!(v > 0)) fail(Exit::usage, "", "--acceleration: every limit must be positive");
  return a;
}

// t, q1..qn, dq1..dqn, the tool's position and quaternion, the segment: one row per sample.
std::string plan_csv(const Plan& p) {
  std::ostringstream o;
  o << "t";
  for (Eigen::Index j = 0; j < p.q.cols(); ++j) o << ",q" << j + 1;
  for (Eigen::Index j = 0; j < p.q.cols(); ++j) o << ",dq" << j + 1;
  o << ",x,y,z,qx,qy,qz,qw,segment\n";
  for (Eigen::Index k = 0; k < p.q.rows(); ++k) {
    o << format_double(p.t[k]);
    for (Eigen::Index j = 0; j < p.q.cols(); ++j) o << "," << format_double(p.q(k, j));
    for (Eigen::Index j = 0; j < p.q.cols(); ++j) o << "," << format_double(p.dq(k, j));
    for (int j = 0; j < 7; ++j) o << "," << format_double(p.tool(k, j));
    o << "," << int(p.segment[std::size_t(k)]) << "\n";
  }
  return o.str();
}

}  // namespace

void run_plan_command(PlanCommand& c, RunContext& ctx) {
  if (!c.arm.empty() && !shipped_arm(c.arm, c.robot, c.base, c.tip))
    fail(Exit::usage, "", "--arm must be panda or ur5e, not '" + c.arm + "' (or give --robot URDF --base LINK --tip LINK)");
  if (!(c.po.approach >= 0 && std::isfinite(c.po.approach))) fail(Exit::usage, "", "--approach must be non-negative");
  if (!(c.po.velocity_scale > 0 && c.po.velocity_scale <= 1)) fail(Exit::usage, "", "--velocity-scale must be in (0, 1]");
  if (!(c.po.max_jump > 0)) fail(Exit::usage, "", "--max-jump must be positive");
  if (c.timing == "run") c.po.timing = PlanOptions::Timing::run;
  else if (c.timing == "fastest") c.po.timing = PlanOptions::Timing::fastest;
  else fail(Exit::usage, "", "--timing must be run or fastest, not '" + c.timing + "'");
  io::require_h5_name(c.output, ctx.name());
  Chain chain = load_urdf(c.robot, c.base, c.tip);
  if (!chain.notes.empty()) ctx.warn("", chain.notes);
  if (c.tool.empty()) c.tool = kDefaultToolOffset;
  chain.tool = parse_offset(c.tool);
  c.po.acceleration = accelerations(c.acceleration, chain.dof());
  io::AtomicOutput out(c.output);
  const h5::File cf = h5::File::open(c.cover);
  CoverLines lines = with_file(c.cover, [&] { return read_cover_lines(cf, c.agent); });
  const Points cloud = with_file(c.cover, [&] { return io::read_cloud_h5(cf).points; });
  // Placed as simulate places it: by the run's own normals.
  const Eigen::Isometry3d pose = c.object_pose.empty() ? object_in_front(cloud, lines.normal.colwise().mean().transpose())
                                                        : parse_offset(c.object_pose);
  // The tool's axis from the surface the tool presses (simulate's own fit), not the run's
  // per-step normals: on a capture those jitter by degrees, and so would the wrist.
  const double r_a = cf.has_attr("/cover", "agent_radius") ? cf.attr("/cover", "agent_radius").get<double>() : 0.01;
  const double fit_radius = c.surface_radius > 0 ? c.surface_radius : 2 * r_a;
  if (c.normals == "surface") fit_line_normals(lines, cloud, fit_radius);
  place_lines(lines, pose);
  ctx.mark("read");
  c.ro.seed = ctx.seed();
  c.ro.margin = c.po.margin;
  c.ro.cloud = !c.no_cloud, c.ro.table = !c.no_table;
  const Points object = placed(cloud, pose);
  const Plan p = with_file(c.cover, [&] { return plan_path(chain, lines, c.po, c.ro, &object); });
  ctx.mark("plan");
  std::unique_ptr<io::AtomicOutput> csv;
  if (!c.csv.empty()) csv = std::make_unique<io::AtomicOutput>(c.csv), csv->write(plan_csv(p));
  ctx.write_h5(out, [&](h5::File& f) {
    write_plan(f, p);
    f.set_attr("/plan", "robot", c.robot);
    f.set_attr("/plan", "tool", c.tool);
    f.set_attr("/plan", "object_pose", pose_text(pose));
  });
  ctx.commit(c.output, out);
  if (csv) csv->commit();
  long counts[4] = {0, 0, 0, 0};
  for (std::uint8_t s : p.segment) ++counts[s];
  auto& s = ctx.summary();
  s["samples"] = p.t.size();
  s["duration_s"] = p.t.size() ? p.t[p.t.size() - 1] : 0.0;
  s["segments"] = {{"approach", counts[0]}, {"contact", counts[1]}, {"transit", counts[2]}, {"retreat", counts[3]}};
  s["worst_position_m"] = p.worst_position;
  s["worst_angle_deg"] = p.worst_angle * 180 / M_PI;
  s["least_manipulability"] = p.least_manipulability;
  s["branches"] = {{"tried", p.branches_tried}, {"complete", p.branches_complete}};
  s["timing"] = c.timing;
  if (c.po.timing == PlanOptions::Timing::run) s["slowdown"] = p.slowdown;
  s["settings"] = {{"robot", c.robot}, {"tool", c.tool}, {"object_pose", pose_text(pose)}, {"approach", c.po.approach},
                   {"velocity_scale", c.po.velocity_scale}, {"acceleration", c.po.acceleration.empty() ? nlohmann::json(10.0) : nlohmann::json(c.po.acceleration)},
                   {"margin", c.po.margin}, {"max_jump", c.po.max_jump}, {"agent", c.agent}, {"normals", c.normals}, {"cloud", c.ro.cloud}, {"table", c.ro.table},
                   {"clearance", c.ro.clearance}, {"manipulability", c.ro.manipulability},
                   {"surface_radius", c.normals == "surface" ? nlohmann::json(fit_radius) : nlohmann::json(nullptr)}};
  ctx.done(display_output(c.output) + ": " + std::to_string(p.t.size()) + " samples over " + format_significant(s["duration_s"].get<double>(), 3) +
           " s, the tool within " + format_significant(p.worst_position * 1000, 2) + " mm of the path");
}

}  // namespace tec::commands
