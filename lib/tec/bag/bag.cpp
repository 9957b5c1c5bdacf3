#include "tec/bag/bag.hpp"
#include "tec/bag/source.hpp"

#include <console_bridge/console.h>
#include <geometry_msgs/WrenchStamped.h>
#include <rosbag/bag.h>
#include <rosbag/exceptions.h>
#include <rosbag/view.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/PointCloud2.h>

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <new>
#include <stdexcept>
#include <sstream>

#include "tec/core/error.hpp"
#include "tec/core/strings.hpp"
#include "tec/io/contain.hpp"

namespace tec::bag {

namespace detail {
thread_local std::size_t allocation_bound = 0;
}  // namespace detail

namespace {

std::string join(const std::vector<std::string>& v, const std::string& sep) {
  std::string out;
  for (const std::string& s : v) out += (out.empty() ? "" : sep) + s;
  return out;
}

template <typename S>
std::string text(const S& s) {
  return std::string(s.data(), s.size());
}

using detail::allocation_bound;
using detail::Connection;
using detail::JointState;
using detail::Message;
using detail::PointCloud2;
using detail::PointField;
using detail::Source;
using detail::WrenchStamped;
using detail::JointTrajectory;
using detail::Path;

template <typename M>
boost::shared_ptr<M> read_message(const rosbag::MessageInstance& m) {
  allocation_bound = 8 * std::size_t(m.size()) + 4096;
  struct Reset {
    ~Reset() { allocation_bound = 0; }
  } reset;
  try {
    return m.instantiate<M>();
  } catch (const std::bad_alloc&) {
    throw ros::Exception("message on " + m.getTopic() + " holds an array length larger than the message");
  }
}

// rosbag's libraries print their own complaints (console_bridge) before throwing; the
// exception becomes tec's one line.
void quiet_ros_logging() {
  static const bool once = [] {
    console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);
    return true;
  }();
  (void)once;
}

// rosbag reports a damaged or truncated bag by exception: one line, naming the file, exit 65.
template <typename F>
auto guarded(const std::string& path, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const rosbag::BagException& e) {
    fail(Exit::data, path, std::string("not a readable ROS bag (truncated, damaged or another format): ") + e.what());
  } catch (const ros::Exception& e) {
    fail(Exit::data, path, std::string("damaged ROS bag: ") + e.what());
  } catch (const std::bad_alloc&) {
    // rosbag allocates what a record's length field says before reading it.
    fail(Exit::data, path, "damaged ROS bag: a record's length asks for more memory than there is");
  } catch (const std::length_error&) {
    fail(Exit::data, path, "damaged ROS bag: a record's length is impossible");
  }
}

void open(rosbag::Bag& bag, const std::string& path) {
  quiet_ros_logging();
  guarded(path, [&] { bag.open(path, rosbag::bagmode::Read); });
}

// A ROS 1 bag through rosbag_storage.
class Ros1Message : public Message {
 public:
  explicit Ros1Message(const rosbag::MessageInstance& m) : m_(m), topic_(m.getTopic()) {}
  const std::string& topic() const override { return topic_; }
  std::int64_t receive_ns() const override { return std::int64_t(m_.getTime().toNSec()); }
  std::shared_ptr<JointState> joint_state() const override { return get<JointState>(); }
  std::shared_ptr<WrenchStamped> wrench() const override { return get<WrenchStamped>(); }
  std::shared_ptr<PointCloud2> cloud() const override { return get<PointCloud2>(); }
  std::shared_ptr<JointTrajectory> trajectory() const override { return get<JointTrajectory>(); }
  std::shared_ptr<Path> path() const override { return get<Path>(); }

 private:
  template <typename M>
  std::shared_ptr<M> get() const {
    boost::shared_ptr<M> b = read_message<M>(m_);
    if (!b) return nullptr;
    return std::shared_ptr<M>(b.get(), [b](M*) mutable { b.reset(); });
  }
  const rosbag::MessageInstance& m_;
  std::string topic_;
};

class Ros1Source : public Source {
 public:
  explicit Ros1Source(const std::string& path) : path_(path) { open(bag_, path); }
  std::vector<Connection> connections() override {
    std::vector<Connection> out;
    guarded(path_, [&] {
      rosbag::View all(bag_);
      for (const rosbag::ConnectionInfo* c : all.getConnections()) out.push_back({c->topic, c->datatype});
    });
    return out;
  }
  void each(const std::vector<std::string>& topics, const std::function<void(const Message&)>& visit) override {
    guarded(path_, [&] {
      std::unique_ptr<rosbag::View> view =
          topics.empty() ? std::make_unique<rosbag::View>(bag_) : std::make_unique<rosbag::View>(bag_, rosbag::TopicQuery(topics));
      for (const rosbag::MessageInstance& m : *view) visit(Ros1Message(m));
    });
  }
  std::string format() const override { return "ROS 1 bag"; }

