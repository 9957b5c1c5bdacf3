#include "tec/commands/track.hpp"

#include <memory>
#include <optional>

#include "tec/commands/context.hpp"
#include "tec/core/error.hpp"
#include "tec/core/strings.hpp"
#include "tec/io/atomic.hpp"
#include "tec/io/bytes.hpp"
#include "tec/io/cloud_io.hpp"
#include "tec/io/format.hpp"
#include "tec/target/build.hpp"

namespace tec::commands {
using namespace robot;

std::string pose_text(const Eigen::Isometry3d& P) {
  const Eigen::Vector3d t = P.translation();
  // URDF's roll, pitch, yaw (R = Rz(yaw) Ry(pitch) Rx(roll)) with the pitch in [−π/2, π/2]:
  // Eigen's eulerAngles may give (π, π, yaw + π) for a turn about z alone.
  const Eigen::Matrix3d& R = P.linear();
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const Eigen::Vector3d rpy = std::abs(R(2, 0)) < 1 - 1e-12 ? Eigen::Vector3d(std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0)))
                                                            : Eigen::Vector3d(0, pitch, std::atan2(-R(0, 1), R(1, 1)));
  std::string s;
  for (double v : {t.x(), t.y(), t.z(), rpy.x(), rpy.y(), rpy.z()}) s += (s.empty() ? "" : ",") + format_double(v);
  return s;
}

namespace {

Vector6 six(const std::string& spec, const char* option) {
  const std::vector<double> v = target::parse_numbers(spec, 6, option);
  return Eigen::Map<const Vector6>(v.data());
}

void apply_gains(Gains& g, const std::string& K, const std::string& D) {
  if (!K.empty()) g.K = six(K, "--stiffness");
  if (!D.empty()) g.D = six(D, "--damping");
}

// Seconds per unit of a log's time column ("s", "ms", "us", "ns"); fails with usage otherwise.
double seconds_per(const std::string& unit) {
  if (unit == "s") return 1;
  if (unit == "ms") return 1e-3;
  if (unit == "us") return 1e-6;
  if (unit == "ns") return 1e-9;
  fail(Exit::usage, "", "--time-unit must be s, ms, us or ns, not '" + unit + "'");
}

LineBy line_by(const std::string& name) {
  const char* const names[] = {"auto", "follow", "time", "index", "log"};
  for (int i = 0; i < 5; ++i)
    if (name == names[i]) return LineBy(i);
  fail(Exit::usage, "", "--line-by must be auto, follow, time, index or log, not '" + name + "'");
}

// What a replay's figures say is wrong with its inputs: a line far from the tool (the object
// pose), torques at their limits, the cloud taken to be in the base frame by default.
std::vector<std::string> replay_warnings(const ReplayResult& r, const CoverLines* lines, const std::string& pose_from) {
  const bool lines_used = lines && r.summary["alignment"]["line_by"] != "log";
  std::vector<std::string> w;
  const double far = std::max(0.01, lines ? 2 * lines->agent_radius : 0.0);
  const double rms = r.summary["distance_error_m"]["rms"].get<double>();
  if (rms > far)
    w.push_back("the tool is " + format_significant(rms, 3) + " m (RMS) from the target lines, more than " + format_significant(far, 3) +
                " m: the coverage run is not where the log's arm worked (--object-pose; README: where the object pose comes from)");
  const double saturated = r.summary["saturation_share"].get<double>();
  if (saturated > 0.05)
    w.push_back("the torques are at their limits on " + format_significant(100 * saturated, 3) + " % of the samples (more than 5 %)");
  if (lines_used && pose_from == "identity")
    w.push_back("no --object-pose and none in the log: the coverage run's cloud is taken to be in the robot's base frame");
  return w;
}

}  // namespace

// A log written by simulate or tec-bag records its tool offset: the default for replaying it.
// Sets c.tool and says where it came from (option, log, default).
std::string resolve_tool_offset(ReplayCommand& c) {
  if (!c.tool.empty()) return "option";
  if (io::detect_input_format(c.log, io::read_head(c.log, 512)) == io::Format::hdf5) {
    const h5::File lf = h5::File::open(c.log);
    if (lf.has("/track") && lf.has_attr("/track", "tool")) {
      const std::optional<std::string> t = lf.attr_string("/track", "tool");
      if (!t) fail(Exit::data, c.log, "/track attribute tool is not text (X,Y,Z[,R,P,Y])");
      c.tool = *t;
      return "log";
    }
  }
  c.tool = kDefaultToolOffset;
  return "default";
}

