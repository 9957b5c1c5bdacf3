#pragma once
// ROS bags in: ROS 1 bags through Debian's ROS libraries (rosbag_storage and the message
// headers), ROS 2 bags (rosbag2's MCAP or sqlite3 storage, CDR messages; a bag directory or one
// storage file) through tec's own reader (lib/tec/bag/ros2.cpp: Debian has no ROS 2): what a
// bag holds, a replay log from its joint states and wrenches, and clouds from its PointCloud2
// messages.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "tec/io/cloud.hpp"
#include "tec/robot/replay.hpp"
#include "tec/robot/robot.hpp"

namespace tec::bag {

struct TopicInfo {
  std::string topic, type;
  std::size_t messages = 0;
  double first_s = 0, last_s = 0;  // receive times, seconds since 1970
  double rate_hz = 0;               // (messages − 1) / span (0 for a single message)
};

struct BagInfo {
  std::string path;
  std::string format;  // "ROS 1 bag", "ROS 2 bag (mcap)", "ROS 2 bag (sqlite3, 2 files)"
  double start_s = 0, end_s = 0;  // receive times, seconds since 1970
  double duration_s = 0;
  std::size_t messages = 0;
  std::vector<TopicInfo> topics;  // by topic name
  nlohmann::json to_json() const;
  std::string to_text() const;  // a header line, then one topic a line
};

BagInfo list_bag(const std::string& path);
// Whether a file's first bytes are a ROS 1 bag's, an MCAP file's or a sqlite3 database's.
bool looks_like_bag(std::string_view head);

// What the wrench messages report. A force/torque sensor, and Franka's estimated external
// wrench, measure what acts on the robot from the surface; tec's log holds what the tool
// exerts on it (the negative).
enum class WrenchSign { reaction, exerted };
// Axes the wrench is given in. sensor: the tip link's (a flange-mounted F/T sensor); base: the
// base link's, about the tip link's origin (Franka's O_F_ext_hat_K), turned into the tip's
// with the joint angles of each sample; auto: base when the messages' frame_id is the base
// link, else sensor.
enum class WrenchFrame { automatic, sensor, base };

// Whose stamps the log's samples take: the joint states' (the default: the robot's own state,
// copied exactly, the wrench interpolated) or the wrench messages' (a sensor faster than the
// joint states: q and dq interpolated linearly).
enum class Clock { joints, wrench };

struct LogImport {
  std::string joints_topic;  // empty: the bag's only sensor_msgs/JointState topic
  std::string wrench_topic;  // empty: the bag's only geometry_msgs/WrenchStamped topic
  WrenchSign sign = WrenchSign::reaction;
  WrenchFrame frame = WrenchFrame::automatic;
  Clock clock = Clock::joints;
  double gap_factor = 5;  // a joint-state period longer than this × the median is a gap
  // The joint states' effort as the torques the controller applied (what tec-track replay
  // compares its own with). Off by default: a Franka's /joint_states effort is the measured
  // link-side torque, not the command.
  bool effort_as_applied = false;
};

struct LogImportReport {
  std::string joints_topic, wrench_topic, wrench_frame_id;
  std::string wrench_frame;  // "sensor" or "base": the one in effect
  std::string clock;         // "joints" or "wrench"
  std::string frame_note;    // set when auto met a frame_id that is neither the base nor the tip
  std::size_t joint_messages = 0, wrench_messages = 0;
  std::size_t out_of_order = 0, duplicates = 0, trimmed = 0, gaps = 0;
  double median_period_s = 0, longest_gap_s = 0, longest_gap_at_s = 0;
  std::int64_t t0_ns = 0;  // stamp of the first sample: the log's t is seconds since it
  bool velocities_differentiated = false;
  std::string effort = "ignored";  // "applied" (the log's tau_applied), "ignored", or "absent" (asked for, not in every message)
  std::vector<std::string> joints, ignored_joints;
  nlohmann::json to_json() const;
  // One line each for what a user should look at (gaps, late messages, dropped samples).
  std::vector<std::string> warnings() const;
};

// One sample per message of the clock's topic (sorted by header stamp, repeated stamps
// dropped, samples outside the span both topics cover dropped), q and dq by the chain's joint
// names (any order; others ignored; dq by central differences when the messages carry no
// velocities), the other topic interpolated linearly in time, the wrench torque first, in the
// sensor's axes, what the tool exerts.
robot::Log import_log(const std::string& path, const robot::Chain& chain, const LogImport& options, LogImportReport& report);

struct CloudImport {
  std::string topic;          // empty: the bag's only sensor_msgs/PointCloud2 topic
  std::vector<long> indices;  // which messages (0 first; negative from the end); empty: {0}
  std::optional<double> time_s;  // instead: the message stamped nearest this (s since the bag's start)
  bool all = false;              // instead: every message on the topic
  // Pose of the messages' frame in the output frame (several messages are fused only when they
  // share a frame_id; a moving camera needs one import per message).
  std::optional<Eigen::Isometry3d> transform;
};

struct CloudImportReport {
  std::string topic, frame_id;
  std::vector<long> indices;  // the messages read, 0-based
  std::size_t points_in = 0, dropped_non_finite = 0;
  bool organized = false, colors = false;
  nlohmann::json to_json() const;
};

// x y z (float32 or float64), rgb packed (float32 or uint32 "rgb"/"rgba") or separate uint8
// r g b fields, organized or not, either endianness; points with a non-finite coordinate
// dropped; several messages concatenated in order.
Cloud import_cloud(const std::string& path, const CloudImport& options, CloudImportReport& report);

}  // namespace tec::bag