 private:
  std::string path_;
  rosbag::Bag bag_;
};

double seconds(const ros::Time& t) { return double(t.sec) + 1e-9 * double(t.nsec); }



}  // namespace

bool looks_like_bag(std::string_view head) {
  for (const std::string_view magic : {std::string_view("#ROSBAG V2.0\n"), std::string_view("\x89MCAP0\r\n", 8),
                                       std::string_view("SQLite format 3\0", 16)})
    if (head.substr(0, magic.size()) == magic) return true;
  return false;
}

namespace detail {

// A ROS 1 bag file, or a ROS 2 bag (a directory, or one .mcap / .db3 file).
std::unique_ptr<Source> open_source(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) fail(Exit::no_input, path, std::string("cannot open: ") + std::strerror(errno));
  if (::access(path.c_str(), R_OK) != 0) fail(Exit::no_input, path, std::string("cannot open: ") + std::strerror(errno));
  if (detail::is_ros2(path)) return detail::open_ros2(path);
  return std::make_unique<Ros1Source>(path);
}

// The one topic of `type` (ROS 1 spelling; a ROS 2 bag's sensor_msgs/msg/JointState matches
// sensor_msgs/JointState), or the named one (checked to have that type).
std::string pick_topic(Source& bag, const std::string& path, const std::string& wanted, const std::string& type) {
  std::vector<std::string> of_type;
  for (const Connection& c : bag.connections()) {
    if (!wanted.empty() && c.topic == wanted) {
      if (detail::common_type(c.type) != type) fail(Exit::data, path, "topic " + wanted + " holds " + c.type + ", not " + type);
      return wanted;
    }
    if (detail::common_type(c.type) == type && std::find(of_type.begin(), of_type.end(), c.topic) == of_type.end())
      of_type.push_back(c.topic);
  }
  if (!wanted.empty()) fail(Exit::data, path, "no topic " + wanted + " in the bag (tec-bag list shows what it holds)");
  if (of_type.empty()) fail(Exit::data, path, "no " + type + " topic in the bag");
  if (of_type.size() > 1) fail(Exit::usage, path, "several " + type + " topics (" + join(of_type, ", ") + "): name one");
  return of_type[0];
}

}  // namespace detail

using detail::open_source;
using detail::pick_topic;

nlohmann::json BagInfo::to_json() const {
  nlohmann::json t = nlohmann::json::array();
  for (const TopicInfo& i : topics)
    t.push_back({{"topic", i.topic}, {"type", i.type}, {"messages", i.messages}, {"first_s", i.first_s}, {"last_s", i.last_s},
                 {"rate_hz", i.rate_hz}});
  return {{"bag", path}, {"format", format}, {"start_s", start_s}, {"end_s", end_s}, {"duration_s", duration_s}, {"topics", t}};
}

std::string BagInfo::to_text() const {
  std::ostringstream o;
  o << path << " (" << format << "): " << messages << " messages on " << topics.size() << " topics over " << format_fixed(duration_s, 3)
    << " s (receive times " << format_fixed(start_s, 3) << " to " << format_fixed(end_s, 3) << ")\n";
  std::size_t wt = 5, wy = 4;
  for (const TopicInfo& i : topics) wt = std::max(wt, i.topic.size()), wy = std::max(wy, i.type.size());
  const auto left = [](const std::string& s, std::size_t w) { return s + std::string(w - std::min(w, s.size()), ' '); };
  const auto right = [](const std::string& s, std::size_t w) { return std::string(w - std::min(w, s.size()), ' ') + s; };
  o << left("topic", wt) << "  " << left("type", wy) << "  " << right("messages", 8) << "  " << right("rate_hz", 9) << "  "
    << right("first_s", 9) << "  " << right("last_s", 9) << "\n";
  for (const TopicInfo& i : topics)
    o << left(i.topic, wt) << "  " << left(i.type, wy) << "  " << right(std::to_string(i.messages), 8) << "  "
      << right(format_fixed(i.rate_hz, 3), 9) << "  " << right(format_fixed(i.first_s - start_s, 3), 9) << "  "
      << right(format_fixed(i.last_s - start_s, 3), 9) << "\n";
  return o.str();
}

