#include <gtest/gtest.h>

#include <fstream>

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include "tec/core/random.hpp"
#include "tec/robot/replay.hpp"
#include "tec/robot/reach.hpp"
#include "tec/robot/robot.hpp"
#include "test_util.hpp"

using namespace tec;

namespace {

const std::string kPanda = std::string(TEC_SHARE) + "/robots/panda.urdf";

// The Panda built independently in KDL from Franka's modified DH table, with the same tool.
KDL::Chain kdl_panda(const Eigen::Isometry3d& tool) {
  const double a[] = {0, 0, 0, 0.0825, -0.0825, 0, 0.088}, d[] = {0.333, 0, 0.316, 0, 0.384, 0, 0},
               al[] = {0, -M_PI / 2, M_PI / 2, M_PI / 2, -M_PI / 2, M_PI / 2, M_PI / 2};
  KDL::Chain c;
  for (int i = 0; i < 7; ++i) {
    c.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), KDL::Frame::DH_Craig1989(a[i], al[i], d[i], 0)));
    c.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ), KDL::Frame::Identity()));
  }
  KDL::Rotation R(tool.linear()(0, 0), tool.linear()(0, 1), tool.linear()(0, 2), tool.linear()(1, 0), tool.linear()(1, 1),
                  tool.linear()(1, 2), tool.linear()(2, 0), tool.linear()(2, 1), tool.linear()(2, 2));
  c.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), KDL::Frame(KDL::Vector(0, 0, 0.107))));
  c.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None),
                            KDL::Frame(R, KDL::Vector(tool.translation().x(), tool.translation().y(), tool.translation().z()))));
  return c;
}

// KDL's tool pose and Jacobian (rows: linear, then angular; reference point at the tool), the
// Jacobian's axes those of the base or, with tool_axes, of the tool.
KDL::Jacobian kdl_jacobian(const KDL::Chain& k, const Eigen::VectorXd& q, bool tool_axes, KDL::Frame& F) {
  KDL::JntArray kq(k.getNrOfJoints());
  for (unsigned i = 0; i < kq.rows(); ++i) kq(i) = q[i];
  KDL::ChainFkSolverPos_recursive(k).JntToCart(kq, F);
  KDL::Jacobian J(k.getNrOfJoints());
  KDL::ChainJntToJacSolver(k).JntToJac(kq, J);
  if (tool_axes) J.changeBase(F.M.Inverse());
  return J;
}

// Largest difference between ours (ω; v) and KDL's (v; ω).
double worst_difference(const robot::Jacobian& ours, const KDL::Jacobian& J) {
  double worst = 0;
  for (int i = 0; i < ours.cols(); ++i)
    for (int r = 0; r < 3; ++r) {
      worst = std::max(worst, std::abs(ours(r, i) - J(3 + r, i)));
      worst = std::max(worst, std::abs(ours(3 + r, i) - J(r, i)));
    }
  return worst;
}

}  // namespace

TEST(Robot, PandaMatchesKdlAtRandomConfigurations) {
  robot::Chain c = robot::load_urdf(kPanda, "panda_link0", "panda_link8");
  ASSERT_EQ(c.dof(), 7);
  EXPECT_EQ(c.effort_limits(), (Eigen::VectorXd(7) << 87, 87, 87, 87, 12, 12, 12).finished());
  c.tool = robot::parse_offset("0.01,-0.02,0.15,0.1,0.2,0.3");
  const KDL::Chain k = kdl_panda(c.tool);
  Rng rng(5);
  double worst_pose = 0, worst_jac = 0, worst_ee = 0;
  for (int n = 0; n < 1000; ++n) {
    Eigen::VectorXd q(7);
    for (int i = 0; i < 7; ++i) q[i] = rng.uniform(c.joints[std::size_t(i)].lower, c.joints[std::size_t(i)].upper);
    KDL::Frame F;
    const KDL::Jacobian J = kdl_jacobian(k, q, false, F);
    const Eigen::Isometry3d T = robot::tool_pose(c, q);
    for (int r = 0; r < 3; ++r) {
      worst_pose = std::max(worst_pose, std::abs(T.translation()[r] - F.p(r)));
      for (int s = 0; s < 3; ++s) worst_pose = std::max(worst_pose, std::abs(T.linear()(r, s) - F.M(r, s)));
    }
    worst_jac = std::max(worst_jac, worst_difference(robot::jacobian_base(c, q), J));
    worst_ee = std::max(worst_ee, worst_difference(robot::jacobian_tool(c, q), kdl_jacobian(k, q, true, F)));
  }
  EXPECT_LT(worst_pose, 1e-12);
  EXPECT_LT(worst_jac, 1e-12);
  EXPECT_LT(worst_ee, 1e-12);
}

