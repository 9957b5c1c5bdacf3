// tec-bag as a robot lab meets it: bags written here with Debian's rosbag C++ API, holding joint
// states, wrenches and clouds of known content, imported and checked value by value.
#include <gtest/gtest.h>

#include <geometry_msgs/WrenchStamped.h>
#include <rosbag/bag.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/PointCloud2.h>
#include <trajectory_msgs/JointTrajectory.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../unit/test_util.hpp"
#include "run.hpp"
#include "tec/io/bytes.hpp"
#include "tec/io/cloud_io.hpp"
#include "tec/io/h5.hpp"
#include "tec/robot/robot.hpp"
#include "tec/robot/robot.hpp"

using nlohmann::json;

namespace {

const std::int64_t kT0 = 1700000000LL * 1000000000LL + 123456789;  // a ROS stamp in ns since 1970
const char* kJoints[] = {"panda_joint1", "panda_joint2", "panda_joint3", "panda_joint4",
                         "panda_joint5", "panda_joint6", "panda_joint7"};

ros::Time stamp(std::int64_t ns) {
  ros::Time t;
  t.fromNSec(std::uint64_t(ns));
  return t;
}

// Joint i at sample time t (seconds since kT0): a pose the Panda can hold, moving slowly.
double q_of(int i, double t) {
  const double q0[] = {0.3, -0.5, 0.2, -2.0, 0.1, 1.7, 0.4};
  return q0[i] + 0.05 * std::sin(1.3 * t + i);
}
double dq_of(int i, double t) { return 0.05 * 1.3 * std::cos(1.3 * t + i); }
// The sensor's reading (what acts on it), component k in ROS order (fx fy fz tx ty tz), linear in t.
double w_of(int k, double t) { return 0.5 * (k + 1) + (k - 2.5) * t; }

struct BagSpec {
  int joint_messages = 50;
  std::int64_t joint_period_ns = 10000000;  // 100 Hz
  int wrench_messages = 50;
  std::int64_t wrench_period_ns = 10000000;
  std::int64_t wrench_offset_ns = 0;
  bool velocities = true;
  bool shuffled_names = true;  // names in another order, with the gripper's joints among them
  std::string wrench_frame = "panda_link8";
  bool with_wrench = true;
  std::vector<int> swap_pair;  // two joint-state messages written in the other's place
  std::int64_t gap_after = -1;  // message index after which 0.2 s is missing
  int drop_joint = -1;          // a joint the messages leave out
  bool efforts = false;         // an effort per joint (tau_of)
  int effortless = -1;          // a message without them
};

// The effort of joint i at time t.
double tau_of(int i, double t) { return 2.0 * (i + 1) - 3 * t; }

void write_joint_states(rosbag::Bag& bag, const BagSpec& s) {
  const int order[] = {3, 0, 6, 1, 5, 2, 4};
  for (int m = 0; m < s.joint_messages; ++m) {
    int k = m;
    if (s.swap_pair.size() == 2 && m == s.swap_pair[0]) k = s.swap_pair[1];
    if (s.swap_pair.size() == 2 && m == s.swap_pair[1]) k = s.swap_pair[0];
    std::int64_t ns = kT0 + k * s.joint_period_ns;
    if (s.gap_after >= 0 && k > s.gap_after) ns += 200000000;
    const double t = 1e-9 * double(ns - kT0);
    sensor_msgs::JointState js;
    js.header.stamp = stamp(ns);
    js.header.frame_id = "";
    if (s.shuffled_names) js.name.push_back("panda_finger_joint1");
    for (int j = 0; j < 7; ++j) {
      const int i = s.shuffled_names ? order[j] : j;
      if (i == s.drop_joint) continue;
      js.name.push_back(kJoints[i]);
      js.position.push_back(q_of(i, t));
      if (s.velocities) js.velocity.push_back(dq_of(i, t));
      if (s.efforts && m != s.effortless) js.effort.push_back(tau_of(i, t));
    }
    if (s.shuffled_names) {
      js.position.insert(js.position.begin(), 0.04);
      if (s.velocities) js.velocity.insert(js.velocity.begin(), 0.0);
      js.name.push_back("panda_finger_joint2");
      js.position.push_back(0.04);
      if (s.velocities) js.velocity.push_back(0.0);
      if (s.efforts && m != s.effortless) {
        js.effort.insert(js.effort.begin(), 0.0);
        js.effort.push_back(0.0);
      }
    }
    // Received in writing order (a late message's stamp is older than its neighbours').
    std::int64_t received = kT0 + m * s.joint_period_ns + 1000000;
    if (s.gap_after >= 0 && m > s.gap_after) received += 200000000;
    bag.write("/joint_states", stamp(received), js);
  }
}

void write_wrenches(rosbag::Bag& bag, const BagSpec& s) {
  for (int m = 0; m < s.wrench_messages; ++m) {
    const std::int64_t ns = kT0 + s.wrench_offset_ns + m * s.wrench_period_ns;
    const double t = 1e-9 * double(ns - kT0);
    geometry_msgs::WrenchStamped w;
    w.header.stamp = stamp(ns);
    w.header.frame_id = s.wrench_frame;
    w.wrench.force.x = w_of(0, t);
    w.wrench.force.y = w_of(1, t);
    w.wrench.force.z = w_of(2, t);
    w.wrench.torque.x = w_of(3, t);
    w.wrench.torque.y = w_of(4, t);
    w.wrench.torque.z = w_of(5, t);
    bag.write("/ft_sensor/wrench", w.header.stamp, w);
  }
}

// A PointCloud2 of width × height points; point p at (p, 2p, 3p) mm except those in `nan_at`.
sensor_msgs::PointCloud2 cloud_message(std::uint32_t width, std::uint32_t height, bool packed_rgb, bool f64,
                                       const std::vector<int>& nan_at, const std::string& frame, std::int64_t ns,
                                       double offset = 0) {
  sensor_msgs::PointCloud2 c;
  c.header.stamp = stamp(ns);
  c.header.frame_id = frame;
  c.width = width;
  c.height = height;
  const std::uint32_t cs = f64 ? 8 : 4;
  const auto add = [&](const std::string& name, std::uint32_t offset_bytes, std::uint8_t type) {
    sensor_msgs::PointField f;
    f.name = name;
    f.offset = offset_bytes;
    f.datatype = type;
    f.count = 1;
    c.fields.push_back(f);
  };
  const std::uint8_t ct = f64 ? sensor_msgs::PointField::FLOAT64 : sensor_msgs::PointField::FLOAT32;
  add("x", 0, ct);
  add("y", cs, ct);
  add("z", 2 * cs, ct);
  std::uint32_t step = 3 * cs;
  if (packed_rgb) {
    add("rgb", step, sensor_msgs::PointField::FLOAT32);
    step += 4;
  } else {
    add("r", step, sensor_msgs::PointField::UINT8);
    add("g", step + 1, sensor_msgs::PointField::UINT8);
    add("b", step + 2, sensor_msgs::PointField::UINT8);
    step += 4;  // one byte of padding, as drivers align
  }
  c.point_step = step;
  c.row_step = step * width;
  c.is_bigendian = false;
  c.is_dense = nan_at.empty();
  c.data.assign(std::size_t(c.row_step) * height, 0);
  for (std::uint32_t p = 0; p < width * height; ++p) {
    std::uint8_t* at = c.data.data() + std::size_t(p) * step;
    const bool hole = std::find(nan_at.begin(), nan_at.end(), int(p)) != nan_at.end();
    for (int k = 0; k < 3; ++k) {
      const double v = hole ? std::numeric_limits<double>::quiet_NaN() : offset + 0.001 * (k + 1) * p;
      if (f64) std::memcpy(at + k * cs, &v, 8);
      else {
        const float fv = float(v);
        std::memcpy(at + k * cs, &fv, 4);
      }
    }
    const std::uint8_t r = std::uint8_t(10 + p), g = std::uint8_t(100 + p), b = std::uint8_t(200 - p);
    if (packed_rgb) {
      const std::uint32_t packedv = (std::uint32_t(r) << 16) | (std::uint32_t(g) << 8) | b;
      std::memcpy(at + 3 * cs, &packedv, 4);
    } else {
      at[3 * cs] = r;
      at[3 * cs + 1] = g;
      at[3 * cs + 2] = b;
    }
  }
  return c;
}

std::string write_bag(const std::string& path, const BagSpec& s, bool with_cloud = true) {
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  write_joint_states(bag, s);
  if (s.with_wrench) write_wrenches(bag, s);
  if (with_cloud) {
    const sensor_msgs::PointCloud2 c = cloud_message(4, 3, true, false, {1, 7}, "camera_depth_optical_frame", kT0);
    bag.write("/camera/depth/points", c.header.stamp, c);
  }
  bag.close();
  return path;
}

tec::h5::RowMatrixXd matrix(const std::string& file, const std::string& dataset) {
  return tec::h5::File::open(file).read_matrix(dataset);
}

}  // namespace