namespace {
BagInfo list_bag_here(const std::string& path) {
  const std::unique_ptr<Source> bag = open_source(path);
  BagInfo info;
  info.path = path;
  info.format = bag->format();
  struct Span {
    TopicInfo info;
    std::int64_t first = 0, last = 0;  // ns: a double of seconds since 1970 keeps only 0.2 µs
  };
  std::map<std::string, Span> by_topic;
  for (const Connection& c : bag->connections()) {
    Span& t = by_topic[c.topic];
    t.info.topic = c.topic;
    t.info.type = c.type;
  }
  std::int64_t start = 0, end = 0;
  bag->each({}, [&](const Message& m) {
    Span& t = by_topic[m.topic()];
    const std::int64_t ns = m.receive_ns();
    t.first = t.info.messages == 0 ? ns : std::min(t.first, ns);
    t.last = t.info.messages == 0 ? ns : std::max(t.last, ns);
    start = info.messages == 0 ? ns : std::min(start, ns);
    end = info.messages == 0 ? ns : std::max(end, ns);
    ++t.info.messages;
    ++info.messages;
  });
  info.start_s = 1e-9 * double(start);
  info.end_s = 1e-9 * double(end);
  info.duration_s = 1e-9 * double(end - start);
  for (auto& [name, t] : by_topic) {
    t.info.first_s = 1e-9 * double(t.first);
    t.info.last_s = 1e-9 * double(t.last);
    t.info.rate_hz = t.info.messages > 1 && t.last > t.first ? double(t.info.messages - 1) / (1e-9 * double(t.last - t.first)) : 0;
    info.topics.push_back(t.info);
  }
  return info;
}
}  // namespace

nlohmann::json LogImportReport::to_json() const {
  return {{"joints_topic", joints_topic},
          {"wrench_topic", wrench_topic},
          {"wrench_frame_id", wrench_frame_id},
          {"wrench_frame", wrench_frame},
          {"joint_messages", joint_messages},
          {"wrench_messages", wrench_messages},
          {"out_of_order", out_of_order},
          {"duplicate_stamps", duplicates},
          {"clock", clock},
          {"trimmed_samples", trimmed},
          {"gaps", gaps},
          {"median_period_s", median_period_s},
          {"longest_gap_s", longest_gap_s},
          {"longest_gap_at_s", longest_gap_at_s},
          {"t0_ns", t0_ns},
          {"velocities_differentiated", velocities_differentiated},
          {"effort", effort},
          {"joints", joints},
          {"ignored_joints", ignored_joints}};
}

std::vector<std::string> LogImportReport::warnings() const {
  std::vector<std::string> w;
  if (!frame_note.empty()) w.push_back(frame_note);
  if (gaps > 0)
    w.push_back(joints_topic + ": " + std::to_string(gaps) + " gap(s) in the joint states, the longest " +
                format_fixed(longest_gap_s, 4) + " s at t = " + format_fixed(longest_gap_at_s, 4) + " s (median period " +
                format_fixed(median_period_s, 4) + " s); the wrench is interpolated across them");
  if (out_of_order > 0)
    w.push_back(joints_topic + ": " + std::to_string(out_of_order) +
                " message(s) recorded out of stamp order (the log is sorted by header stamp)");
  if (duplicates > 0) w.push_back(joints_topic + ": " + std::to_string(duplicates) + " repeated stamp(s) dropped");
  if (trimmed > 0)
    w.push_back(clock == "joints" ? std::to_string(trimmed) + " joint state(s) outside the wrench messages' time span dropped"
                                  : std::to_string(trimmed) + " wrench message(s) outside the joint states' time span dropped");
  return w;
}