// "rep.h5: 33269 samples replayed, lines by log, torques 0 N·m RMS from the applied[, 2 warnings]".
std::string replay_outcome(const ReplayCommand& c, const Log& log, const ReplayResult& r, const std::vector<std::string>& warnings) {
  std::string what = display_output(c.output) + ": " + std::to_string(log.t.size()) + " samples replayed, lines by " +
                     r.summary["alignment"]["line_by"].get<std::string>();
  if (r.summary.contains("rms_difference_to_applied_nm"))
    what += ", torques " + format_significant(r.summary["rms_difference_to_applied_nm"].get<double>(), 2) + " N·m RMS from the applied";
  if (!warnings.empty()) what += ", " + std::to_string(warnings.size()) + (warnings.size() == 1 ? " warning" : " warnings");
  return what;
}

void run_replay_command(ReplayCommand& c, RunContext& ctx) {
  apply_gains(c.gains, c.stiffness, c.damping);
  ReplayOptions ro;
  ro.by = line_by(c.line_by);
  ro.contact_threshold = c.contact_threshold;
  ro.settle = c.settle;
  if ((ro.by != LineBy::log && ro.by != LineBy::automatic) && c.cover.empty())
    fail(Exit::usage, "", "--cover FILE gives the target lines (or --line-by log)");
  const double unit = seconds_per(c.time_unit);
  if (!c.arm.empty() && !shipped_arm(c.arm, c.robot, c.base, c.tip))
    fail(Exit::usage, "", "--arm must be panda or ur5e, not '" + c.arm + "' (or give --robot URDF --base LINK --tip LINK)");
  io::require_h5_name(c.output, ctx.name());
  io::AtomicOutput out(c.output);
  Chain chain = load_urdf(c.robot, c.base, c.tip);
  const std::string tool_from = resolve_tool_offset(c);
  chain.tool = parse_offset(c.tool);
  const Log log = read_log(c.log, chain.dof(), unit);
  // The coverage run's lines are in the cloud's frame; the arm needs them in its base frame.
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  std::string pose_from = "identity";
  if (!c.object_pose.empty()) {
    pose = parse_offset(c.object_pose);
    pose_from = "option";
  } else if (log.object_pose) {
    pose = *log.object_pose;
    pose_from = "log";
  }
  std::unique_ptr<CoverLines> lines;
  if (!c.cover.empty()) {
    const h5::File cf = h5::File::open(c.cover);
    lines = std::make_unique<CoverLines>(with_file(c.cover, [&] { return read_cover_lines(cf, c.agent); }));
    place_lines(*lines, pose);
    // Following the run, the arm met the surface simulate fits (a simulated log without its
    // lines replays as it ran): the lines' directions from that fit, the cloud where the pose puts it.
    const bool log_has_lines = log.line_point.rows() == log.t.size() && log.t.size() > 0;
    const bool follows = ro.by == LineBy::follow || (ro.by == LineBy::automatic && !log_has_lines);
    if (follows && c.line_normals == "surface") {
      const Points cloud = placed(with_file(c.cover, [&] { return io::read_cloud_h5(cf).points; }), pose);
      const double r_a = lines->agent_radius > 0 ? lines->agent_radius : 0.01;
      fit_line_normals(*lines, cloud, c.surface_radius > 0 ? c.surface_radius : 2 * r_a);
    }
  }
  ctx.mark("read");
  ContactController controller(chain, c.gains, chain.effort_limits(), c.torque_rate);
  const ReplayResult r = replay(log, controller, lines.get(), ro);
  ctx.mark("replay");
  const std::vector<std::string> warnings = replay_warnings(r, lines.get(), pose_from);
  ctx.warn(c.log, warnings);
  ctx.write_h5(out, [&](h5::File& f) {
    write_replay(f, log, r);
    f.set_attr("/track", "robot", c.robot);
    f.set_attr("/track", "base", c.base);
    f.set_attr("/track", "tip", c.tip);
    f.set_attr("/track", "force", c.gains.force);
    if (lines) write_object_pose(f, pose);  // the pose in effect, over the log's own
  });
  ctx.commit(c.output, out);
  auto& s = ctx.summary();
  for (const auto& [k, v] : r.summary.items()) s[k] = v;
  s["joints"] = chain.dof();
  s["warnings"] = warnings;
  s["settings"] = {{"tool", c.tool},
                   {"tool_from", tool_from},
                   {"object_pose", pose_text(pose)},
                   {"object_pose_from", lines && r.summary["alignment"]["line_by"] != "log" ? pose_from : "unused (the log's own lines)"},
                   {"time_unit", c.time_unit},
                   {"line_by", c.line_by},
                   {"settle", c.settle},
                   {"line_normals", c.line_normals}};
  ctx.done(replay_outcome(c, log, r, warnings));
}