TEST(Robot, JacobianMatchesFiniteDifferences) {
  for (const char* arm : {"panda", "ur5e"}) {
    SCOPED_TRACE(arm);
    std::string urdf, base, tip;
    robot::shipped_arm(arm, urdf, base, tip);
    robot::Chain c = robot::load_urdf(urdf, base, tip);
    c.tool = robot::parse_offset("0,0,0.1");
    Eigen::VectorXd q(c.dof());
    if (c.dof() == 7) q << 0.1, -0.4, 0.3, -2.0, 0.2, 1.6, 0.7;
    else q << 0.1, -1.2, 1.5, -1.8, -1.4, 0.4;
    const robot::Jacobian J = robot::jacobian_base(c, q);
    const double e = 1e-6;
    for (int i = 0; i < c.dof(); ++i) {
      Eigen::VectorXd a = q, b = q;
      a[i] += e, b[i] -= e;
      const Eigen::Isometry3d Ta = robot::tool_pose(c, a), Tb = robot::tool_pose(c, b);
      const Eigen::Vector3d v = (Ta.translation() - Tb.translation()) / (2 * e);
      const Eigen::AngleAxisd w(Ta.linear() * Tb.linear().transpose());
      EXPECT_LT((v - J.col(i).tail<3>()).norm(), 1e-8) << i;
      EXPECT_LT((w.angle() * w.axis() / (2 * e) - J.col(i).head<3>()).norm(), 1e-7) << i;
    }
  }
}

TEST(Robot, WrenchesAndErrors) {
  // A force along x at the origin of A, seen from B one metre up z: a torque about y appears.
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0, 0, 1);
  robot::Vector6 w;
  w << 0, 0, 0, 2, 0, 0;
  const robot::Vector6 b = robot::wrench_to(T, w);
  EXPECT_LT((b - (robot::Vector6() << 0, -2, 0, 2, 0, 0).finished()).norm(), 1e-15);
  // Power is frame-independent: wrench · twist the same in both frames.
  robot::Vector6 xi;
  xi << 0.1, -0.2, 0.3, 1, 2, 3;
  const robot::Vector6 xi_b = robot::adjoint(T.inverse()) * xi;
  EXPECT_NEAR(w.dot(xi), b.dot(xi_b), 1e-14);
  expect_error([] { robot::load_urdf(kPanda, "panda_link0", "hand"); }, Exit::data, "has no link 'hand'");
  expect_error([] { robot::load_urdf(kPanda, "panda_link5", "panda_link2"); }, Exit::data, "is not an ancestor");
  expect_error([] { robot::parse_urdf("<robot", "x.urdf", "a", "b"); }, Exit::data, "x.urdf", "not a valid URDF");
  expect_error([] { robot::parse_offset("1,2"); }, Exit::usage, "X,Y,Z");
  TempDir d;
  std::ofstream(d / "tool.json") << R"({"translation": [0, 0, 0.12], "rpy": [0, 0, 1.5707963267948966]})";
  const Eigen::Isometry3d tool = robot::parse_offset(d / "tool.json");
  EXPECT_LT((tool.translation() - Eigen::Vector3d(0, 0, 0.12)).norm(), 1e-15);
  EXPECT_LT((tool.linear() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 1e-15);
  std::ofstream(d / "bad.json") << R"({"translation": [0, 0]})";
  expect_error([&] { robot::parse_offset(d / "bad.json"); }, Exit::data, "'translation' must be 3 numbers");
}