namespace {

struct JointSample {
  std::int64_t ns;
  Eigen::VectorXd q, dq;
  bool has_dq;
  Eigen::VectorXd tau;  // the effort, when the message has one per joint
};
struct WrenchSample {
  std::int64_t ns;
  robot::Vector6 w;  // (τ, f) as the message gives it
};

JointSample joint_sample(const JointState& msg, const robot::Chain& chain, const std::string& where,
                         const std::string& path) {
  const int N = chain.dof();
  JointSample s{std::int64_t(msg.header.stamp.toNSec()), Eigen::VectorXd(N), Eigen::VectorXd::Zero(N),
                !msg.name.empty() && msg.velocity.size() == msg.name.size(), Eigen::VectorXd()};
  if (msg.position.size() != msg.name.size())
    fail(Exit::data, path, where + ": " + std::to_string(msg.name.size()) + " names but " +
                               std::to_string(msg.position.size()) + " positions");
  std::vector<std::string> names;
  for (const auto& n : msg.name) names.push_back(text(n));
  for (int i = 0; i < N; ++i) {
    const std::string& want = chain.joints[std::size_t(i)].name;
    const auto at = std::find(names.begin(), names.end(), want);
    if (at == names.end())
      fail(Exit::data, path, where + " has no joint '" + want + "' of the robot (it names " + join(names, ", ") + ")");
    const std::size_t k = std::size_t(at - names.begin());
    s.q[i] = msg.position[k];
    if (s.has_dq) s.dq[i] = msg.velocity[k];
    if (msg.effort.size() == msg.name.size()) {
      if (s.tau.size() == 0) s.tau = Eigen::VectorXd::Zero(N);
      s.tau[i] = msg.effort[k];
    }
  }
  if (s.tau.size() && !s.tau.allFinite()) fail(Exit::data, path, where + ": a joint effort is not finite");
  if (!s.q.allFinite() || !s.dq.allFinite()) fail(Exit::data, path, where + ": a joint position or velocity is not finite");
  return s;
}

}  // namespace

