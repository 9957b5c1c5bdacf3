#pragma once
// tec-bag's commands as library calls: tools/tec-bag.cpp declares the options into these
// structs and calls one run_* function; defaults and the JSON summary live here.
#include <string>
#include <vector>

#include "tec/bag/bag.hpp"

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

void run_list_command(ListCommand& c, RunContext& ctx);
void run_log_command(LogCommand& c, RunContext& ctx);
void run_cloud_command(CloudCommand& c, RunContext& ctx);

}  // namespace tec::commands
