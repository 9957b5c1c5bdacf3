#pragma once
// tec-bag's commands as library calls: tools/tec-bag.cpp declares the options into these
// structs and calls one run_* function; defaults and the JSON summary live here.
#include <string>
#include <vector>

#include "tec/bag/bag.hpp"
#include "tec/bag/trajectory.hpp"

namespace tec::commands {

class RunContext;

struct ListCommand {
  std::string bag;
};

struct LogCommand {
  std::string bag, output, robot, base = "panda_link0", tip = "panda_link8";
  std::string sign = "reaction";  // reaction | exerted
  std::string frame = "auto";     // auto | sensor | base
  std::string clock = "joints";   // joints | wrench
  std::string effort = "ignore";  // applied | ignore
  std::string tool;               // sensor-to-tool offset recorded for replay; empty: the default
  std::string object_pose;        // the cloud's pose in the base frame, recorded for replay; empty: none
  bag::LogImport import;
};

struct CloudCommand {
  std::string bag, output, transform;
  bag::CloudImport import;
};

// export: a plan (HDF5 /plan) into a ROS 1 bag or a ROS 2 MCAP file.
struct ExportCommand {
  std::string plan, output;
  std::string format;    // bag | mcap; empty: by the output's extension
  double time_s = 1e-9;  // the messages' receive time (s since 1970)
  double stamp_s = 0;    // their header stamp: 0 asks a trajectory controller to start on receipt
  bag::PlanExport o;
};

// plan: a JointTrajectory (and the tool's Path) from a bag back into HDF5 /plan.
struct ImportPlanCommand {
  std::string bag, output;
  std::string arm, robot, base = "panda_link0", tip = "panda_link8", tool;  // for the tool's poses when the bag has no Path
  bag::PlanImport import;
};

void run_list_command(ListCommand& c, RunContext& ctx);
void run_export_command(ExportCommand& c, RunContext& ctx);
void run_import_plan_command(ImportPlanCommand& c, RunContext& ctx);
void run_log_command(LogCommand& c, RunContext& ctx);
void run_cloud_command(CloudCommand& c, RunContext& ctx);

}  // namespace tec::commands