namespace {

// The joint states and wrenches of the two topics, in the order the bag holds them.
void read_samples(Source& bag, const std::string& path, const robot::Chain& chain, const std::string& jt,
                  const std::string& wt, std::vector<JointSample>& js, std::vector<WrenchSample>& ws, LogImportReport& rep) {
  bag.each({jt, wt}, [&](const Message& m) {
    if (m.topic() == jt) {
      const auto msg = m.joint_state();
      if (!msg) fail(Exit::data, path, "a message on " + jt + " is not a sensor_msgs/JointState");
      js.push_back(joint_sample(*msg, chain, jt + " message " + std::to_string(js.size()), path));
      if (js.size() == 1)
        for (const auto& name : msg->name) {
          const std::string n = text(name);
          if (std::none_of(chain.joints.begin(), chain.joints.end(), [&](const robot::Joint& j) { return j.name == n; }))
            rep.ignored_joints.push_back(n);
        }
    } else {
      const auto msg = m.wrench();
      if (!msg) fail(Exit::data, path, "a message on " + wt + " is not a geometry_msgs/WrenchStamped");
      robot::Vector6 w;  // ROS orders force first; tec torque first
      w << msg->wrench.torque.x, msg->wrench.torque.y, msg->wrench.torque.z, msg->wrench.force.x, msg->wrench.force.y,
          msg->wrench.force.z;
      if (!w.allFinite()) fail(Exit::data, path, wt + " message " + std::to_string(ws.size()) + ": the wrench is not finite");
      if (ws.empty()) rep.wrench_frame_id = text(msg->header.frame_id);
      ws.push_back({std::int64_t(msg->header.stamp.toNSec()), w});
    }
  });
}

// In stamp order (not receive order: a message that arrived late is counted), one sample per
// stamp; joint velocities given, or central differences of q.
void order_samples(std::vector<JointSample>& js, std::vector<WrenchSample>& ws, std::vector<JointSample>& joints,
                   std::vector<WrenchSample>& wrenches, int N, LogImportReport& rep) {
  for (std::size_t k = 1; k < js.size(); ++k) rep.out_of_order += js[k].ns < js[k - 1].ns;
  std::stable_sort(js.begin(), js.end(), [](const JointSample& a, const JointSample& b) { return a.ns < b.ns; });
  std::stable_sort(ws.begin(), ws.end(), [](const WrenchSample& a, const WrenchSample& b) { return a.ns < b.ns; });
  for (JointSample& s : js) {
    if (!joints.empty() && joints.back().ns == s.ns) {
      ++rep.duplicates;
      continue;
    }
    joints.push_back(std::move(s));
  }
  for (WrenchSample& w : ws)
    if (wrenches.empty() || wrenches.back().ns != w.ns) wrenches.push_back(w);
  const auto J = Eigen::Index(joints.size());
  const bool all_dq = std::all_of(joints.begin(), joints.end(), [](const JointSample& s) { return s.has_dq; });
  rep.velocities_differentiated = !all_dq;
  if (!all_dq)
    for (Eigen::Index r = 0; r < J; ++r) {
      const Eigen::Index a = std::max<Eigen::Index>(r - 1, 0), b = std::min<Eigen::Index>(r + 1, J - 1);
      JointSample& s = joints[std::size_t(r)];
      s.dq = b > a ? Eigen::VectorXd((joints[std::size_t(b)].q - joints[std::size_t(a)].q) /
                                     (1e-9 * double(joints[std::size_t(b)].ns - joints[std::size_t(a)].ns)))
                   : Eigen::VectorXd::Zero(N);
    }
}

// Gaps in what the robot reported (periods over gap_factor × the median), whichever clock the log follows.
void count_gaps(const std::vector<JointSample>& joints, double gap_factor, LogImportReport& rep) {
  const auto J = Eigen::Index(joints.size());
  if (J < 2) return;
  std::vector<double> dt(std::size_t(J - 1));
  for (Eigen::Index r = 1; r < J; ++r) dt[std::size_t(r - 1)] = 1e-9 * double(joints[std::size_t(r)].ns - joints[std::size_t(r - 1)].ns);
  std::vector<double> sorted = dt;
  std::nth_element(sorted.begin(), sorted.begin() + std::ptrdiff_t(sorted.size() / 2), sorted.end());
  rep.median_period_s = sorted[sorted.size() / 2];
  for (std::size_t k = 0; k < dt.size(); ++k)
    if (dt[k] > gap_factor * rep.median_period_s) {
      ++rep.gaps;
      if (dt[k] > rep.longest_gap_s) rep.longest_gap_s = dt[k], rep.longest_gap_at_s = 1e-9 * double(joints[k].ns - joints[0].ns);
    }
}

// The log's clock (the joint states' or the wrenches' stamps) inside the span both series
// cover: interpolation, never extrapolation.
std::vector<std::int64_t> log_clock(const std::vector<JointSample>& joints, const std::vector<WrenchSample>& wrenches, Clock which,
                                    LogImportReport& rep) {
  const std::int64_t lo = std::max(joints.front().ns, wrenches.front().ns), hi = std::min(joints.back().ns, wrenches.back().ns);
  std::vector<std::int64_t> clock;
  const auto take = [&](std::int64_t ns) {
    if (ns < lo || ns > hi) ++rep.trimmed;
    else clock.push_back(ns);
  };
  rep.clock = which == Clock::joints ? "joints" : "wrench";
  if (which == Clock::joints)
    for (const JointSample& s : joints) take(s.ns);
  else
    for (const WrenchSample& w : wrenches) take(w.ns);
  return clock;
}

// Both series on the clock, linear in time between the two samples around each stamp; the
// wrench negated to what the tool exerts, and out of the base frame into the tip's axes.
robot::Log interpolate(const std::string& path, const robot::Chain& chain, const std::vector<JointSample>& joints,
                       const std::vector<WrenchSample>& wrenches, const std::vector<std::int64_t>& clock, WrenchSign sign,
                       bool in_base, LogImportReport& rep) {
  // The two samples around `ns` and the fraction between them (the cursor only moves forward).
  const auto bracket = [](const auto& series, std::size_t& at, std::int64_t ns) {
    while (at + 1 < series.size() && series[at + 1].ns <= ns) ++at;
    const std::size_t next = std::min(at + 1, series.size() - 1);
    const double u = series[next].ns > series[at].ns ? double(ns - series[at].ns) / double(series[next].ns - series[at].ns) : 0.0;
    return std::make_pair(next, u);
  };
  const int N = chain.dof();
  const auto T = Eigen::Index(clock.size());
  robot::Log L;
  L.name = path;
  L.t.resize(T);
  L.q.resize(T, N);
  L.dq.resize(T, N);
  L.wrench.resize(T, 6);
  const bool applied = rep.effort == "applied";
  if (applied) L.tau_applied.resize(T, N);
  rep.t0_ns = clock[0];
  std::size_t ja = 0, wa = 0;
  for (Eigen::Index r = 0; r < T; ++r) {
    const std::int64_t ns = clock[std::size_t(r)];
    L.t[r] = 1e-9 * double(ns - rep.t0_ns);
    const auto [jb, ju] = bracket(joints, ja, ns);
    // At a sample's own stamp u = 0 exactly: the joint-state clock copies the values.
    const Eigen::VectorXd q = ju == 0 ? joints[ja].q : Eigen::VectorXd((1 - ju) * joints[ja].q + ju * joints[jb].q);
    L.q.row(r) = q.transpose();
    L.dq.row(r) = (ju == 0 ? joints[ja].dq : Eigen::VectorXd((1 - ju) * joints[ja].dq + ju * joints[jb].dq)).transpose();
    if (applied)
      L.tau_applied.row(r) = (ju == 0 ? joints[ja].tau : Eigen::VectorXd((1 - ju) * joints[ja].tau + ju * joints[jb].tau)).transpose();
    const auto [wb, wu] = bracket(wrenches, wa, ns);
    robot::Vector6 x = wu == 0 ? wrenches[wa].w : robot::Vector6((1 - wu) * wrenches[wa].w + wu * wrenches[wb].w);
    if (sign == WrenchSign::reaction) x = -x;
    if (in_base) {
      // Same reference point (the tip link's origin), the tip's axes instead of the base's.
      Eigen::Isometry3d R = Eigen::Isometry3d::Identity();
      R.linear() = robot::flange_pose(chain, q).linear();
      x = robot::wrench_to(R, x);
    }
    L.wrench.row(r) = x.transpose();
  }
  return L;
}

robot::Log import_log_here(const std::string& path, const robot::Chain& chain, const LogImport& o, LogImportReport& rep) {
  const std::unique_ptr<Source> bag = open_source(path);
  const std::string jt = pick_topic(*bag, path, o.joints_topic, "sensor_msgs/JointState");
  const std::string wt = pick_topic(*bag, path, o.wrench_topic, "geometry_msgs/WrenchStamped");
  rep.joints_topic = jt;
  rep.wrench_topic = wt;
  for (const robot::Joint& j : chain.joints) rep.joints.push_back(j.name);
  std::vector<JointSample> js;
  std::vector<WrenchSample> ws;
  read_samples(*bag, path, chain, jt, wt, js, ws, rep);
  rep.joint_messages = js.size();
  rep.wrench_messages = ws.size();
  if (js.empty()) fail(Exit::data, path, "no messages on " + jt);
  if (ws.empty()) fail(Exit::data, path, "no messages on " + wt);
  if (js.front().ns == 0 && js.back().ns == 0)
    fail(Exit::data, path, jt + ": every header stamp is 0 (the publisher left them unset); tec needs the stamps");
  const bool in_base = o.frame == WrenchFrame::base || (o.frame == WrenchFrame::automatic && rep.wrench_frame_id == chain.base);
  rep.wrench_frame = in_base ? "base" : "sensor";
  if (o.frame == WrenchFrame::automatic && !in_base && !rep.wrench_frame_id.empty() && rep.wrench_frame_id != chain.tip)
    rep.frame_note = wt + ": frame_id '" + rep.wrench_frame_id + "' is neither the base (" + chain.base + ") nor the tip (" +
                     chain.tip + "): taken in the tip's axes (--tip names the sensor's link; --wrench-frame sensor silences this)";
  std::vector<JointSample> joints;
  std::vector<WrenchSample> wrenches;
  order_samples(js, ws, joints, wrenches, chain.dof(), rep);
  count_gaps(joints, o.gap_factor, rep);
  if (o.effort_as_applied) {
    const bool all = std::all_of(joints.begin(), joints.end(), [](const JointSample& s) { return s.tau.size() > 0; });
    if (!all) fail(Exit::data, path, "--effort applied: not every message on " + jt + " has an effort per joint");
    rep.effort = "applied";
  }
  const std::vector<std::int64_t> clock = log_clock(joints, wrenches, o.clock, rep);
  if (clock.empty())
    fail(Exit::data, path, "the joint states (" + jt + ") and the wrenches (" + wt + ") do not overlap in time");
  return interpolate(path, chain, joints, wrenches, clock, o.sign, in_base, rep);
}

}  // namespace

