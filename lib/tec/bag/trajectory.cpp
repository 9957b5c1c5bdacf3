#include "tec/bag/trajectory.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <rosbag/bag.h>

#include "tec/bag/bag.hpp"
#include "tec/bag/cdr.hpp"
#include "tec/bag/mcap_writer.hpp"
#include "tec/bag/source.hpp"
#include "tec/core/error.hpp"
#include "tec/core/strings.hpp"
#include "tec/core/version.hpp"
#include "tec/io/cloud_io.hpp"
#include "tec/io/contain.hpp"

namespace tec::bag {
namespace {

using detail::CdrWriter;

// rosbag2's full schema text of a type: the type's fields, then each type it uses, once, after a
// line of 80 '=' and "MSG: pkg/Name" (the ros2msg encoding MCAP readers parse).
std::string schema_text(const std::string& root, const std::vector<std::pair<std::string, std::string>>& deps) {
  std::string s = root;
  for (const auto& [name, text] : deps) s += "\n" + std::string(80, '=') + "\nMSG: " + name + "\n" + text;
  return s;
}

const char* const kTime = "int32 sec\nuint32 nanosec\n";
const char* const kHeader = "builtin_interfaces/Time stamp\nstring frame_id\n";

std::string trajectory_schema() {
  return schema_text("std_msgs/Header header\nstring[] joint_names\nJointTrajectoryPoint[] points\n",
                     {{"builtin_interfaces/Duration", kTime},
                      {"builtin_interfaces/Time", kTime},
                      {"std_msgs/Header", kHeader},
                      {"trajectory_msgs/JointTrajectoryPoint",
                       "float64[] positions\nfloat64[] velocities\nfloat64[] accelerations\nfloat64[] effort\n"
                       "builtin_interfaces/Duration time_from_start\n"}});
}

std::string path_schema() {
  return schema_text("std_msgs/Header header\ngeometry_msgs/PoseStamped[] poses\n",
                     {{"builtin_interfaces/Time", kTime},
                      {"geometry_msgs/Point", "float64 x\nfloat64 y\nfloat64 z\n"},
                      {"geometry_msgs/Pose", "Point position\nQuaternion orientation\n"},
                      {"geometry_msgs/PoseStamped", "std_msgs/Header header\nPose pose\n"},
                      {"geometry_msgs/Quaternion", "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n"},
                      {"std_msgs/Header", kHeader}});
}

// A time in seconds from the plan's start as ROS's (sec, nsec), rounded to the nanosecond.
std::pair<std::int32_t, std::uint32_t> sec_nsec(double s) {
  const auto ns = std::int64_t(std::llround(s * 1e9));
  return {std::int32_t(ns / 1000000000), std::uint32_t(ns % 1000000000)};
}

std::pair<std::int32_t, std::uint32_t> stamp_of(std::int64_t ns) {
  return {std::int32_t(ns / 1000000000), std::uint32_t(ns % 1000000000)};
}

std::string trajectory_cdr(const robot::Plan& p, std::int64_t stamp) {
  CdrWriter w;
  w.put(stamp_of(stamp).first), w.put(stamp_of(stamp).second), w.string(p.frame);
  w.count(p.joint_names.size());
  for (const std::string& n : p.joint_names) w.string(n);
  w.count(std::size_t(p.t.size()));
  for (Eigen::Index k = 0; k < p.t.size(); ++k) {
    for (const Eigen::MatrixXd* m : {&p.q, &p.dq}) {
      w.count(std::size_t(m->cols()));
      for (Eigen::Index j = 0; j < m->cols(); ++j) w.put((*m)(k, j));
    }
    w.count(0), w.count(0);  // accelerations, effort
    const auto [sec, nsec] = sec_nsec(p.t[k]);
    w.put(sec), w.put(nsec);
  }
  return w.bytes();
}

std::string path_cdr(const robot::Plan& p, std::int64_t stamp) {
  CdrWriter w;
  w.put(stamp_of(stamp).first), w.put(stamp_of(stamp).second), w.string(p.frame);
  w.count(std::size_t(p.t.size()));
  for (Eigen::Index k = 0; k < p.t.size(); ++k) {
    const auto [sec, nsec] = sec_nsec(p.t[k] + 1e-9 * double(stamp));
    w.put(sec), w.put(nsec), w.string(p.frame);
    for (int j = 0; j < 7; ++j) w.put(p.tool(k, j));
  }
  return w.bytes();
}

trajectory_msgs::JointTrajectory trajectory_ros1(const robot::Plan& p, std::int64_t stamp) {
  trajectory_msgs::JointTrajectory m;
  m.header.stamp.fromNSec(std::uint64_t(stamp));
  m.header.frame_id = p.frame;
  m.joint_names = p.joint_names;
  m.points.resize(std::size_t(p.t.size()));
  for (Eigen::Index k = 0; k < p.t.size(); ++k) {
    auto& x = m.points[std::size_t(k)];
    for (Eigen::Index j = 0; j < p.q.cols(); ++j) x.positions.push_back(p.q(k, j)), x.velocities.push_back(p.dq(k, j));
    const auto [sec, nsec] = sec_nsec(p.t[k]);
    x.time_from_start = ros::Duration(sec, std::int32_t(nsec));
  }
  return m;
}

nav_msgs::Path path_ros1(const robot::Plan& p, std::int64_t stamp) {
  nav_msgs::Path m;
  m.header.stamp.fromNSec(std::uint64_t(stamp));
  m.header.frame_id = p.frame;
  m.poses.resize(std::size_t(p.t.size()));
  for (Eigen::Index k = 0; k < p.t.size(); ++k) {
    auto& x = m.poses[std::size_t(k)];
    x.header.seq = std::uint32_t(k);
    x.header.frame_id = p.frame;
    const auto [sec, nsec] = sec_nsec(p.t[k] + 1e-9 * double(stamp));
    x.header.stamp = ros::Time(std::uint32_t(sec), nsec);
    x.pose.position.x = p.tool(k, 0), x.pose.position.y = p.tool(k, 1), x.pose.position.z = p.tool(k, 2);
    x.pose.orientation.x = p.tool(k, 3), x.pose.orientation.y = p.tool(k, 4), x.pose.orientation.z = p.tool(k, 5);
    x.pose.orientation.w = p.tool(k, 6);
  }
  return m;
}

std::string read_whole(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string ros1_bag(const robot::Plan& p, const PlanExport& o) {
  std::string tmp = io::temp_folder() + "/tec-plan-XXXXXX";
  const int fd = ::mkstemp(tmp.data());
  if (fd < 0) fail(Exit::io, tmp, "cannot create a temporary file for the ROS bag");
  ::close(fd);
  struct Remove {
    std::string path;
    ~Remove() { std::remove(path.c_str()); }
  } remove{tmp};
  try {
    rosbag::Bag bag;
    bag.open(tmp, rosbag::bagmode::Write);
    ros::Time at;
    at.fromNSec(std::uint64_t(o.time_ns));
    bag.write(o.trajectory_topic, at, trajectory_ros1(p, o.stamp_ns));
    bag.write(o.path_topic, at, path_ros1(p, o.stamp_ns));
    bag.close();
  } catch (const std::exception& e) {
    fail(Exit::io, tmp, std::string("writing the ROS bag: ") + e.what());
  }
  return read_whole(tmp);
}

std::string mcap_file(const robot::Plan& p, const PlanExport& o) {
  detail::McapWriter w(std::string("tec ") + kVersion);
  const std::uint16_t ts = w.schema("trajectory_msgs/msg/JointTrajectory", "ros2msg", trajectory_schema());
  const std::uint16_t ps = w.schema("nav_msgs/msg/Path", "ros2msg", path_schema());
  const std::uint16_t tc = w.channel(o.trajectory_topic, ts, "cdr");
  const std::uint16_t pc = w.channel(o.path_topic, ps, "cdr");
  w.message(tc, std::uint64_t(o.time_ns), std::uint64_t(o.time_ns), trajectory_cdr(p, o.stamp_ns));
  w.message(pc, std::uint64_t(o.time_ns), std::uint64_t(o.time_ns), path_cdr(p, o.stamp_ns));
  return w.finish();
}

double seconds(std::int64_t sec, std::int64_t nsec) { return double(sec) + 1e-9 * double(nsec); }

robot::Plan import_here(const std::string& path, const PlanImport& o, const robot::Chain* chain, PlanImportReport& rep) {
  const std::unique_ptr<detail::Source> bag = detail::open_source(path);
  rep.trajectory_topic = detail::pick_topic(*bag, path, o.trajectory_topic, "trajectory_msgs/JointTrajectory");
  bool has_path = !o.path_topic.empty();
  if (!has_path)
    for (const detail::Connection& c : bag->connections()) has_path = has_path || detail::common_type(c.type) == "nav_msgs/Path";
  if (has_path) rep.path_topic = detail::pick_topic(*bag, path, o.path_topic, "nav_msgs/Path");
  std::vector<std::shared_ptr<detail::JointTrajectory>> trajectories;
  std::vector<std::shared_ptr<detail::Path>> paths;
  std::vector<std::string> topics{rep.trajectory_topic};
  if (has_path) topics.push_back(rep.path_topic);
  bag->each(topics, [&](const detail::Message& m) {
    if (m.topic() == rep.trajectory_topic) trajectories.push_back(m.trajectory());
    else paths.push_back(m.path());
  });
  rep.trajectory_messages = trajectories.size();
  const long n = long(trajectories.size());
  const long at = o.index < 0 ? n + o.index : o.index;
  if (at < 0 || at >= n)
    fail(Exit::usage, path, "--index " + std::to_string(o.index) + ": " + rep.trajectory_topic + " has " + std::to_string(n) + " messages");
  const detail::JointTrajectory& m = *trajectories[std::size_t(at)];
  rep.frame_id = m.header.frame_id;
  const auto K = Eigen::Index(m.points.size()), N = Eigen::Index(m.joint_names.size());
  if (K < 2) fail(Exit::data, path, "the trajectory on " + rep.trajectory_topic + " has " + std::to_string(K) + " points (needs 2)");
  robot::Plan p;
  p.frame = m.header.frame_id;
  for (const auto& j : m.joint_names) p.joint_names.emplace_back(j.data(), j.size());
  p.t.resize(K), p.q.resize(K, N), p.dq = Eigen::MatrixXd::Zero(K, N), p.tool = Eigen::MatrixXd::Zero(K, 7);
  rep.velocities = true;
  for (Eigen::Index k = 0; k < K; ++k) {
    const auto& x = m.points[std::size_t(k)];
    const std::string where = "point " + std::to_string(k) + " of the trajectory on " + rep.trajectory_topic;
    if (Eigen::Index(x.positions.size()) != N)
      fail(Exit::data, path, where + " has " + std::to_string(x.positions.size()) + " positions for " + std::to_string(N) + " joints");
    if (!x.velocities.empty() && Eigen::Index(x.velocities.size()) != N)
      fail(Exit::data, path, where + " has " + std::to_string(x.velocities.size()) + " velocities for " + std::to_string(N) + " joints");
    rep.velocities = rep.velocities && !x.velocities.empty();
    for (Eigen::Index j = 0; j < N; ++j) {
      p.q(k, j) = x.positions[std::size_t(j)];
      if (!x.velocities.empty()) p.dq(k, j) = x.velocities[std::size_t(j)];
    }
    p.t[k] = seconds(x.time_from_start.sec, x.time_from_start.nsec);
    if (k > 0 && !(p.t[k] > p.t[k - 1])) fail(Exit::data, path, where + ": time_from_start does not increase");
  }
  if (!p.q.allFinite() || !p.dq.allFinite()) fail(Exit::data, path, "the trajectory on " + rep.trajectory_topic + " holds a value that is not finite");
  // The Path of the same stamp, else the last one, when it has a pose per point.
  const detail::Path* tool = nullptr;
  for (const auto& x : paths)
    if (Eigen::Index(x->poses.size()) == K && (!tool || x->header.stamp == m.header.stamp)) tool = x.get();
  if (tool) {
    rep.tool_from_path = true;
    for (Eigen::Index k = 0; k < K; ++k) {
      const auto& q = tool->poses[std::size_t(k)].pose;
      p.tool.row(k) << q.position.x, q.position.y, q.position.z, q.orientation.x, q.orientation.y, q.orientation.z, q.orientation.w;
    }
  } else {
    if (!chain) fail(Exit::data, path, "no nav_msgs/Path with a pose per trajectory point: give the arm (--robot or --arm) to compute the tool's poses");
    if (chain->dof() != N) fail(Exit::data, path, "the trajectory moves " + std::to_string(N) + " joints, the arm has " + std::to_string(chain->dof()));
    for (Eigen::Index k = 0; k < K; ++k) {
      const Eigen::Isometry3d T = robot::tool_pose(*chain, p.q.row(k).transpose());
      const Eigen::Quaterniond r(T.linear());
      p.tool.row(k) << T.translation().transpose(), r.x(), r.y(), r.z(), r.w();
    }
  }
  rep.points = std::size_t(K);
  p.target.resize(0, 6);
  return p;
}

}  // namespace

PlanFormat plan_format(const std::string& path) {
  if (ends_with(to_lower(path), ".bag")) return PlanFormat::ros1;
  if (ends_with(to_lower(path), ".mcap")) return PlanFormat::mcap;
  fail(Exit::usage, path, "a plan is written as a ROS 1 bag (.bag) or a ROS 2 MCAP file (.mcap): name the output so");
}

std::string plan_messages(const robot::Plan& p, PlanFormat format, const PlanExport& o) {
  if (o.time_ns < 1) fail(Exit::usage, "", "the messages' time must be at least 1 ns after 1970");
  return format == PlanFormat::ros1 ? ros1_bag(p, o) : mcap_file(p, o);
}

nlohmann::json PlanImportReport::to_json() const {
  return {{"trajectory_topic", trajectory_topic}, {"path_topic", path_topic}, {"frame_id", frame_id},
          {"trajectory_messages", trajectory_messages}, {"points", points}, {"velocities", velocities},
          {"tool_from_path", tool_from_path}};
}

robot::Plan import_plan(const std::string& path, const PlanImport& o, const robot::Chain* chain, PlanImportReport& rep) {
  if (!detail::is_ros2(path)) io::contain(path, "damaged ROS bag: rosbag", "reading it", [&] {
    PlanImportReport r;
    (void)import_here(path, o, chain, r);
  });
  return import_here(path, o, chain, rep);
}

}  // namespace tec::bag
