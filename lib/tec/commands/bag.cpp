#include "tec/commands/bag.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>

#include "tec/commands/context.hpp"
#include "tec/core/strings.hpp"
#include "tec/core/error.hpp"
#include "tec/io/atomic.hpp"
#include "tec/io/cloud_io.hpp"
#include "tec/io/temp_file.hpp"
#include "tec/io/h5.hpp"
#include "tec/robot/plan.hpp"
#include "tec/robot/reach.hpp"
#include "tec/robot/robot.hpp"

namespace tec::commands {
using namespace bag;

namespace {

// A bag is read by seeking (its index is at the end): "-", a pipe (<(...), a FIFO) or a device
// is copied to a temporary file first, removed when the command ends (or by a signal), once its
// first bytes are a bag's: /dev/zero fails at once rather than filling $TMPDIR.
class BagInput {
 public:
  explicit BagInput(const std::string& path) : path_(path) {
    struct stat st {};
    if (path != "-" && (::stat(path.c_str(), &st) != 0 || S_ISREG(st.st_mode) || S_ISDIR(st.st_mode))) return;
    spool_ = std::make_unique<io::TempFile>("tec-bag-stdin", display_input(path));
    io::spool(*spool_, path, [&](std::string_view head) {
      if (!bag::looks_like_bag(head))
        fail(Exit::data, display_input(path), "not a ROS bag (a ROS 1 bag, an MCAP or a sqlite3 storage file)");
    });
    path_ = spool_->path();
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::unique_ptr<io::TempFile> spool_;
};

WrenchFrame frame_of(const std::string& s) {
  if (s == "auto") return WrenchFrame::automatic;
  if (s == "sensor") return WrenchFrame::sensor;
  if (s == "base") return WrenchFrame::base;
  fail(Exit::usage, "", "--wrench-frame must be auto, sensor or base");
}

}  // namespace

void run_list_command(ListCommand& c, RunContext& ctx) {
  const BagInput in(c.bag);
  BagInfo info = list_bag(in.path());
  info.path = c.bag;
  if (!ctx.summary_on_stdout()) std::cout << info.to_text();
  ctx.summary()["bag"] = info.to_json();
  const nlohmann::json& b = ctx.summary()["bag"];
  ctx.done(c.bag + ": " + (b.contains("topics") ? std::to_string(b["topics"].size()) + " topics" : std::string("listed")));
}

void run_log_command(LogCommand& c, RunContext& ctx) {
  if (c.sign != "reaction" && c.sign != "exerted") fail(Exit::usage, "", "--wrench-sign must be reaction or exerted");
  c.import.sign = c.sign == "exerted" ? WrenchSign::exerted : WrenchSign::reaction;
  c.import.frame = frame_of(c.frame);
  if (c.clock != "joints" && c.clock != "wrench") fail(Exit::usage, "", "--clock must be joints or wrench");
  c.import.clock = c.clock == "joints" ? Clock::joints : Clock::wrench;
  if (!(c.import.gap_factor > 1)) fail(Exit::usage, "", "--gap-factor must be more than 1");
  if (c.effort != "applied" && c.effort != "ignore") fail(Exit::usage, "", "--effort must be applied or ignore");
  c.import.effort_as_applied = c.effort == "applied";
  if (c.robot.empty()) c.robot = robot::default_robot();
  const robot::Chain chain = robot::load_urdf(c.robot, c.base, c.tip);
  // Checked before the bag is read: a bad option fails at once.
  if (!c.tool.empty()) robot::parse_offset(c.tool);
  std::optional<Eigen::Isometry3d> pose;
  if (!c.object_pose.empty()) pose = robot::parse_offset(c.object_pose);
  io::require_h5_name(c.output, ctx.name());
  io::AtomicOutput out(c.output);
  const BagInput in(c.bag);
  LogImportReport rep;
  robot::Log L = import_log(in.path(), chain, c.import, rep);
  L.name = c.bag;
  L.object_pose = pose;
  robot::check_sample_period(L, 1);
  ctx.mark("import");
  ctx.warn(c.bag, rep.warnings());
  ctx.write_h5(out, [&](h5::File& f) {
    robot::write_log(f, L);
    f.set_attr("/track", "t0_ns", std::int64_t(rep.t0_ns));
    f.set_attr("/track", "source", c.bag);
    f.set_attr("/track", "robot", c.robot);
    f.set_attr("/track", "base", c.base);
    f.set_attr("/track", "tip", c.tip);
    f.set_attr("/track", "tool", c.tool.empty() ? std::string(robot::kDefaultToolOffset) : c.tool);  // what replay takes
    f.set_attr("/track", "wrench_frame",
               std::string("sensor (tip link ") + c.tip + ") for wrench_measured: (torque, force) the tool exerts");
  });
  ctx.commit(c.output, out);
  auto& s = ctx.summary();
  s["import"] = rep.to_json();
  s["samples"] = L.t.size();
  s["duration_s"] = L.t.size() ? L.t[L.t.size() - 1] : 0.0;
  s["settings"] = {{"wrench_sign", c.sign},
                   {"wrench_frame", rep.wrench_frame},
                   {"wrench_frame_from", c.frame == "auto" ? "frame_id" : "option"},
                   {"clock", c.clock},
                   {"effort", c.effort},
                   {"gap_factor", c.import.gap_factor},
                   {"robot", c.robot},
                   {"base", c.base},
                   {"tip", c.tip},
                   {"tool", c.tool.empty() ? std::string(robot::kDefaultToolOffset) : c.tool},
                   {"tool_from", c.tool.empty() ? "default" : "option"},
                   {"object_pose", c.object_pose.empty() ? "none" : c.object_pose}};
  ctx.done(display_output(c.output) + ": " + std::to_string(L.t.size()) + " samples over " + format_significant(s["duration_s"].get<double>(), 3) +
           " s from " + c.bag + (pose ? "" : ", no object pose (give --object-pose for replay and tec-eval --track)"));
}

void run_cloud_command(CloudCommand& c, RunContext& ctx) {
  const int selectors = int(!c.import.indices.empty()) + int(bool(c.import.time_s)) + int(c.import.all);
  if (selectors > 1) fail(Exit::usage, "", "give one of --index, --time and --all");
  if (!c.transform.empty()) c.import.transform = robot::parse_offset(c.transform);
  const BagInput in(c.bag);
  CloudImportReport rep;
  Cloud cloud = import_cloud(in.path(), c.import, rep);
  ctx.mark("import");
  if (rep.dropped_non_finite > 0 && !ctx.quiet())
    std::cerr << ctx.name() << ": " << c.bag << ": " << rep.dropped_non_finite << " of " << rep.points_in
              << " points had no finite coordinates (no depth return) and were dropped\n";
  ctx.stamp(cloud);
  io::write_cloud(c.output, cloud);  // atomic: a temporary renamed on success
  ctx.mark("write");
  auto& s = ctx.summary();
  s["import"] = rep.to_json();
  s["points"] = cloud.size();
  s["output"] = c.output;
  s["settings"] = {{"transform", c.transform.empty() ? "none" : c.transform}};
  ctx.done(display_output(c.output) + ": " + std::to_string(cloud.size()) + " points from " + c.bag);
}

namespace {

std::int64_t nanoseconds(double s, const char* option) {
  if (!(s >= 0 && s < 2147483648.0)) fail(Exit::usage, "", std::string(option) + " must be between 0 and 2^31 s");
  return std::int64_t(std::llround(s * 1e9));
}

}  // namespace

void run_export_command(ExportCommand& c, RunContext& ctx) {
  if (!c.format.empty() && c.format != "bag" && c.format != "mcap") fail(Exit::usage, "", "--format must be bag or mcap, not '" + c.format + "'");
  const PlanFormat format = c.format == "bag" ? PlanFormat::ros1 : c.format == "mcap" ? PlanFormat::mcap : plan_format(c.output);
  c.o.time_ns = nanoseconds(c.time_s, "--time");
  c.o.stamp_ns = nanoseconds(c.stamp_s, "--stamp");
  if (c.o.trajectory_topic.empty() || c.o.path_topic.empty() || c.o.trajectory_topic == c.o.path_topic)
    fail(Exit::usage, "", "--trajectory-topic and --path-topic must be two different names");
  io::AtomicOutput out(c.output);
  const h5::File f = h5::File::open(c.plan);
  const robot::Plan p = with_file(c.plan, [&] { return robot::read_plan(f); });
  ctx.mark("read");
  out.write(plan_messages(p, format, c.o));
  ctx.mark("write");
  ctx.commit(c.output, out);
  auto& s = ctx.summary();
  s["format"] = format == PlanFormat::ros1 ? "ROS 1 bag" : "ROS 2 MCAP";
  s["points"] = p.t.size();
  s["duration_s"] = p.t[p.t.size() - 1];
  s["joints"] = p.joint_names;
  s["frame_id"] = p.frame;
  s["settings"] = {{"trajectory_topic", c.o.trajectory_topic}, {"path_topic", c.o.path_topic}, {"time_s", c.time_s}, {"stamp_s", c.stamp_s}};
  ctx.done(display_output(c.output) + ": " + std::to_string(p.t.size()) + " trajectory points over " +
           format_significant(p.t[p.t.size() - 1], 3) + " s on " + c.o.trajectory_topic + ", the tool's path on " + c.o.path_topic);
}

void run_import_plan_command(ImportPlanCommand& c, RunContext& ctx) {
  std::unique_ptr<robot::Chain> chain;
  if (!c.arm.empty() && !robot::shipped_arm(c.arm, c.robot, c.base, c.tip))
    fail(Exit::usage, "", "--arm must be panda or ur5e, not '" + c.arm + "' (or give --robot URDF --base LINK --tip LINK)");
  if (!c.robot.empty()) {
    chain = std::make_unique<robot::Chain>(robot::load_urdf(c.robot, c.base, c.tip));
    chain->tool = robot::parse_offset(c.tool.empty() ? robot::kDefaultToolOffset : c.tool);
  }
  io::require_h5_name(c.output, ctx.name());
  io::AtomicOutput out(c.output);
  const BagInput in(c.bag);
  PlanImportReport rep;
  const robot::Plan p = import_plan(in.path(), c.import, chain.get(), rep);
  ctx.mark("import");
  if (chain && chain->dof() == p.q.cols())
    for (Eigen::Index j = 0; j < p.q.cols(); ++j)
      if (chain->joints[std::size_t(j)].name != p.joint_names[std::size_t(j)])
        ctx.warn(c.bag, {"the trajectory's joint " + std::to_string(j + 1) + " is " + p.joint_names[std::size_t(j)] + ", the arm's " +
                         chain->joints[std::size_t(j)].name});
  ctx.write_h5(out, [&](h5::File& f) {
    robot::write_plan(f, p);
    f.set_attr("/plan", "source", c.bag);
  });
  ctx.commit(c.output, out);
  auto& s = ctx.summary();
  s["import"] = rep.to_json();
  s["samples"] = p.t.size();
  s["duration_s"] = p.t[p.t.size() - 1];
  s["settings"] = {{"robot", c.robot.empty() ? "none" : c.robot}, {"tool", c.tool.empty() ? std::string(robot::kDefaultToolOffset) : c.tool}};
  ctx.done(display_output(c.output) + ": " + std::to_string(p.t.size()) + " samples over " + format_significant(p.t[p.t.size() - 1], 3) +
           " s from " + rep.trajectory_topic + (rep.tool_from_path ? " and " + rep.path_topic : " (the tool's poses by forward kinematics)"));
}

}  // namespace tec::commands