nlohmann::json CloudImportReport::to_json() const {
  return {{"topic", topic},         {"frame_id", frame_id},
          {"messages", indices},    {"points_in", points_in},
          {"dropped_non_finite", dropped_non_finite}, {"organized", organized},
          {"colors", colors}};
}

namespace {

// One PointCloud2 appended to pts/cols; false when it has no colour fields.
struct CloudReader {
  const PointCloud2& msg;
  const std::string& where;
  const std::string& path;
  bool swap = false;

  const PointField* field(const std::string& name) const {
    for (const auto& f : msg.fields)
      if (text(f.name) == name) return &f;
    return nullptr;
  }
  static std::uint32_t size_of(std::uint8_t type) {
    switch (type) {
      case PointField::INT8:
      case PointField::UINT8: return 1;
      case PointField::INT16:
      case PointField::UINT16: return 2;
      case PointField::FLOAT64: return 8;
      default: return 4;
    }
  }
  void check_fits(const PointField& f) const {
    if (std::uint64_t(f.offset) + size_of(f.datatype) > msg.point_step)
      fail(Exit::data, path, where + ": field " + text(f.name) + " lies past the point's " + std::to_string(msg.point_step) + " bytes");
  }
  template <typename T>
  T load(const std::uint8_t* p) const {
    std::uint8_t b[sizeof(T)];
    std::memcpy(b, p, sizeof(T));
    if (swap) std::reverse(b, b + sizeof(T));
    T v;
    std::memcpy(&v, b, sizeof(T));
    return v;
  }
  double coordinate(const PointField& f, const std::uint8_t* p) const {
    return f.datatype == PointField::FLOAT64 ? load<double>(p + f.offset) : double(load<float>(p + f.offset));
  }
};

void append_cloud(const PointCloud2& msg, const std::string& where, const std::string& path,
                  std::vector<Eigen::Vector3d>& pts, std::vector<std::array<std::uint8_t, 3>>& cols, bool& with_colors,
                  CloudImportReport& rep) {
  const bool host_big = [] {
    const std::uint16_t one = 1;
    std::uint8_t b;
    std::memcpy(&b, &one, 1);
    return b == 0;
  }();
  CloudReader r{msg, where, path, bool(msg.is_bigendian) != host_big};
  const PointField *fx = r.field("x"), *fy = r.field("y"), *fz = r.field("z");
  if (!fx || !fy || !fz) fail(Exit::data, path, where + ": the cloud has no x, y and z fields");
  for (const PointField* f : {fx, fy, fz}) {
    if (f->datatype != PointField::FLOAT32 && f->datatype != PointField::FLOAT64)
      fail(Exit::data, path, where + ": field " + text(f->name) + " is not float32 or float64");
    r.check_fits(*f);
  }
  if (msg.point_step == 0 || std::uint64_t(msg.row_step) * msg.height != msg.data.size() ||
      std::uint64_t(msg.point_step) * msg.width > msg.row_step)
    fail(Exit::data, path, where + ": the cloud's sizes (width " + std::to_string(msg.width) + ", height " +
                               std::to_string(msg.height) + ", point_step " + std::to_string(msg.point_step) +
                               ", row_step " + std::to_string(msg.row_step) + ") do not match its " +
                               std::to_string(msg.data.size()) + " bytes");
  const PointField* rgb = r.field("rgb") ? r.field("rgb") : r.field("rgba");
  const PointField *fr = r.field("r"), *fg = r.field("g"), *fb = r.field("b");
  if (rgb) {
    // Read as the four bytes PCL packs it in: a narrower declared type would be read past.
    if (r.size_of(rgb->datatype) != 4)
      fail(Exit::data, path, where + ": colour field " + text(rgb->name) + " is not 4 bytes (float32, uint32 or int32)");
    r.check_fits(*rgb);
  }
  const bool separate = !rgb && fr && fg && fb;
  if (separate)
    for (const PointField* f : {fr, fg, fb}) {
      if (f->datatype != PointField::UINT8)
        fail(Exit::data, path, where + ": colour field " + text(f->name) + " is not uint8");
      r.check_fits(*f);
    }
  const bool colored = rgb || separate;
  if (rep.indices.size() == 1) with_colors = colored;
  else if (with_colors != colored) fail(Exit::data, path, where + ": some of the clouds have colours and some do not");
  rep.organized = rep.organized || msg.height > 1;
  for (std::uint32_t row = 0; row < msg.height; ++row)
    for (std::uint32_t col = 0; col < msg.width; ++col) {
      const std::uint8_t* p = msg.data.data() + std::size_t(row) * msg.row_step + std::size_t(col) * msg.point_step;
      ++rep.points_in;
      const Eigen::Vector3d x(r.coordinate(*fx, p), r.coordinate(*fy, p), r.coordinate(*fz, p));
      if (!x.allFinite()) {  // a depth camera's "no return"
        ++rep.dropped_non_finite;
        continue;
      }
      pts.push_back(x);
      if (rgb) {
        // PCL packs 0x00RRGGBB into the bytes of a float32 (or a uint32).
        const std::uint32_t packed = r.load<std::uint32_t>(p + rgb->offset);
        cols.push_back({std::uint8_t(packed >> 16), std::uint8_t(packed >> 8), std::uint8_t(packed)});
      } else if (separate) {
        cols.push_back({p[fr->offset], p[fg->offset], p[fb->offset]});
      }
    }
}

}  // namespace