namespace {

// The plan simulate follows (base frame); its tool and object pose are the command's defaults.
robot::Plan plan_to_follow(SimulateCommand& c) {
  const h5::File pf = h5::File::open(c.plan);
  robot::Plan p = with_file(c.plan, [&] { return read_plan(pf); });
  if (c.tool.empty() && pf.has_attr("/plan", "tool")) c.tool = pf.attr("/plan", "tool").get<std::string>();
  if (c.object_pose.empty() && pf.has_attr("/plan", "object_pose")) c.object_pose = pf.attr("/plan", "object_pose").get<std::string>();
  return p;
}

}  // namespace

void run_simulate_command(SimulateCommand& c, RunContext& ctx) {
  if (!c.arm.empty() && !shipped_arm(c.arm, c.robot, c.base, c.tip))
    fail(Exit::usage, "", "--arm must be panda or ur5e, not '" + c.arm + "' (or give --robot URDF --base LINK --tip LINK)");
  apply_gains(c.gains, c.stiffness, c.damping);
  c.sim.refit_line_normals = c.line_normals == "surface";
  io::require_h5_name(c.output, ctx.name());
  io::AtomicOutput out(c.output);
  const h5::File cf = h5::File::open(c.cover);
  CoverLines lines = with_file(c.cover, [&] { return read_cover_lines(cf, c.sim.agent); });
  Points cloud = with_file(c.cover, [&] { return io::read_cloud_h5(cf).points; });
  const double r_a = cf.has_attr("/cover", "agent_radius") ? cf.attr("/cover", "agent_radius").get<double>() : 0.01;
  robot::Plan plan;
  if (!c.plan.empty()) plan = plan_to_follow(c);
  Chain chain = load_urdf(c.robot, c.base, c.tip);
  if (c.tool.empty()) c.tool = kDefaultToolOffset;
  chain.tool = parse_offset(c.tool);
  if (!c.bias.empty()) c.sensor.bias = six(c.bias, "--bias");
  // Place the object in front of the robot (where the plan put it).
  const Eigen::Isometry3d P =
      c.object_pose.empty() ? object_in_front(cloud, lines.normal.colwise().mean().transpose()) : parse_offset(c.object_pose);
  cloud = placed(cloud, P);
  place_lines(lines, P);
  std::string segments_from = "plan";
  if (!c.plan.empty()) {
    if (plan.q.cols() != chain.dof())
      fail(Exit::data, c.plan, "the plan moves " + std::to_string(plan.q.cols()) + " joints, the arm " + std::to_string(chain.dof()));
    if (plan.segment.empty()) {
      // A plan from a ROS file: in contact where its tool point is within 2 mm of the surface
      // (tec-track plan puts it within 0.5 mm; its approach starts 5 mm above).
      plan.segment = with_file(c.plan, [&] { return segments_from_surface(plan, cloud, 0.002); });
      segments_from = "surface";
    }
    lines = with_file(c.plan, [&] { return plan_lines(plan); });
    c.sim.plan = &plan;
  }
  ctx.mark("read");
  const SimResult r = with_file(c.cover, [&] {
    return simulate(SimArm{chain, c.gains, c.torque_rate}, SimWork{&cloud, &lines, r_a, c.sponge, c.sensor}, c.sim);
  });
  ctx.mark("simulate");
  ctx.write_h5(out, [&](h5::File& f) {
    write_simulation(f, r);
    f.set_attr("/track", "robot", c.robot);
    f.set_attr("/track", "force", c.gains.force);
    f.set_attr("/track", "tool", c.tool);
    // Where the object was put: replay puts the coverage run's lines there too, and it maps the
    // true contacts back onto the run's cloud.
    write_object_pose(f, P);
  });
  ctx.commit(c.output, out);
  auto& s = ctx.summary();
  for (const auto& [k, v] : r.summary.items()) s[k] = v;
  s["settings"] = {{"tool", c.tool}, {"object_pose", pose_text(P)}, {"robot", c.robot}};
  if (!c.plan.empty()) s["plan"] = {{"file", c.plan}, {"samples", plan.t.size()}, {"followed", lines.point.rows()}, {"segments_from", segments_from}};
  std::string what = display_output(c.output) + ": " + std::to_string(r.log.t.size()) + " samples, ";
  if (r.summary["accepted"].get<bool>()) what += "accepted";
  else what += "not accepted: " + r.summary["failed_criteria"][0].get<std::string>() +
               (r.summary["failed_criteria"].size() > 1 ? " (and " + std::to_string(r.summary["failed_criteria"].size() - 1) + " more)" : "");
  ctx.done(what);
}

}  // namespace tec::commands
