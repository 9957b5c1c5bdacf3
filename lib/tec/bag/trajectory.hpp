#pragma once
// Plans (tec-track plan's /plan) out to what a ROS motion stack executes and RViz shows, and
// back: a trajectory_msgs/JointTrajectory (every sample a point: positions, velocities,
// time_from_start) and a nav_msgs/Path (the tool's pose at each sample), in a ROS 1 bag
// (rosbag_storage) or a ROS 2 MCAP file (tec's own writer, CDR).
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "tec/robot/plan.hpp"

namespace tec::bag {

enum class PlanFormat { ros1, mcap };
// By extension: .bag → ROS 1, .mcap → MCAP; anything else is Exit::usage.
PlanFormat plan_format(const std::string& path);

struct PlanExport {
  std::string trajectory_topic = "/tec/plan/joint_trajectory";
  std::string path_topic = "/tec/plan/path";
  // The messages' receive (log) time, ns since 1970, and their header stamp. A stamp of 0 asks
  // a joint_trajectory_controller to start on receipt; ROS 1 bags cannot hold a receive time
  // of 0, so the default is 1 ns.
  std::int64_t time_ns = 1;
  std::int64_t stamp_ns = 0;
};

// The file's bytes for a plan (deterministic: the same plan and options give the same bytes).
// ROS 1 bags are written through a temporary file by rosbag, then read back whole.
std::string plan_messages(const robot::Plan& p, PlanFormat format, const PlanExport& o);

struct PlanImport {
  std::string trajectory_topic;  // empty: the bag's only trajectory_msgs/JointTrajectory topic
  std::string path_topic;        // empty: the bag's only nav_msgs/Path topic, if any
  long index = 0;                // which trajectory message (0 first; negative from the end)
};

struct PlanImportReport {
  std::string trajectory_topic, path_topic, frame_id;
  std::size_t trajectory_messages = 0, points = 0;
  bool velocities = false, tool_from_path = false;
  nlohmann::json to_json() const;
};

// A plan from a bag's JointTrajectory (positions required, velocities 0 when absent, times
// strictly increasing), the tool's poses from its Path when that has a pose per point, else by
// forward kinematics of `chain` (null: an error); without target or segment (robot::read_plan
// falls back on the tool's axis, tec-track simulate on the cloud for the segments).
robot::Plan import_plan(const std::string& path, const PlanImport& o, const robot::Chain* chain, PlanImportReport& report);

}  // namespace tec::bag
