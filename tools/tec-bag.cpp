// tec-bag: ROS 1 and ROS 2 bags into tec's files and back: what a bag holds, a replay log for
// tec-track replay, a cloud for tec-laplace, a plan out to a motion stack and back
// (lib/tec/commands/bag does the work).
#include "tec/commands/bag.hpp"
#include "tec/cli/tool.hpp"

const char* const kBagHelp = "The bag: a ROS 1 .bag, a ROS 2 bag directory, or one .mcap/.db3 file (- for standard input: a single file)";

int main(int argc, char** argv) {
  tec::cli::Tool tool("tec-bag", "ROS 1 and ROS 2 bags into tec's files and back: list, replay log, cloud, plan export and import");
  auto& app = tool.app();
  app.require_subcommand(1, 1);
  app.fallthrough();

  tec::commands::ListCommand lc;
  CLI::App* list = app.add_subcommand("list", "Topics, types, message counts, rates and time span of a bag");
  list->add_option("bag", lc.bag, kBagHelp)->required()->type_name("BAG");

  tec::commands::LogCommand g;
  CLI::App* log = app.add_subcommand("log", "A replay log (HDF5 /track) from joint states and wrenches");
  log->add_option("bag", g.bag, kBagHelp)->required()->type_name("BAG");
  log->add_option("-o,--output", g.output, "HDF5 log for tec-track replay")->required()->type_name("FILE");
  log->add_option("--joints", g.import.joints_topic, "sensor_msgs/JointState topic (default: the bag's only one)")
      ->type_name("TOPIC");
  log->add_option("--wrench", g.import.wrench_topic, "geometry_msgs/WrenchStamped topic (default: the bag's only one)")
      ->type_name("TOPIC");
  log->add_option("--wrench-sign", g.sign,
                  "reaction: what acts on the sensor (an F/T sensor, Franka's F_ext; negated) | exerted: what the tool exerts")
      ->capture_default_str();
  log->add_option("--wrench-frame", g.frame,
                  "auto: base when the messages' frame_id is --base, else sensor | sensor: the tip link's axes | "
                  "base: the base's axes about the tip (Franka's O_F_ext_hat_K)")
      ->capture_default_str();
  log->add_option("--clock", g.clock,
                  "joints: a sample per joint state, the wrench interpolated | wrench: a sample per wrench message, q and dq "
                  "interpolated")
      ->capture_default_str();
  log->add_option("--effort", g.effort,
                  "applied: the joint states' effort is the torque the controller applied (tau_applied, what replay compares with) | ignore")
      ->capture_default_str();
  log->add_option("--gap-factor", g.import.gap_factor, "Report joint-state periods longer than this × the median")
      ->capture_default_str();
  log->add_option("--robot", g.robot, "URDF of the arm: its joint names pick the columns (default: the shipped Panda)")
      ->type_name("URDF");
  log->add_option("--base", g.base, "Base link")->capture_default_str();
  log->add_option("--tip", g.tip, "Tip link (where the sensor sits)")->capture_default_str();
  log->add_option("--tool", g.tool, "Sensor-to-tool offset X,Y,Z[,R,P,Y] recorded for tec-track replay (default 0,0,0.1, as simulate and replay)");
  log->add_option("--object-pose", g.object_pose, "The cloud's pose in the base frame X,Y,Z[,R,P,Y] recorded for replay");

  tec::commands::CloudCommand cc;
  CLI::App* cloud = app.add_subcommand("cloud", "A cloud (PLY, HDF5, ...) from sensor_msgs/PointCloud2 messages");
  cloud->add_option("bag", cc.bag, kBagHelp)->required()->type_name("BAG");
  cloud->add_option("-o,--output", cc.output, "Output cloud (format by extension; - for PLY on standard output)")
      ->required()->type_name("FILE");
  cloud->add_option("--topic", cc.import.topic, "PointCloud2 topic (default: the bag's only one)")->type_name("TOPIC");
  cloud->add_option("--index", cc.import.indices, "Which messages, fused (0: first; -1: last; default 0)")
      ->delimiter(',')->type_name("K[,K...]");
  cloud->add_option("--time", cc.import.time_s, "The message stamped nearest this many seconds after the bag's start")
      ->type_name("S");
  cloud->add_flag("--all", cc.import.all, "Every message on the topic, fused");
  cloud->add_option("--transform", cc.transform, "Pose X,Y,Z[,R,P,Y] of the clouds' frame in the output's frame");

  tec::commands::ExportCommand ec;
  CLI::App* exp = app.add_subcommand("export", "A plan (tec-track plan's HDF5) into a ROS 1 bag or a ROS 2 MCAP file");
  exp->add_option("plan", ec.plan, "HDF5 file with /plan (- for standard input)")->required()->type_name("PLAN");
  exp->add_option("-o,--output", ec.output, "FILE.bag (ROS 1) or FILE.mcap (ROS 2); - for standard output with --format")
      ->required()->type_name("FILE");
  exp->add_option("--format", ec.format, "bag | mcap (default: by the output's extension)");
  exp->add_option("--trajectory-topic", ec.o.trajectory_topic, "Topic of the trajectory_msgs/JointTrajectory")->capture_default_str();
  exp->add_option("--path-topic", ec.o.path_topic, "Topic of the nav_msgs/Path of the tool's poses (for RViz)")->capture_default_str();
  exp->add_option("--time", ec.time_s, "The messages' receive time, s since 1970 (ROS 1 bags need one after 0)")->capture_default_str();
  exp->add_option("--stamp", ec.stamp_s, "Their header stamp, s since 1970 (0: a trajectory controller starts on receipt)")
      ->capture_default_str();

  tec::commands::ImportPlanCommand pc;
  CLI::App* pln = app.add_subcommand("plan", "A joint trajectory from a bag (JointTrajectory, and the tool's Path) into HDF5 /plan");
  pln->add_option("bag", pc.bag, kBagHelp)->required()->type_name("BAG");
  pln->add_option("-o,--output", pc.output, "HDF5 plan for tec-track simulate --plan and tec-bag export")->required()->type_name("FILE");
  pln->add_option("--trajectory-topic", pc.import.trajectory_topic, "trajectory_msgs/JointTrajectory topic (default: the bag's only one)")
      ->type_name("TOPIC");
  pln->add_option("--path-topic", pc.import.path_topic, "nav_msgs/Path topic (default: the bag's only one, if any)")->type_name("TOPIC");
  pln->add_option("--index", pc.import.index, "Which trajectory message (0: first; -1: last)")->capture_default_str();
  pln->add_option("--arm", pc.arm, "panda | ur5e: the shipped model, for the tool's poses when the bag has no Path");
  pln->add_option("--robot", pc.robot, "URDF of the arm, for the tool's poses when the bag has no Path")->type_name("URDF");
  pln->add_option("--base", pc.base, "Base link")->capture_default_str();
  pln->add_option("--tip", pc.tip, "Tip link")->capture_default_str();
  pln->add_option("--tool", pc.tool, "Flange-to-tool offset X,Y,Z[,R,P,Y] (default 0,0,0.1)");

  tool.watch_output(g.output);
  tool.watch_output(cc.output);
  tool.watch_output(ec.output);
  tool.watch_output(pc.output);
  return tool.run(argc, argv, [&] {
    if (list->parsed()) return tec::commands::run_list_command(lc, tool);
    if (log->parsed()) return tec::commands::run_log_command(g, tool);
    if (exp->parsed()) return tec::commands::run_export_command(ec, tool);
    if (pln->parsed()) return tec::commands::run_import_plan_command(pc, tool);
    tec::commands::run_cloud_command(cc, tool);
  });
}