namespace {
Cloud import_cloud_here(const std::string& path, const CloudImport& o, CloudImportReport& rep) {
  const std::unique_ptr<Source> bag = open_source(path);
  const std::string topic = pick_topic(*bag, path, o.topic, "sensor_msgs/PointCloud2");
  rep.topic = topic;
  std::vector<Eigen::Vector3d> pts;
  std::vector<std::array<std::uint8_t, 3>> cols;
  bool with_colors = false;
  long n = 0;
  std::int64_t first_ns = 0;  // the topic's first receive time
  bag->each({topic}, [&](const Message& m) {
    first_ns = n++ == 0 ? m.receive_ns() : std::min(first_ns, m.receive_ns());
  });
  std::vector<long> want;
  if (o.all) {
    for (long k = 0; k < n; ++k) want.push_back(k);
  } else if (o.time_s) {
    // The message stamped nearest the time (header stamps, from the topic's first receive time).
    const double start = 1e-9 * double(first_ns);
    long best = -1, k = 0;
    double best_d = 0;
    bag->each({topic}, [&](const Message& m) {
      const auto msg = m.cloud();
      const double d = msg ? std::abs(seconds(msg->header.stamp) - start - *o.time_s) : 0;
      if (msg && (best < 0 || d < best_d)) best = k, best_d = d;
      ++k;
    });
    if (best >= 0) want.push_back(best);
  } else {
    for (long i : o.indices.empty() ? std::vector<long>{0} : o.indices) {
      const long k = i < 0 ? n + i : i;
      if (k < 0 || k >= n)
        fail(Exit::usage, path, topic + " has " + std::to_string(n) + " messages: no index " + std::to_string(i));
      want.push_back(k);
    }
  }
  if (want.empty()) fail(Exit::data, path, "no messages on " + topic);
  long at = 0;
  bag->each({topic}, [&](const Message& m) {
    for (std::size_t j = 0; j < want.size(); ++j) {
      if (want[j] != at) continue;
      const auto msg = m.cloud();
      const std::string where = topic + " message " + std::to_string(at);
      if (!msg) fail(Exit::data, path, where + " is not a sensor_msgs/PointCloud2");
      const std::string frame = text(msg->header.frame_id);
      if (rep.indices.empty()) rep.frame_id = frame;
      else if (frame != rep.frame_id)
        fail(Exit::data, path, where + " is in frame '" + frame + "', message " +
                                   std::to_string(rep.indices[0]) + " in '" + rep.frame_id +
                                   "': fusing needs one frame (import them one by one)");
      rep.indices.push_back(at);
      append_cloud(*msg, where, path, pts, cols, with_colors, rep);
    }
    ++at;
  });
  rep.colors = with_colors;
  if (pts.empty()) fail(Exit::data, path, topic + ": the cloud has no finite point");
  Cloud c;
  c.points.resize(Eigen::Index(pts.size()), 3);
  const Eigen::Isometry3d T = o.transform.value_or(Eigen::Isometry3d::Identity());
  for (std::size_t i = 0; i < pts.size(); ++i) c.points.row(Eigen::Index(i)) = (T * pts[i]).transpose();
  if (with_colors) {
    c.colors.resize(Eigen::Index(pts.size()), 3);
    for (std::size_t i = 0; i < cols.size(); ++i)
      for (int k = 0; k < 3; ++k) c.colors(Eigen::Index(i), k) = cols[i][std::size_t(k)];
  }
  return c;
}

}  // namespace