TEST(Robot, ReplayGivesTheTorquesComputedIndependently) {
  // A hand-made log: the arm still, its tool on the target line, pressing with 2 N where 5 N
  // are wanted. Then τ = J_toolᵀ (0, 0, 0, 0, 0, F_z) with F_z the PID's output, J from KDL.
  robot::Chain c = robot::load_urdf(kPanda, "panda_link0", "panda_link8");
  c.tool = robot::parse_offset("0,0,0.1");
  Eigen::VectorXd q(7);
  q << 0.3, -0.5, 0.2, -2.0, 0.1, 1.7, 0.4;
  const Eigen::Isometry3d T = robot::tool_pose(c, q);
  robot::Log log;
  log.name = "hand-made";
  const int n = 4;
  log.t = Eigen::VectorXd::LinSpaced(n, 0, 0.003);
  log.q = q.transpose().replicate(n, 1);
  log.dq = Eigen::MatrixXd::Zero(n, 7);
  log.wrench = Eigen::MatrixXd::Zero(n, 6);
  log.wrench.col(5).setConstant(2);  // z force at the tool point: in the flange frame the same, no torque
  log.line_point = T.translation().transpose().replicate(n, 1);
  log.line_normal = (-T.linear().col(2)).transpose().replicate(n, 1);
  robot::Gains g;
  robot::ContactController k(c, g, c.effort_limits(), 1000);
  const robot::ReplayResult r = robot::replay(log, k, nullptr, robot::ReplayOptions{robot::LineBy::log, 0.5, 1.0});
  // KDL's Jacobian of the same chain, in the tool frame.
  KDL::Frame F;
  const KDL::Jacobian J = kdl_jacobian(kdl_panda(c.tool), q, true, F);
  const double e = 3, dt = 0.001;
  double integral = 0;
  for (int s = 0; s < n; ++s) {
    if (s > 0) integral += e * dt;
    const double Fz = g.kp * e + g.ki * integral;  // constant error: no derivative
    for (int i = 0; i < 7; ++i) EXPECT_NEAR(r.tau(s, i), J(2, i) * Fz, 1e-9) << s << " " << i;
    EXPECT_NEAR(r.force_error[s], 3, 1e-12);
  }
  EXPECT_NEAR(r.summary["time_in_contact_s"].get<double>(), 0.003, 1e-12);
  EXPECT_EQ(r.summary["saturation_share"].get<double>(), 0);
}

// The same on both shipped arms with the tool's z velocity per joint taken by finite differences
// of the tool's pose (no Jacobian code): τ_i = (∂p/∂q_i · z_tool) F_z.
TEST(Robot, ReplayGivesTheTorquesOfFiniteDifferencesOnBothArms) {
  for (const char* arm : {"panda", "ur5e"}) {
    SCOPED_TRACE(arm);
    std::string urdf, base, tip;
    robot::shipped_arm(arm, urdf, base, tip);
    robot::Chain c = robot::load_urdf(urdf, base, tip);
    c.tool = robot::parse_offset("0,0,0.1");
    const int N = c.dof();
    Eigen::VectorXd q(N);
    if (N == 7) q << 0.3, -0.5, 0.2, -2.0, 0.1, 1.7, 0.4;
    else q << 0.3, -1.2, 1.4, -1.7, -1.5, 0.2;
    const Eigen::Isometry3d T = robot::tool_pose(c, q);
    robot::Log log;
    log.name = "hand-made";
    const int n = 4;
    log.t = Eigen::VectorXd::LinSpaced(n, 0, 0.003);
    log.q = q.transpose().replicate(n, 1);
    log.dq = Eigen::MatrixXd::Zero(n, N);
    log.wrench = Eigen::MatrixXd::Zero(n, 6);
    log.wrench.col(5).setConstant(2);
    log.line_point = T.translation().transpose().replicate(n, 1);
    log.line_normal = (-T.linear().col(2)).transpose().replicate(n, 1);
    robot::Gains g;
    robot::ContactController k(c, g, c.effort_limits(), 1000);
    const robot::ReplayResult r = robot::replay(log, k, nullptr, robot::ReplayOptions{robot::LineBy::log, 0.5, 1.0});
    Eigen::VectorXd vz(N);
    for (int i = 0; i < N; ++i) {
      Eigen::VectorXd a = q, b = q;
      a[i] += 1e-6, b[i] -= 1e-6;
      vz[i] = (robot::tool_pose(c, a).translation() - robot::tool_pose(c, b).translation()).dot(T.linear().col(2)) / 2e-6;
    }
    const double e = 3, dt = 0.001;
    double integral = 0;
    for (int s = 0; s < n; ++s) {
      if (s > 0) integral += e * dt;
      const double Fz = g.kp * e + g.ki * integral;
      for (int i = 0; i < N; ++i) EXPECT_NEAR(r.tau(s, i), vz[i] * Fz, 1e-6) << s << " " << i;
    }
  }
}