TEST(CliBag, ListShowsTopicsTypesCountsAndRates) {
  TempDir d;
  write_bag(d / "b.bag", BagSpec{});
  const RunResult r = run_tool("tec-bag", {"list", d / "b.bag"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("\n/joint_states         sensor_msgs/JointState             50    100.000      0.001      0.491\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("101 messages on 3 topics"), std::string::npos) << r.out;
  const RunResult j = run_tool("tec-bag", {"list", d / "b.bag", "--json"});
  ASSERT_EQ(j.status, 0) << j.err;
  const json s = json::parse(j.out)["bag"];
  ASSERT_EQ(s["topics"].size(), 3u);
  const json js = s["topics"][2];  // by name
  EXPECT_EQ(js["topic"], "/joint_states");
  EXPECT_EQ(js["messages"], 50);
  EXPECT_NEAR(js["rate_hz"].get<double>(), 100, 1e-9);
  EXPECT_NEAR(s["duration_s"].get<double>(), 0.491, 1e-12);  // the joint states arrive 1 ms after their stamps
  EXPECT_EQ(s["topics"][0]["type"], "sensor_msgs/PointCloud2");
  // From a pipe: the bag is spooled (its index is at its end).
  const RunResult p = run_tool("tec-bag", {"list", "-", "--json"}, tec::io::read_all(d / "b.bag"));
  ASSERT_EQ(p.status, 0) << p.err;
  EXPECT_EQ(json::parse(p.out)["bag"]["topics"], s["topics"]);
}

TEST(CliBag, LogMapsJointsByNameNegatesTheReactionAndPutsTorqueFirst) {
  TempDir d;
  write_bag(d / "b.bag", BagSpec{});
  const RunResult r = run_tool("tec-bag", {"log", d / "b.bag", "-o", d / "log.h5", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const json s = json::parse(r.out);
  EXPECT_EQ(s["samples"], 50);
  EXPECT_EQ(s["import"]["ignored_joints"], json({"panda_finger_joint1", "panda_finger_joint2"}));
  EXPECT_EQ(s["import"]["t0_ns"], kT0);
  EXPECT_EQ(s["import"]["velocities_differentiated"], false);
  EXPECT_EQ(s["settings"]["wrench_frame"], "sensor");
  const tec::h5::File f = tec::h5::File::open(d / "log.h5");
  const Eigen::VectorXd t = f.read_vector("/track/t");
  const tec::h5::RowMatrixXd q = f.read_matrix("/track/q"), dq = f.read_matrix("/track/dq"),
                         w = f.read_matrix("/track/wrench_measured");
  EXPECT_EQ(f.attr("/track", "t0_ns").get<std::int64_t>(), kT0);
  ASSERT_EQ(q.rows(), 50);
  ASSERT_EQ(q.cols(), 7);
  for (Eigen::Index n = 0; n < 50; ++n) {
    EXPECT_NEAR(t[n], 0.01 * double(n), 1e-12);  // seconds since the first stamp, not ns since 1970
    for (int i = 0; i < 7; ++i) {
      EXPECT_EQ(q(n, i), q_of(i, t[n])) << n << " " << i;
      EXPECT_EQ(dq(n, i), dq_of(i, t[n]));
    }
    // (τ, f) the tool exerts: the sensor's reading negated, torque first.
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(w(n, k), -w_of(k + 3, t[n]), 1e-12);
      EXPECT_NEAR(w(n, k + 3), -w_of(k, t[n]), 1e-12);
    }
  }
  // Already what the tool exerts: no sign change.
  ASSERT_EQ(run_tool("tec-bag", {"log", d / "b.bag", "-o", d / "ex.h5", "--wrench-sign", "exerted"}).status, 0);
  const tec::h5::RowMatrixXd we = matrix(d / "ex.h5", "/track/wrench_measured");
  EXPECT_EQ(we, -w);
}

// Issue 33: --effort applied takes the joint states' effort as the torques applied (what replay
// compares with), by name as the positions; without it there are none; one message without
// them is refused.
TEST(CliBag, EffortAppliedIsTheLogsAppliedTorquesByJointName) {
  TempDir d;
  BagSpec b;
  b.efforts = true;
  write_bag(d / "b.bag", b, false);
  const RunResult r = run_tool("tec-bag", {"log", d / "b.bag", "-o", d / "log.h5", "--effort", "applied", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["import"]["effort"], "applied");
  const tec::h5::File f = tec::h5::File::open(d / "log.h5");
  const Eigen::VectorXd t = f.read_vector("/track/t");
  const tec::h5::RowMatrixXd tau = f.read_matrix("/track/tau_applied");
  ASSERT_EQ(tau.rows(), 50);
  ASSERT_EQ(tau.cols(), 7);
  for (Eigen::Index n = 0; n < 50; ++n)
    for (int i = 0; i < 7; ++i) EXPECT_EQ(tau(n, i), tau_of(i, t[n])) << n << " " << i;
  ASSERT_EQ(run_tool("tec-bag", {"log", d / "b.bag", "-o", d / "none.h5", "-q"}).status, 0);
  EXPECT_FALSE(tec::h5::File::open(d / "none.h5").has("/track/tau_applied"));
  b.effortless = 7;
  write_bag(d / "c.bag", b, false);
  const RunResult gap = run_tool("tec-bag", {"log", d / "c.bag", "-o", d / "gap.h5", "--effort", "applied"});
  EXPECT_EQ(gap.status, 65);
  EXPECT_EQ(gap.err, "tec-bag: error: " + (d / "c.bag") + ": --effort applied: not every message on /joint_states has an effort per joint\n");
  EXPECT_FALSE(std::filesystem::exists(d / "gap.h5"));
}

TEST(CliBag, LogResamplesTheWrenchOntoTheJointStateClock) {
  TempDir d;
  BagSpec b;
  b.joint_messages = 40;  // 100 Hz joint states
  b.wrench_messages = 420;
  b.wrench_period_ns = 1000000;  // a 1 kHz sensor, starting 15.3 ms later
  b.wrench_offset_ns = 15300000;
  write_bag(d / "b.bag", b, false);
  const RunResult r = run_tool("tec-bag", {"log", d / "b.bag", "-o", d / "log.h5", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const json s = json::parse(r.out)["import"];
  // Stamps 0 and 10 ms lie before the first wrench: dropped, not extrapolated.
  EXPECT_EQ(s["trimmed_samples"], 2);
  EXPECT_EQ(s["t0_ns"], kT0 + 20000000);
  EXPECT_NE(r.err.find("2 joint state(s) outside the wrench messages' time span dropped"), std::string::npos) << r.err;
  const tec::h5::File f = tec::h5::File::open(d / "log.h5");
  const Eigen::VectorXd t = f.read_vector("/track/t");
  const tec::h5::RowMatrixXd q = f.read_matrix("/track/q"), w = f.read_matrix("/track/wrench_measured");
  ASSERT_EQ(t.size(), 38);
  for (Eigen::Index n = 0; n < t.size(); ++n) {
    const double abs_t = 0.02 + 0.01 * double(n);  // since kT0
    EXPECT_NEAR(t[n], 0.01 * double(n), 1e-12);
    EXPECT_EQ(q(n, 0), q_of(0, abs_t));
    // The wrench is linear in time: interpolation between the 1 kHz samples is exact.
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(w(n, k), -w_of(k + 3, abs_t), 1e-9) << n;
      EXPECT_NEAR(w(n, k + 3), -w_of(k, abs_t), 1e-9) << n;
    }
  }
}

TEST(CliBag, LogOnTheWrenchClockInterpolatesTheJoints) {
  TempDir d;
  BagSpec b;
  b.joint_messages = 40;  // 100 Hz joint states, a 1 kHz sensor from 15.3 ms
  b.wrench_messages = 420;
  b.wrench_period_ns = 1000000;
  b.wrench_offset_ns = 15300000;
  write_bag(d / "b.bag", b, false);
  const RunResult r = run_tool("tec-bag", {"log", d / "b.bag", "-o", d / "log.h5", "--clock", "wrench", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const json s = json::parse(r.out);
  // Wrenches after the last joint state (390 ms) are dropped: 15.3 … 389.3 ms are kept.
  EXPECT_EQ(s["samples"], 375);
  EXPECT_EQ(s["import"]["trimmed_samples"], 45);
  EXPECT_EQ(s["import"]["t0_ns"], kT0 + 15300000);
  EXPECT_EQ(s["settings"]["clock"], "wrench");
  EXPECT_NE(r.err.find("45 wrench message(s) outside the joint states' time span dropped"), std::string::npos) << r.err;
  const tec::h5::File f = tec::h5::File::open(d / "log.h5");
  const Eigen::VectorXd t = f.read_vector("/track/t");
  const tec::h5::RowMatrixXd q = f.read_matrix("/track/q"), dq = f.read_matrix("/track/dq"),
                             w = f.read_matrix("/track/wrench_measured");
  for (Eigen::Index n = 0; n < t.size(); ++n) {
    const double abs_t = 0.0153 + 0.001 * double(n);
    EXPECT_NEAR(t[n], 0.001 * double(n), 1e-12);
    EXPECT_NEAR(w(n, 5), -w_of(2, abs_t), 1e-12);  // the sensor's own samples, not interpolated
    // Linear interpolation of q = q0 + 0.05 sin(1.3 t + i) at 100 Hz: error ≤ h² q'' / 8 ≈ 1.1e-6.
    for (int i = 0; i < 7; ++i) {
      EXPECT_NEAR(q(n, i), q_of(i, abs_t), 1.2e-6) << n << " " << i;
      EXPECT_NEAR(dq(n, i), dq_of(i, abs_t), 1e-5) << n << " " << i;
    }
  }
}

TEST(CliBag, LogDifferentiatesMissingVelocitiesAndReportsGapsAndLateMessages) {
  TempDir d;
  BagSpec b;
  b.velocities = false;
  b.swap_pair = {10, 11};
  b.gap_after = 30;
  b.wrench_messages = 80;
  write_bag(d / "b.bag", b, false);
  const RunResult r = run_tool("tec-bag", {"log", d / "b.bag", "-o", d / "log.h5", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const json s = json::parse(r.out)["import"];
  EXPECT_EQ(s["velocities_differentiated"], true);
  EXPECT_EQ(s["out_of_order"], 1);
  EXPECT_EQ(s["gaps"], 1);
  EXPECT_NEAR(s["longest_gap_s"].get<double>(), 0.21, 1e-9);
  EXPECT_NEAR(s["longest_gap_at_s"].get<double>(), 0.30, 1e-9);
  EXPECT_NE(r.err.find("1 gap(s) in the joint states, the longest 0.2100 s at t = 0.3000 s"), std::string::npos) << r.err;
  const tec::h5::File f = tec::h5::File::open(d / "log.h5");
  const Eigen::VectorXd t = f.read_vector("/track/t");
  const tec::h5::RowMatrixXd dq = f.read_matrix("/track/dq");
  for (Eigen::Index n = 1; n < t.size(); ++n) EXPECT_GT(t[n], t[n - 1]);  // sorted by stamp
  // Central differences of q = q0 + 0.05 sin(1.3 t + i) at 100 Hz: error ~ q''' h² / 6.
  for (Eigen::Index n = 1; n + 1 < t.size(); ++n)
    if (t[n + 1] - t[n - 1] < 0.03) {
      for (int i = 0; i < 7; ++i) EXPECT_NEAR(dq(n, i), dq_of(i, t[n]), 3e-6) << n << " " << i;
    }
  // --quiet silences the warnings, not the errors.
  const RunResult qr = run_tool("tec-bag", {"log", d / "b.bag", "-o", d / "q.h5", "--quiet"});
  ASSERT_EQ(qr.status, 0);
  EXPECT_EQ(qr.err, "");
}

TEST(CliBag, BaseFrameWrenchIsTurnedIntoTheSensorsAxes) {
  TempDir d;
  BagSpec b;
  b.wrench_frame = "panda_link0";  // Franka's O_F_ext_hat_K
  write_bag(d / "b.bag", b, false);
  const RunResult r = run_tool("tec-bag", {"log", d / "b.bag", "-o", d / "log.h5", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["settings"]["wrench_frame"], "base");
  const tec::robot::Chain chain = tec::robot::load_urdf(tec::robot::default_robot(), "panda_link0", "panda_link8");
  const tec::h5::RowMatrixXd w = matrix(d / "log.h5", "/track/wrench_measured");
  const Eigen::VectorXd t = tec::h5::File::open(d / "log.h5").read_vector("/track/t");
  for (Eigen::Index n = 0; n < t.size(); n += 7) {
    Eigen::VectorXd q(7);
    for (int i = 0; i < 7; ++i) q[i] = q_of(i, t[n]);
    const Eigen::Matrix3d R = tec::robot::flange_pose(chain, q).linear();
    const Eigen::Vector3d f_base(-w_of(0, t[n]), -w_of(1, t[n]), -w_of(2, t[n]));
    const Eigen::Vector3d tau_base(-w_of(3, t[n]), -w_of(4, t[n]), -w_of(5, t[n]));
    EXPECT_TRUE(w.row(n).tail<3>().transpose().isApprox(R.transpose() * f_base, 1e-12)) << n;
    EXPECT_TRUE(w.row(n).head<3>().transpose().isApprox(R.transpose() * tau_base, 1e-12)) << n;
    // The force's size survives the turn; its components do not.
    EXPECT_NEAR(w.row(n).tail<3>().norm(), f_base.norm(), 1e-12);
  }
  EXPECT_EQ(r.err, "");
  // A frame auto cannot place (Franka's stiffness frame): taken in the tip's axes, with a warning.
  BagSpec k;
  k.wrench_frame = "panda_K";
  write_bag(d / "k.bag", k, false);
  const RunResult rk = run_tool("tec-bag", {"log", d / "k.bag", "-o", d / "k.h5"});
  ASSERT_EQ(rk.status, 0) << rk.err;
  EXPECT_NE(rk.err.find("frame_id 'panda_K' is neither the base (panda_link0) nor the tip (panda_link8)"), std::string::npos)
      << rk.err;
  // Told it is a flange sensor, the same messages are taken as they are.
  ASSERT_EQ(run_tool("tec-bag", {"log", d / "b.bag", "-o", d / "s.h5", "--wrench-frame", "sensor"}).status, 0);
  const tec::h5::RowMatrixXd ws = matrix(d / "s.h5", "/track/wrench_measured");
  EXPECT_NEAR(ws(0, 3), -w_of(0, 0), 1e-12);
  EXPECT_GT((ws - w).norm(), 0.1);
}

TEST(CliBag, ReplayOfTheImportedLogEqualsReplayOfTheSameDataWrittenByHand) {
  TempDir d;
  const std::string cover = cylinder_run(d.path().string(), 60);
  ASSERT_FALSE(cover.empty());
  BagSpec b;
  b.joint_messages = b.wrench_messages = 60;
  write_bag(d / "b.bag", b, false);
  ASSERT_EQ(run_tool("tec-bag", {"log", d / "b.bag", "-o", d / "log.h5", "--tool", "0,0,0.1", "--object-pose",
                                 "0.5,0,0.2,3.14159,0,0"})
                .status,
            0);
  // What a user would write from the same bag by hand: seconds since the first stamp, the
  // chain's joint order, (τ, f) the tool exerts.
  std::ostringstream csv;
  csv.precision(17);
  csv << "t";
  for (int i = 1; i <= 7; ++i) csv << ",q" << i;
  for (int i = 1; i <= 7; ++i) csv << ",dq" << i;
  csv << ",tx,ty,tz,fx,fy,fz\n";
  for (int m = 0; m < 60; ++m) {
    const double t = 1e-9 * double(std::int64_t(m) * 10000000);
    csv << t;
    for (int i = 0; i < 7; ++i) csv << "," << q_of(i, t);
    for (int i = 0; i < 7; ++i) csv << "," << dq_of(i, t);
    for (int k = 3; k < 6; ++k) csv << "," << -w_of(k, t);
    for (int k = 0; k < 3; ++k) csv << "," << -w_of(k, t);
    csv << "\n";
  }
  std::ofstream(d / "hand.csv") << csv.str();
  const RunResult a = run_tool("tec-track", {"replay", "--log", d / "log.h5", "--cover", cover, "-o", d / "ra.h5", "--json"});
  ASSERT_EQ(a.status, 0) << a.err;
  const RunResult h = run_tool("tec-track", {"replay", "--log", d / "hand.csv", "--cover", cover, "--tool", "0,0,0.1",
                                             "--object-pose", "0.5,0,0.2,3.14159,0,0", "-o", d / "rh.h5", "--json"});
  ASSERT_EQ(h.status, 0) << h.err;
  const json ja = json::parse(a.out), jh = json::parse(h.out);
  EXPECT_EQ(ja["settings"]["tool_from"], "log");
  EXPECT_EQ(ja["settings"]["object_pose_from"], "log");
  for (const char* k : {"angle_error_rad", "distance_error_m", "force_error_n", "max_torque_nm"}) EXPECT_EQ(ja[k], jh[k]) << k;
  for (const char* ds : {"/track/t", "/track/q", "/track/dq", "/track/wrench_measured", "/track/tau", "/track/w_force",
                         "/track/target_point"})
    EXPECT_EQ(matrix(d / "ra.h5", ds), matrix(d / "rh.h5", ds)) << ds;
}

TEST(CliBag, BrokenBagsGetOneLineAndNoOutput) {
  TempDir d;
  write_bag(d / "b.bag", BagSpec{});
  BagSpec nw;
  nw.with_wrench = false;
  write_bag(d / "nowrench.bag", nw);
  BagSpec six;
  six.drop_joint = 4;
  write_bag(d / "six.bag", six);
  const std::string bytes = tec::io::read_all(d / "b.bag");
  std::ofstream(d / "truncated.bag", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  std::ofstream(d / "text.bag") << "t,q1\n0,1\n";
  struct Case {
    std::vector<std::string> args;
    int status;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"log", d / "nowrench.bag"}, 65, "no geometry_msgs/WrenchStamped topic in the bag"},
      {{"log", d / "b.bag", "--wrench", "/ft"}, 65, "no topic /ft in the bag"},
      {{"log", d / "b.bag", "--wrench", "/joint_states"}, 65,
       "topic /joint_states holds sensor_msgs/JointState, not geometry_msgs/WrenchStamped"},
      {{"log", d / "truncated.bag"}, 65, "truncated.bag"},
      {{"log", d / "text.bag"}, 65, "not a readable ROS bag"},
      {{"log", d / "missing.bag"}, 66, "cannot open"},
      {{"log", d / "six.bag"}, 65, "/joint_states message 0 has no joint 'panda_joint5' of the robot"},
      {{"cloud", d / "nowrench.bag", "--index", "3"}, 64, "has 1 messages: no index 3"},
      {{"cloud", d / "truncated.bag"}, 65, "truncated.bag"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = c.args;
    const std::string out = d / (c.args[0] == "log" ? "out.h5" : "out.ply");
    args.insert(args.end(), {"-o", out});
    const RunResult r = run_tool("tec-bag", args);
    EXPECT_EQ(r.status, c.status) << c.message << ": " << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << c.message;
  }
  EXPECT_EQ(d.files(), (std::vector<std::string>{"b.bag", "nowrench.bag", "six.bag", "text.bag", "truncated.bag"}));
}

TEST(CliBag, CloudKeepsFinitePointsAndColoursOrganizedOrNot) {
  TempDir d;
  {
    rosbag::Bag bag(d / "c.bag", rosbag::bagmode::Write);
    // Organized 4 × 3, packed float32 rgb, two holes; then unorganized float64 with r g b.
    bag.write("/points", stamp(kT0), cloud_message(4, 3, true, false, {1, 7}, "cam", kT0));
    bag.write("/points", stamp(kT0 + 500000000), cloud_message(5, 1, false, true, {}, "cam", kT0 + 500000000, 1.0));
    bag.write("/points", stamp(kT0 + 1000000000), cloud_message(5, 1, false, true, {0}, "other", kT0 + 1000000000));
  }
  const RunResult r = run_tool("tec-bag", {"cloud", d / "c.bag", "-o", d / "a.ply", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const json s = json::parse(r.out);
  EXPECT_EQ(s["points"], 10);
  EXPECT_EQ(s["import"]["dropped_non_finite"], 2);
  EXPECT_EQ(s["import"]["organized"], true);
  EXPECT_NE(r.err.find("2 of 12 points had no finite coordinates"), std::string::npos) << r.err;
  const tec::Cloud a = tec::io::read_cloud(d / "a.ply");
  ASSERT_EQ(a.size(), 10);
  ASSERT_TRUE(a.has_colors());
  // Point 2 of the message is row 1 of the cloud (point 1 was a hole).
  EXPECT_NEAR(a.points(1, 0), 0.002, 1e-9);
  EXPECT_NEAR(a.points(1, 2), 0.006, 1e-9);
  EXPECT_EQ(int(a.colors(1, 0)), 12);
  EXPECT_EQ(int(a.colors(1, 1)), 102);
  EXPECT_EQ(int(a.colors(1, 2)), 198);
  // The second message by time (0.5 s after the start), float64 with separate r g b, to HDF5.
  const RunResult b = run_tool("tec-bag", {"cloud", d / "c.bag", "--time", "0.4", "-o", d / "b.h5", "--json"});
  ASSERT_EQ(b.status, 0) << b.err;
  EXPECT_EQ(json::parse(b.out)["import"]["messages"], json({1}));
  const tec::Cloud bc = tec::io::read_cloud(d / "b.h5");
  ASSERT_EQ(bc.size(), 5);
  EXPECT_DOUBLE_EQ(bc.points(4, 2), 1.0 + 0.012);
  EXPECT_EQ(int(bc.colors(4, 2)), 196);
  // Two messages of one frame fused, moved by the transform; two frames are refused.
  const RunResult f = run_tool("tec-bag", {"cloud", d / "c.bag", "--index", "0,1", "--transform", "0,0,1", "-o", d / "f.ply"});
  ASSERT_EQ(f.status, 0) << f.err;
  const tec::Cloud fc = tec::io::read_cloud(d / "f.ply");
  ASSERT_EQ(fc.size(), 15);
  EXPECT_NEAR(fc.points(0, 2), 1.0, 1e-6);
  EXPECT_NEAR(fc.points(14, 2), 2.012, 1e-6);
  const RunResult two = run_tool("tec-bag", {"cloud", d / "c.bag", "--all", "-o", d / "g.ply"});
  EXPECT_EQ(two.status, 65);
  EXPECT_NE(two.err.find("message 2 is in frame 'other', message 0 in 'cam'"), std::string::npos) << two.err;
  EXPECT_FALSE(std::filesystem::exists(d / "g.ply"));
  // The last message, from a pipe, to PLY on standard output.
  const RunResult l = run_tool("tec-bag", {"cloud", "-", "--index", "-1", "-o", "-", "--quiet"}, tec::io::read_all(d / "c.bag"));
  ASSERT_EQ(l.status, 0) << l.err;
  EXPECT_EQ(l.out.rfind("ply\n", 0), 0u);
  EXPECT_NE(l.out.find("element vertex 4"), std::string::npos);
}

TEST(CliBag, CloudReadsBigEndianMessages) {
  TempDir d;
  sensor_msgs::PointCloud2 c = cloud_message(3, 1, true, false, {}, "cam", kT0);
  // The same values with every 4-byte field stored big-endian.
  for (std::size_t p = 0; p < 3; ++p)
    for (std::size_t k = 0; k < 4; ++k) std::reverse(c.data.begin() + long(p * 16 + k * 4), c.data.begin() + long(p * 16 + k * 4 + 4));
  c.is_bigendian = true;
  {
    rosbag::Bag bag(d / "be.bag", rosbag::bagmode::Write);
    bag.write("/points", stamp(kT0), c);
  }
  ASSERT_EQ(run_tool("tec-bag", {"cloud", d / "be.bag", "-o", d / "be.ply"}).status, 0);
  const tec::Cloud be = tec::io::read_cloud(d / "be.ply");
  ASSERT_EQ(be.size(), 3);
  EXPECT_NEAR(be.points(2, 1), 0.004, 1e-9);
  EXPECT_EQ(int(be.colors(2, 0)), 12);
}

TEST(CliBag, HelpVersionAndUsage) {
  const RunResult h = run_tool("tec-bag", {"--help"});
  EXPECT_EQ(h.status, 0);
  EXPECT_NE(h.out.find("Usage: tec-bag"), std::string::npos);
  EXPECT_NE(h.out.find("Exit status: 0 ok, 64 usage"), std::string::npos);
  const RunResult lh = run_tool("tec-bag", {"log", "--help"});
  EXPECT_EQ(lh.status, 0);
  EXPECT_NE(lh.out.find("--wrench-frame"), std::string::npos) << lh.out;
  EXPECT_EQ(run_tool("tec-bag", {"--version"}).out, "tec-bag (tec) 0.1.0\n");
  const RunResult none = run_tool("tec-bag", {});
  EXPECT_EQ(none.status, 64);
  TempDir d;
  write_bag(d / "b.bag", BagSpec{});
  const RunResult bad = run_tool("tec-bag", {"log", d / "b.bag", "-o", d / "o.h5", "--wrench-frame", "world"});
  EXPECT_EQ(bad.status, 64);
  EXPECT_EQ(bad.err, "tec-bag: error: --wrench-frame must be auto, sensor or base\n");
  const RunResult two = run_tool("tec-bag", {"cloud", d / "b.bag", "-o", d / "o.ply", "--all", "--index", "0"});
  EXPECT_EQ(two.status, 64);
  EXPECT_FALSE(std::filesystem::exists(d / "o.h5"));
}

// Damaged bytes anywhere (record lengths, chunk headers, message data): an answer or exit 65
// naming the file, never a signal or another code.
TEST(CliBag, CorruptedBagsFailCleanly) {
  TempDir d;
  BagSpec b;
  b.joint_messages = b.wrench_messages = 300;
  write_bag(d / "b.bag", b);
  const std::string good = tec::io::read_all(d / "b.bag");
  std::uint64_t state = 12345;
  const auto next = [&] { return (state = state * 6364136223846793005ULL + 1442695040888963407ULL) >> 33; };
  int failures = 0;
  for (int round = 0; round < 24; ++round) {
    std::string bytes = good;
    const int flips = round % 3 == 0 ? 1 : round % 3 == 1 ? 8 : 64;
    for (int k = 0; k < flips; ++k) bytes[next() % bytes.size()] = char(next() & 0xff);
    std::ofstream(d / "c.bag", std::ios::binary) << bytes;
    for (const char* cmd : {"log", "cloud", "list"}) {
      std::vector<std::string> args = {cmd, d / "c.bag"};
      if (std::string(cmd) != "list") args.insert(args.end(), {"-o", d / (std::string(cmd) == "log" ? "o.h5" : "o.ply")});
      const RunResult r = run_tool("tec-bag", args);
      EXPECT_TRUE(r.status == 0 || r.status == 65) << cmd << " round " << round << ": " << r.status << " " << r.err;
      if (r.status == 65) {
        ++failures;
        EXPECT_EQ(r.err.rfind("tec-bag: error: " + d / "c.bag" + ": ", 0), 0u) << r.err;
      }
    }
    std::filesystem::remove(d / "o.h5");
    std::filesystem::remove(d / "o.ply");
  }
  EXPECT_GT(failures, 8);  // the damage was seen, not skipped
}

// One message claiming 33 million joint names (a flipped byte in its array length): refused at
// once, not after building a gigabyte of empty strings.
TEST(CliBag, AnArrayLengthLargerThanItsMessageIsRefusedAtOnce) {
  TempDir d;
  write_bag(d / "b.bag", BagSpec{}, false);
  std::string bytes = tec::io::read_all(d / "b.bag");
  const std::string names = std::string("\x09\x00\x00\x00\x13\x00\x00\x00", 8) + "panda_finger_joint1";
  const std::size_t at = bytes.find(names, bytes.size() / 2);
  ASSERT_NE(at, std::string::npos);
  bytes.replace(at, 4, std::string("\x00\x00\x00\x02", 4));  // 0x02000000 names
  std::ofstream(d / "c.bag", std::ios::binary) << bytes;
  const RunResult r = run_tool("tec-bag", {"log", d / "c.bag", "-o", d / "o.h5"});
  EXPECT_EQ(r.status, 65);
  EXPECT_NE(r.err.find("damaged ROS bag: message on /joint_states holds an array length larger than the message"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(d / "o.h5"));
}

// ---- ROS 2 bags: testdata/ros2 holds the bag write_bag(BagSpec{}) makes, written by Foxglove's
// MCAP and ROS 2 CDR libraries (tests/ros2/make_fixtures.mjs): a bag directory (MCAP, zstd
// chunks), single MCAP files with lz4 and without chunks, and a sqlite3 bag directory. Each
// imports as the ROS 1 bag does.
namespace {

const std::string kRos2 = std::string(TEC_TESTDATA) + "/ros2/";
const char* kRos2Bags[] = {"spec_mcap", "spec_lz4.mcap", "spec_plain.mcap", "spec_db3"};

}  // namespace

TEST(CliBag, Ros2BagsListTheirTopicsAsTheRos1BagDoes) {
  TempDir d;
  write_bag(d / "b.bag", BagSpec{});
  const json one = json::parse(run_tool("tec-bag", {"list", d / "b.bag", "--json"}).out)["bag"];
  for (const char* name : kRos2Bags) {
    const RunResult r = run_tool("tec-bag", {"list", kRos2 + name, "--json"});
    ASSERT_EQ(r.status, 0) << name << ": " << r.err;
    const json two = json::parse(r.out)["bag"];
    EXPECT_EQ(two["format"], std::string(name) == "spec_db3" ? "ROS 2 bag (sqlite3)" : "ROS 2 bag (mcap)") << name;
    ASSERT_EQ(two["topics"].size(), 3u) << name;
    for (std::size_t k = 0; k < 3; ++k) {
      const json &a = one["topics"][k], &b = two["topics"][k];
      EXPECT_EQ(b["topic"], a["topic"]) << name;
      EXPECT_EQ(b["messages"], a["messages"]) << name;
      EXPECT_EQ(b["first_s"], a["first_s"]) << name;
      EXPECT_EQ(b["last_s"], a["last_s"]) << name;
      EXPECT_NEAR(b["rate_hz"].get<double>(), a["rate_hz"].get<double>(), 1e-9) << name;
      // ROS 2 spells types with /msg/.
      std::string type = a["type"];
      type.insert(type.find('/'), "/msg");
      EXPECT_EQ(b["type"], type) << name;
    }
    EXPECT_EQ(two["duration_s"], one["duration_s"]) << name;
  }
  EXPECT_EQ(one["format"], "ROS 1 bag");
}

TEST(CliBag, Ros2BagsImportTheSameLogAndCloudAsTheRos1Bag) {
  TempDir d;
  write_bag(d / "b.bag", BagSpec{});
  ASSERT_EQ(run_tool("tec-bag", {"log", d / "b.bag", "-o", d / "one.h5"}).status, 0);
  ASSERT_EQ(run_tool("tec-bag", {"cloud", d / "b.bag", "-o", d / "one.ply"}).status, 0);
  for (const char* name : kRos2Bags) {
    const RunResult r = run_tool("tec-bag", {"log", kRos2 + name, "-o", d / "two.h5", "--json"});
    ASSERT_EQ(r.status, 0) << name << ": " << r.err;
    const json s = json::parse(r.out);
    EXPECT_EQ(s["import"]["t0_ns"], kT0) << name;
    EXPECT_EQ(s["import"]["ignored_joints"], json({"panda_finger_joint1", "panda_finger_joint2"})) << name;
    // JavaScript's sin and cos may differ from glibc's in the last bit.
    const RunResult diff = run_tool("tec-diff", {d / "two.h5", d / "one.h5", "--rtol", "1e-14", "--atol", "1e-15", "--ignore", "source"});
    EXPECT_EQ(diff.status, 0) << name << ": " << diff.err;
    const RunResult c = run_tool("tec-bag", {"cloud", kRos2 + name, "-o", d / "two.ply"});
    ASSERT_EQ(c.status, 0) << name << ": " << c.err;
    EXPECT_EQ(run_tool("tec-diff", {d / "two.ply", d / "one.ply", "--rtol", "0", "--atol", "0"}).status, 0) << name;
  }
  // A single storage file from a pipe (spooled, then recognized by its first bytes).
  const RunResult p = run_tool("tec-bag", {"list", "-", "--json"}, tec::io::read_all(kRos2 + "spec_lz4.mcap"));
  ASSERT_EQ(p.status, 0) << p.err;
  EXPECT_EQ(json::parse(p.out)["bag"]["topics"].size(), 3u);
}

// Truncated and damaged storage files, a directory that is no bag, metadata naming a missing
// file: exit 65 with one line naming the file, nothing written.
TEST(CliBag, DamagedRos2BagsFailCleanly) {
  TempDir d;
  const auto expect_65 = [&](const std::string& bag, const std::string& names, const std::string& says) {
    for (const char* cmd : {"log", "cloud", "list"}) {
      std::vector<std::string> args = {cmd, bag};
      if (std::string(cmd) != "list") args.insert(args.end(), {"-o", d / "o.h5"});
      const RunResult r = run_tool("tec-bag", args);
      EXPECT_EQ(r.status, 65) << bag << " " << cmd << ": " << r.err;
      EXPECT_EQ(r.err.rfind("tec-bag: error: " + names + ": ", 0), 0u) << r.err;
      EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
      EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
      EXPECT_FALSE(std::filesystem::exists(d / "o.h5"));
    }
  };
  for (const char* name : {"spec_lz4.mcap", "spec_plain.mcap"}) {
    const std::string good = tec::io::read_all(kRos2 + name);
    std::ofstream(d / "cut.mcap", std::ios::binary) << good.substr(0, good.size() / 2);
    expect_65(d / "cut.mcap", d / "cut.mcap", "damaged ROS 2 bag: ");
  }
  std::filesystem::create_directories(d / "empty");
  expect_65(d / "empty", d / "empty", "not a ROS 2 bag");
  std::filesystem::create_directories(d / "missing");
  std::ofstream(d / "missing/metadata.yaml") << "rosbag2_bagfile_information:\n  relative_file_paths:\n    - missing_0.db3\n";
  expect_65(d / "missing", d / "missing", "metadata.yaml names missing_0.db3, which is not there");
  const std::string db = tec::io::read_all(kRos2 + "spec_db3/spec_db3_0.db3");
  std::ofstream(d / "cut.db3", std::ios::binary) << db.substr(0, db.size() / 3);
  expect_65(d / "cut.db3", d / "cut.db3", "damaged ROS 2 bag: ");
  // Bytes flipped anywhere in a compressed bag: an answer or 65, never a signal.
  const std::string good = tec::io::read_all(kRos2 + "spec_mcap/spec_mcap_0.mcap");
  std::uint64_t state = 777;
  const auto next = [&] { return (state = state * 6364136223846793005ULL + 1442695040888963407ULL) >> 33; };
  int failures = 0;
  for (int round = 0; round < 30; ++round) {
    std::string bytes = good;
    for (int k = 0; k < 1 + round % 5; ++k) bytes[next() % bytes.size()] = char(next() & 0xff);
    std::ofstream(d / "f.mcap", std::ios::binary) << bytes;
    for (const char* cmd : {"log", "cloud"}) {
      const RunResult r = run_tool("tec-bag", {cmd, d / "f.mcap", "-o", d / (std::string(cmd) == "log" ? "o.h5" : "o.ply")});
      EXPECT_TRUE(r.status == 0 || r.status == 65) << cmd << " round " << round << ": " << r.status << " " << r.err;
      failures += r.status == 65;
      std::filesystem::remove(d / "o.h5");
      std::filesystem::remove(d / "o.ply");
    }
  }
  EXPECT_GT(failures, 5);
}

namespace {

// A plan of a 300-step run on a 20 cm plate (tec-synth → tec-cover → tec-track plan), its CSV beside it.
std::string small_plan(const TempDir& d) {
  EXPECT_EQ(run_tool("tec-synth", {"-o", d / "s.ply", "--shape", "square", "--size", "0.2", "-n", "1500", "--target", "disk", "-q"}).status, 0);
  EXPECT_EQ(run_tool("tec-laplace", {d / "s.ply", "--eigs", "40", "-o", d / "l.h5", "-q"}).status, 0);
  EXPECT_EQ(run_tool("tec-target", {d / "l.h5", "--red-full", "-o", d / "t.h5", "-q"}).status, 0);
  EXPECT_EQ(run_tool("tec-cover", {d / "t.h5", "--start", "0,0,0", "--steps", "300", "-o", d / "c.h5", "-q"}).status, 0);
  EXPECT_EQ(run_tool("tec-track", {"plan", "--cover", d / "c.h5", "-o", d / "p.h5", "--csv", d / "p.csv", "-q"}).status, 0);
  return d / "p.h5";
}

}  // namespace

// A plan out to a ROS 1 bag and a ROS 2 MCAP file and back: the same joints, velocities and
// tool poses (bit for bit), the times to the nanosecond; the same bytes from the same plan;
// the files' topics and types as tec-bag list shows them.
TEST(CliBag, APlanGoesOutAsBagAndMcapAndComesBackTheSame) {
  TempDir d;
  const std::string plan = small_plan(d);
  const tec::h5::File p = tec::h5::File::open(plan);
  for (const std::string ext : {"bag", "mcap"}) {
    SCOPED_TRACE(ext);
    const RunResult e = run_tool("tec-bag", {"export", plan, "-o", d / ("p." + ext), "--json"});
    ASSERT_EQ(e.status, 0) << e.err;
    EXPECT_EQ(json::parse(e.out)["points"], 320);
    EXPECT_NE(e.done.find("320 trajectory points over 300 s on /tec/plan/joint_trajectory"), std::string::npos) << e.done;
    ASSERT_EQ(run_tool("tec-bag", {"export", plan, "-o", d / ("again." + ext), "-q"}).status, 0);
    EXPECT_EQ(tec::io::read_all(d / ("p." + ext)), tec::io::read_all(d / ("again." + ext)));
    const RunResult l = run_tool("tec-bag", {"list", d / ("p." + ext), "--json"});
    ASSERT_EQ(l.status, 0) << l.err;
    const json topics = json::parse(l.out)["bag"]["topics"];
    ASSERT_EQ(topics.size(), 2u);
    EXPECT_EQ(topics[0]["type"], ext == "bag" ? "trajectory_msgs/JointTrajectory" : "trajectory_msgs/msg/JointTrajectory");
    EXPECT_EQ(topics[1]["type"], ext == "bag" ? "nav_msgs/Path" : "nav_msgs/msg/Path");
    const RunResult b = run_tool("tec-bag", {"plan", d / ("p." + ext), "-o", d / (ext + ".h5"), "--json"});
    ASSERT_EQ(b.status, 0) << b.err;
    EXPECT_TRUE(json::parse(b.out)["import"]["tool_from_path"].get<bool>());
    const tec::h5::File r = tec::h5::File::open(d / (ext + ".h5"));
    EXPECT_EQ(r.read_matrix("/plan/q"), p.read_matrix("/plan/q"));
    EXPECT_EQ(r.read_matrix("/plan/dq"), p.read_matrix("/plan/dq"));
    EXPECT_EQ(r.read_matrix("/plan/tool_pose"), p.read_matrix("/plan/tool_pose"));
    EXPECT_LE((r.read_vector("/plan/t") - p.read_vector("/plan/t")).cwiseAbs().maxCoeff(), 0.5e-9);
    EXPECT_EQ(r.attr("/plan", "joint_names"), p.attr("/plan", "joint_names"));
    EXPECT_EQ(r.attr("/plan", "frame").get<std::string>(), "panda_link0");
  }
}

// Without a Path the tool's poses come from the arm's forward kinematics; without the arm that
// is an error. A plan written to a name of no known format, or a bag with no trajectory, fails
// with one line and no output.
TEST(CliBag, APlanWithoutAPathTakesTheArmAndBadPlansFailCleanly) {
  TempDir d;
  const std::string plan = small_plan(d);
  {
    rosbag::Bag bag(d / "traj.bag", rosbag::bagmode::Write);
    trajectory_msgs::JointTrajectory m;
    m.header.frame_id = "panda_link0";
    for (int j = 1; j <= 7; ++j) m.joint_names.push_back("panda_joint" + std::to_string(j));
    for (int k = 0; k < 3; ++k) {
      trajectory_msgs::JointTrajectoryPoint x;
      x.positions = {0.1 * k, -0.5, 0, -2.2, 0, 1.8, 0.7};
      x.time_from_start = ros::Duration(0.5 * k);
      m.points.push_back(x);
    }
    bag.write("/arm/trajectory", ros::Time(1), m);
  }
  const RunResult none = run_tool("tec-bag", {"plan", d / "traj.bag", "-o", d / "x.h5"});
  EXPECT_EQ(none.status, 65);
  EXPECT_NE(none.err.find("no nav_msgs/Path with a pose per trajectory point: give the arm"), std::string::npos) << none.err;
  EXPECT_FALSE(std::filesystem::exists(d / "x.h5"));
  const RunResult fk = run_tool("tec-bag", {"plan", d / "traj.bag", "--arm", "panda", "-o", d / "fk.h5", "--json"});
  ASSERT_EQ(fk.status, 0) << fk.err;
  EXPECT_FALSE(json::parse(fk.out)["import"]["velocities"].get<bool>());
  const tec::h5::File f = tec::h5::File::open(d / "fk.h5");
  tec::robot::Chain c = tec::robot::load_urdf(std::string(TEC_SHARE) + "/robots/panda.urdf", "panda_link0", "panda_link8");
  c.tool = tec::robot::parse_offset("0,0,0.1");
  const auto tool = f.read_matrix("/plan/tool_pose");
  const Eigen::Isometry3d T = tec::robot::tool_pose(c, f.read_matrix("/plan/q").row(2).transpose());
  EXPECT_LT((tool.row(2).head<3>().transpose() - T.translation()).norm(), 1e-12);
  EXPECT_EQ(f.read_vector("/plan/t"), Eigen::Vector3d(0, 0.5, 1));
  const RunResult ext = run_tool("tec-bag", {"export", plan, "-o", d / "p.json"});
  EXPECT_EQ(ext.status, 64);
  EXPECT_NE(ext.err.find("p.json: a plan is written as a ROS 1 bag (.bag) or a ROS 2 MCAP file (.mcap)"), std::string::npos) << ext.err;
  EXPECT_FALSE(std::filesystem::exists(d / "p.json"));
  const RunResult notplan = run_tool("tec-bag", {"export", d / "c.h5", "-o", d / "c.mcap"});
  EXPECT_EQ(notplan.status, 65);
  EXPECT_NE(notplan.err.find("c.h5: has no /plan"), std::string::npos) << notplan.err;
  EXPECT_FALSE(std::filesystem::exists(d / "c.mcap"));
  const RunResult notraj = run_tool("tec-bag", {"plan", write_bag(d / "log.bag", BagSpec{}), "-o", d / "y.h5"});
  EXPECT_EQ(notraj.status, 65);
  EXPECT_NE(notraj.err.find("no trajectory_msgs/JointTrajectory topic in the bag"), std::string::npos) << notraj.err;
  EXPECT_FALSE(std::filesystem::exists(d / "y.h5"));
}

// The plan read back from MCAP, followed in simulation: its segments from the surface (a ROS
// file holds none), the same run as following the HDF5 plan itself.
TEST(CliBag, APlanFromMcapIsFollowedInSimulationAsTheOriginal) {
  TempDir d;
  const std::string plan = small_plan(d);
  ASSERT_EQ(run_tool("tec-bag", {"export", plan, "-o", d / "p.mcap", "-q"}).status, 0);
  ASSERT_EQ(run_tool("tec-bag", {"plan", d / "p.mcap", "-o", d / "back.h5", "-q"}).status, 0);
  const RunResult a = run_tool("tec-track", {"simulate", "--cover", d / "c.h5", "--plan", plan, "--steps", "12", "-o", d / "a.h5", "--json"});
  const RunResult b = run_tool("tec-track", {"simulate", "--cover", d / "c.h5", "--plan", d / "back.h5", "--steps", "12", "-o", d / "b.h5", "--json"});
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  const json sa = json::parse(a.out), sb = json::parse(b.out);
  EXPECT_TRUE(sa["accepted"].get<bool>()) << sa["failed_criteria"].dump();
  EXPECT_EQ(sa["plan"]["segments_from"], "plan");
  EXPECT_EQ(sb["plan"]["segments_from"], "surface");
  EXPECT_EQ(sa["samples"], sb["samples"]);
  const auto qa = matrix(d / "a.h5", "/track/q"), qb = matrix(d / "b.h5", "/track/q");
  // The plans' times differ by < 1 ns (a ROS time's resolution): enough to move a 1 ms sample
  // across a step's end, not the arm.
  EXPECT_LT((qa - qb).cwiseAbs().maxCoeff(), 1e-3);
}

// An exported plan damaged anywhere (bytes flipped, the file cut short), read back by tec-bag
// plan: the plan or one line and exit 65 with no output, never a signal or a hang.
TEST(CliBag, DamagedPlanFilesGetAPlanOrOneLine) {
  TempDir d;
  const std::string plan = small_plan(d);
  std::uint64_t state = 2027;
  const auto next = [&] { return (state = state * 6364136223846793005ULL + 1442695040888963407ULL) >> 33; };
  for (const std::string ext : {"mcap", "bag"}) {
    SCOPED_TRACE(ext);
    ASSERT_EQ(run_tool("tec-bag", {"export", plan, "-o", d / ("p." + ext), "-q"}).status, 0);
    const std::string good = tec::io::read_all(d / ("p." + ext));
    int refused = 0;
    const int rounds = ext == "mcap" ? 60 : 30;
    for (int round = 0; round < rounds; ++round) {
      std::string bytes = good;
      if (round % 6 == 5) bytes.resize(next() % bytes.size());
      else
        for (int k = 0; k < 1 + round % 4; ++k) bytes[next() % bytes.size()] = char(next() & 0xff);
      std::ofstream(d / ("f." + ext), std::ios::binary) << bytes;
      const RunResult r = run_tool("tec-bag", {"plan", d / ("f." + ext), "-o", d / "o.h5"});
      ASSERT_TRUE(r.status == 0 || r.status == 65) << "round " << round << ": " << r.status << " " << r.err;
      if (r.status == 65) {
        ++refused;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_EQ(r.err.rfind("tec-bag: error: " + d / ("f." + ext) + ": ", 0), 0u) << r.err;
        EXPECT_FALSE(std::filesystem::exists(d / "o.h5"));
      }
      std::filesystem::remove(d / "o.h5");
    }
    EXPECT_GT(refused, rounds / 4);  // the damage is found, not read past
  }
  // One value changed inside the MCAP file's chunk (a joint position): its CRC says so.
  std::string bytes = tec::io::read_all(d / "p.mcap");
  bytes[bytes.size() / 3] = char(bytes[bytes.size() / 3] ^ 0x10);
  std::ofstream(d / "value.mcap", std::ios::binary) << bytes;
  const RunResult r = run_tool("tec-bag", {"plan", d / "value.mcap", "-o", d / "o.h5"});
  EXPECT_EQ(r.status, 65);
  EXPECT_NE(r.err.find("value.mcap: damaged ROS 2 bag: a chunk whose records do not match its CRC"), std::string::npos) << r.err;
}