// rosbag_storage and cpp_common are not hardened: a damaged record header makes
// ros::Header::parse read past its buffer (ASan, fuzzed bytes). Each read of a ROS 1 bag runs
// once in a contained child first (tec/io/contain), so a fault there is exit 65 naming the bag.
// ROS 2 bags are read by tec's own checked reader (and sqlite3), once.
BagInfo list_bag(const std::string& path) {
  if (!detail::is_ros2(path)) io::contain(path, "damaged ROS bag: rosbag", "reading it", [&] { (void)list_bag_here(path); });
  return list_bag_here(path);
}

robot::Log import_log(const std::string& path, const robot::Chain& chain, const LogImport& o, LogImportReport& rep) {
  if (!detail::is_ros2(path)) io::contain(path, "damaged ROS bag: rosbag", "reading it", [&] {
    LogImportReport r;
    (void)import_log_here(path, chain, o, r);
  });
  return import_log_here(path, chain, o, rep);
}

Cloud import_cloud(const std::string& path, const CloudImport& o, CloudImportReport& rep) {
  if (!detail::is_ros2(path)) io::contain(path, "damaged ROS bag: rosbag", "reading it", [&] {
    CloudImportReport r;
    (void)import_cloud_here(path, o, r);
  });
  return import_cloud_here(path, o, rep);
}

}  // namespace tec::bag