// A link's collision mesh (package:// found above the URDF, scaled) becomes the box that holds it
// along its principal axes; a mesh whose file is missing is skipped with a note naming it.
TEST(Robot, CollisionMeshesAreCheckedAsTheBoxesThatHoldThem) {
  TempDir d;
  std::filesystem::create_directories(d.path() / "arm_description/urdf");
  std::filesystem::create_directories(d.path() / "arm_description/meshes");
  {  // a box 0.1 × 0.2 × 0.3 (before the URDF's scale of 2 on x), turned 30° about z, centred at (1, 0, 0)
    std::ofstream stl(d / "arm_description/meshes/link.stl");
    stl << "solid box\n";
    const Eigen::Matrix3d R = Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const auto corner = [&](int i) -> Eigen::Vector3d {
      return Eigen::Vector3d(1, 0, 0) + R * Eigen::Vector3d((i & 1 ? 0.05 : -0.05), (i & 2 ? 0.1 : -0.1), (i & 4 ? 0.15 : -0.15));
    };
    const int faces[12][3] = {{0, 1, 3}, {0, 3, 2}, {4, 6, 7}, {4, 7, 5}, {0, 4, 5}, {0, 5, 1},
                              {2, 3, 7}, {2, 7, 6}, {0, 2, 6}, {0, 6, 4}, {1, 5, 7}, {1, 7, 3}};
    for (const auto& f : faces) {
      stl << "facet normal 0 0 0\nouter loop\n";
      for (int k : f) stl << "vertex " << corner(k).x() << " " << corner(k).y() << " " << corner(k).z() << "\n";
      stl << "endloop\nendfacet\n";
    }
    stl << "endsolid box\n";
  }
  std::ofstream(d / "arm_description/urdf/arm.urdf") << R"(<robot name="arm">
  <link name="base"><collision><geometry><mesh filename="package://arm_description/meshes/gone.stl"/></geometry></collision></link>
  <link name="link1">
    <inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision><origin xyz="0 0 0.5"/><geometry><mesh filename="package://arm_description/meshes/link.stl" scale="2 1 1"/></geometry></collision>
  </link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="link1"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="10"/></joint>
</robot>)";
  const robot::Chain c = robot::load_urdf(d / "arm_description/urdf/arm.urdf", "base", "link1");
  EXPECT_TRUE(c.base_collision.empty());
  ASSERT_EQ(c.joints[0].collision.size(), 1u);
  const robot::CollisionShape& s = c.joints[0].collision[0];
  EXPECT_EQ(s.kind, robot::CollisionShape::box);
  EXPECT_EQ(s.mesh, "package://arm_description/meshes/link.stl");
  // Scaled by 2 on x after the turn: the corners are no box aligned with its axes any more, and
  // the box that holds them holds every corner.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (int i = 0; i < 8; ++i) {
    Eigen::Vector3d x = Eigen::Vector3d(1, 0, 0) + R * Eigen::Vector3d((i & 1 ? 0.05 : -0.05), (i & 2 ? 0.1 : -0.1), (i & 4 ? 0.15 : -0.15));
    x.x() *= 2;
    x.z() += 0.5;
    EXPECT_TRUE(s.contains(x, 1e-5)) << i;  // the STL holds 6 digits
  }
  EXPECT_FALSE(s.contains(Eigen::Vector3d(2, 0, 0.5 + 0.16), 0));  // above the top face
  EXPECT_NEAR(2 * s.half.z(), 0.3, 1e-5);  // the axis the scale left alone
  ASSERT_EQ(c.notes.size(), 2u);
  EXPECT_NE(c.notes[0].find("link 'base': a mesh's collision geometry is skipped: its file package://arm_description/meshes/gone.stl is not found"),
            std::string::npos) << c.notes[0];
  EXPECT_NE(c.notes[1].find("1 collision mesh checked as the boxes that hold them"), std::string::npos) << c.notes[1];
}
