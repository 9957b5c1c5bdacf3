#include <gtest/gtest.h>

#include "tec/robot/controller.hpp"
#include "tec/robot/reach.hpp"
#include "tec/robot/simulate.hpp"
#include "tec/synth/synth.hpp"
#include "test_util.hpp"

using namespace tec;

namespace {

// Every test runs on both shipped arms: the Panda (7 joints) and the UR5e (6), each from a
// posture in front of it with the tool down.
struct Arm {
  std::string name;
  robot::Chain chain;
  Eigen::VectorXd home;
};

std::vector<Arm> arms() {
  std::vector<Arm> a;
  for (const char* name : {"panda", "ur5e"}) {
    std::string urdf, base, tip;
    robot::shipped_arm(name, urdf, base, tip);
    robot::Chain c = robot::load_urdf(urdf, base, tip);
    c.tool = robot::parse_offset("0,0,0.1");
    Eigen::VectorXd q(c.dof());
    if (c.dof() == 7) q << 0.2, -0.3, 0.1, -2.2, 0.05, 1.9, 0.6;
    else q << 0.2, -1.3, 1.6, -1.9, -1.5, 0.3;
    a.push_back({name, c, q});
  }
  return a;
}

// The wrench (τ, f) in the flange (sensor) frame for a force f along the tool's z.
robot::Vector6 pressing(const robot::Chain& c, double f) {
  robot::Vector6 w_tool = robot::Vector6::Zero();
  w_tool[5] = f;
  return robot::wrench_to(c.tool.inverse(), w_tool);
}

robot::TargetLine line_of(const Eigen::Isometry3d& T) { return {T.translation(), -T.linear().col(2)}; }

}  // namespace

TEST(Controller, NoTorqueOnTheLineWithTheDesiredForceAndNoMotion) {
  for (const Arm& arm : arms()) {
    SCOPED_TRACE(arm.name);
    const robot::Chain& c = arm.chain;
      robot::ContactController k(c, robot::Gains{}, c.effort_limits(), 1000);
    const Eigen::VectorXd q = arm.home;
    const robot::TargetLine line = line_of(robot::tool_pose(c, q));
    for (int s = 0; s < 3; ++s) {
      const robot::ControlOutput o = k.step(0.001 * s, q, Eigen::VectorXd::Zero(c.dof()), pressing(c, 5), line);
      EXPECT_LT(o.tau.cwiseAbs().maxCoeff(), 1e-9) << s;
      EXPECT_LT(o.angle_error, 1e-9);
      EXPECT_LT(o.distance_error, 1e-12);
      EXPECT_NEAR(o.force_error, 0, 1e-12);
    }
  }
}

TEST(Controller, TorquesTurnTheToolOntoTheLineAndPressAlongIt) {
  for (const Arm& arm : arms()) {
    SCOPED_TRACE(arm.name);
    const robot::Chain& c = arm.chain;
      const Eigen::VectorXd q = arm.home;
    const Eigen::Isometry3d T = robot::tool_pose(c, q);
    const auto flow = [&](const robot::TargetLine& line, double force) {
      robot::Gains g;
      robot::ContactController k(c, g, c.effort_limits(), 0);
      const robot::ControlOutput o = k.step(0, q, Eigen::VectorXd::Zero(c.dof()), pressing(c, force), line);
      // A small joint motion along the torque (the controller's gradient direction).
      const Eigen::VectorXd q2 = q + 1e-4 * o.tau;
      robot::ContactController k2(c, g, c.effort_limits(), 0);
      return std::pair{o, k2.step(0, q2, Eigen::VectorXd::Zero(c.dof()), pressing(c, force), line)};
    };
    // The line shifted 1 cm along the tool's x: a force toward it, and the error shrinks.
    robot::TargetLine shifted = line_of(T);
    shifted.point += 0.01 * T.linear().col(0);
    const auto [a, a2] = flow(shifted, 5);
    EXPECT_GT(a.w_line[3], 0);
    EXPECT_NEAR(a.distance_error, 0.01, 1e-12);
    EXPECT_LT(a2.distance_error, a.distance_error);
    // The line tilted 0.1 rad about the tool's y: a torque about +y, and the angle shrinks.
    robot::TargetLine tilted = line_of(T);
    tilted.normal = -(Eigen::AngleAxisd(0.1, T.linear().col(1)) * T.linear().col(2));
    const auto [b, b2] = flow(tilted, 5);
    EXPECT_GT(b.w_line[1], 0);
    EXPECT_NEAR(b.angle_error, 0.1, 1e-9);
    EXPECT_LT(b2.angle_error, b.angle_error);
    // No contact force yet: the PID pushes along the tool's +z.
    const auto [f, f2] = flow(line_of(T), 0);
    EXPECT_GT(f.w_force[5], 0);
    const Eigen::VectorXd twist = robot::jacobian_tool(c, q) * f.tau;
    EXPECT_GT(twist[5], 0);
  }
}

// Issue 22: the tool pointing away from the surface (its axis anti-parallel to the target
// line) within 5e-7 rad of a half turn used to command ~980 N: the motor turned about the
// line's point nearest the base origin. Either side of the switch the line wrench is a torque.
TEST(Controller, AntiParallelToolAxisCommandsATorqueNotAForce) {
  for (const Arm& arm : arms()) {
    SCOPED_TRACE(arm.name);
    const robot::Chain& c = arm.chain;
      const Eigen::VectorXd q = arm.home;
    const Eigen::Isometry3d T = robot::tool_pose(c, q);
    for (double off : {0.0, 1e-7, 4e-7, 6e-7, 1e-6, 1e-4}) {
      robot::ContactController k(c, robot::Gains{}, Eigen::VectorXd::Zero(c.dof()), 0);
      robot::TargetLine line{T.translation(), Eigen::AngleAxisd(off, T.linear().col(0)) * T.linear().col(2)};
      const robot::ControlOutput o = k.step(0, q, Eigen::VectorXd::Zero(c.dof()), pressing(c, 5), line);
      EXPECT_LT(o.w_line.tail<3>().norm(), 1e-3) << off;      // N: no translation error to correct
      EXPECT_NEAR(o.w_line.head<3>().norm(), 30 * (M_PI - off), 1e-3) << off;  // K_rot · angle
      EXPECT_NEAR(o.angle_error, M_PI - off, 1e-6) << off;
    }
  }
}

TEST(Controller, WrenchPidReachesTheDesiredForceOnASpring) {
  // A 1-D plant: the tool, damped (b ẋ = u − f), driven by the PID's force u, and a surface
  // that pushes back as a spring once touched (f = k x for x > 0).
  robot::WrenchPid pid(0.5, 5, 0.5, 20);
  // (kd k / b < 1 keeps the derivative term stable at this sampling.)
  const double stiffness = 1000, damping = 2000, dt = 0.001, fd = 5;
  double x = -0.001, t = 0;  // 1 mm above the surface
  double f = 0;
  for (int s = 0; s < 20000; ++s, t += dt) {
    f = x > 0 ? stiffness * x : 0;
    robot::Vector6 e = robot::Vector6::Zero();
    e[5] = fd - f;
    const robot::Vector6 u = pid.update(e, s == 0 ? 0 : dt);
    x += dt * (u[5] - f) / damping;
  }
  EXPECT_NEAR(f, fd, 0.01 * fd);
  // Anti-windup: a long saturation does not store more than the limit.
  robot::WrenchPid w(0, 1, 0, 2);
  robot::Vector6 big = robot::Vector6::Constant(100);
  w.update(big, 0);
  robot::Vector6 out;
  for (int s = 0; s < 100; ++s) out = w.update(big, 1);
  EXPECT_DOUBLE_EQ(out[0], 2);
}

TEST(Controller, LimitsAreApplied) {
  for (const Arm& arm : arms()) {
    SCOPED_TRACE(arm.name);
    const robot::Chain& c = arm.chain;
      Eigen::VectorXd limit = Eigen::VectorXd::Constant(c.dof(), 0.5);
    robot::ContactController k(c, robot::Gains{}, limit, 10);
    const Eigen::VectorXd q = arm.home;
    robot::TargetLine far = line_of(robot::tool_pose(c, q));
    far.point += Eigen::Vector3d(0.2, 0.1, 0);
    const robot::ControlOutput a = k.step(0, q, Eigen::VectorXd::Zero(c.dof()), pressing(c, 0), far);
    EXPECT_LE(a.tau.cwiseAbs().maxCoeff(), 0.5 + 1e-15);
    EXPECT_NE(std::count(a.saturated.begin(), a.saturated.end(), 1), 0);
    far.point = robot::tool_pose(c, q).translation();  // the target jumps back: the rate limit holds the torque
    const robot::ControlOutput b = k.step(0.001, q, Eigen::VectorXd::Zero(c.dof()), pressing(c, 0), far);
    EXPECT_LE((b.tau - a.tau).cwiseAbs().maxCoeff(), 10 * 0.001 + 1e-12);
  }
}

namespace {

// A cylinder of radius 5 cm standing on z, its side's point (0.05, 0, 6 cm) turned up
// (then turned by `extra_turn`) and put at (0.5, 0, 0.2) in front of the robot; `steps` agent
// positions walk up the side from 4 cm at 3 mm per 1 s step.
struct Scene {
  Points cloud;
  robot::CoverLines lines;
};
Scene cylinder_scene(int steps, const Eigen::Matrix3d& extra_turn = Eigen::Matrix3d::Identity()) {
  synth::Options so;
  so.shape = synth::Shape::cylinder;
  so.radius = 0.05;
  so.height = 0.12;
  so.n = 6000;
  Scene sc;
  sc.cloud = synth::generate(so).points;
  sc.lines.point.resize(steps, 3);
  sc.lines.normal.resize(steps, 3);
  for (int k = 0; k < steps; ++k) {
    sc.lines.point.row(k) << 0.05, 0, 0.04 + 0.003 * k;
    sc.lines.normal.row(k) << 1, 0, 0;
  }
  Eigen::Isometry3d P = Eigen::Isometry3d::Identity();
  P.linear() = extra_turn * Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  P.translation() = Eigen::Vector3d(0.5, 0, 0.2) - P.linear() * Eigen::Vector3d(0, 0, 0.06);
  for (Eigen::Index i = 0; i < sc.cloud.rows(); ++i) sc.cloud.row(i) = (P * Eigen::Vector3d(sc.cloud.row(i).transpose())).transpose();
  for (int k = 0; k < steps; ++k) {
    sc.lines.point.row(k) = (P * Eigen::Vector3d(sc.lines.point.row(k).transpose())).transpose();
    sc.lines.normal.row(k) = (P.linear() * sc.lines.normal.row(k).transpose()).transpose();
  }
  return sc;
}

robot::SimResult simulate(const Scene& sc, const robot::Chain& c, robot::SimOptions o = {}) {
  return robot::simulate(robot::SimArm{c, robot::Gains{}, 1000}, robot::SimWork{&sc.cloud, &sc.lines, 0.0075, {}, {}}, o);
}

}  // namespace

TEST(Simulate, PressesAndFollowsOnACylinderAndReplayReproducesTheTorques) {
  for (const Arm& arm : arms()) {
    SCOPED_TRACE(arm.name);
    const robot::Chain& c = arm.chain;
    const Scene sc = cylinder_scene(6);
      const robot::SimResult r = simulate(sc, c);
    EXPECT_GE(r.summary["force_within_15_percent"].get<double>(), 0.95);
    EXPECT_GE(r.summary["contact_within_agent_radius"].get<double>(), 0.95);
    EXPECT_GE(r.summary["axis_within_3_degrees"].get<double>(), 0.95);
    EXPECT_EQ(r.summary["loss_of_contact_samples"].get<long>(), 0);
    EXPECT_EQ(r.summary["samples_beyond_joint_limits"].get<long>(), 0);
    // The start's free spin about the tool axis is chosen away from the joint limits (an
    // arbitrary one left the Panda's wrist 0.05 rad from its limit).
    for (int i = 0; i < c.dof(); ++i) {
      const robot::Joint& j = c.joints[std::size_t(i)];
      EXPECT_GT(std::min(r.log.q(0, i) - j.lower, j.upper - r.log.q(0, i)), 0.05 * (j.upper - j.lower)) << j.name;
    }
    // The recorded axis angle is the tool's z against the contact normal, per sample.
    ASSERT_EQ(r.axis_angle_deg.size(), r.log.t.size());
    for (Eigen::Index s = 0; s < r.log.t.size(); ++s) {
      if (!r.in_contact[std::size_t(s)]) {
        EXPECT_TRUE(std::isnan(r.axis_angle_deg[s]));
        continue;
      }
      const Eigen::Isometry3d T = robot::tool_pose(c, r.log.q.row(s).transpose());
      const double expected = std::acos(std::clamp(-T.linear().col(2).dot(r.contact_normal.row(s).transpose()), -1.0, 1.0)) * 180 / M_PI;
      ASSERT_NEAR(r.axis_angle_deg[s], expected, 1e-9) << s;
    }
    // Replaying what the simulated robot logged gives the torques it applied.
    robot::ContactController k(c, robot::Gains{}, c.effort_limits(), 1000);
    const robot::ReplayResult rep = robot::replay(r.log, k, nullptr, robot::ReplayOptions{robot::LineBy::log, 0.5, 1.0});
    EXPECT_LT((rep.tau - r.log.tau_applied).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(Simulate, TheContactSurfaceIsContinuousSoTheForceDoesNotJump) {
  for (const Arm& arm : arms()) {
    SCOPED_TRACE(arm.name);
    const robot::Chain& c = arm.chain;
    // Sliding over 6k sampled points changes the nearest point every few hundred samples; with
    // one fit per nearest point the normal force jumped by ~1 N in one sample each time.
    const robot::SimResult r = simulate(cylinder_scene(6), c);
    double worst = 0;
    for (Eigen::Index s = 1; s < r.log.t.size(); ++s) {
      if (!r.in_contact[std::size_t(s)] || !r.in_contact[std::size_t(s - 1)]) continue;
      const double f1 = r.contact_force.row(s).dot(r.contact_normal.row(s)), f0 = r.contact_force.row(s - 1).dot(r.contact_normal.row(s - 1));
      if (r.log.t[s] > double(r.summary["following_from_s"])) worst = std::max(worst, std::abs(f1 - f0));
    }
    EXPECT_LT(worst, 0.1);  // N per millisecond
    EXPECT_EQ(r.summary["samples_torque_clipped"].get<long>(), 0);
  }
}

TEST(Simulate, ApproachesATiltedStartAtTheApproachSpeed) {
  for (const Arm& arm : arms()) {
    SCOPED_TRACE(arm.name);
    const robot::Chain& c = arm.chain;
    // The start's normal 50° from vertical (the plate's rim): a constant push crawled there
    // (0.15 mm/s, no contact in 10 s); the moving set-point reaches the surface 3 cm away in
    // about 3 s at 1 cm/s.
    const Eigen::Matrix3d turn = Eigen::AngleAxisd(50 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
    const robot::SimResult r = simulate(cylinder_scene(3, turn), c);
    EXPECT_GT(r.summary["contact_at_s"].get<double>(), 2.5);
    EXPECT_LT(r.summary["contact_at_s"].get<double>(), 4.0);
    EXPECT_EQ(r.summary["loss_of_contact_samples"].get<long>(), 0);
  }
}

TEST(Simulate, ErrorsOutOfReachWithoutContactAndWithoutInertials) {
  for (const Arm& arm : arms()) {
    SCOPED_TRACE(arm.name);
    const robot::Chain& c = arm.chain;
      Scene far = cylinder_scene(3);
    for (Eigen::Index k = 0; k < far.lines.point.rows(); ++k) far.lines.point.row(k) += Eigen::RowVector3d(2.0, 0, 0);
    expect_error([&] { simulate(far, c); }, Exit::data, "out of the arm's reach");
    Scene empty = cylinder_scene(3);
    empty.cloud.rowwise() += Eigen::RowVector3d(0, 0.5, 0);  // the surface moved away from the path
    robot::SimOptions o;
    o.time_limit_approach = 2;
    expect_error([&] { simulate(empty, c, o); }, Exit::data, "no contact after");
    robot::Chain massless = c;
    massless.joints[3].mass = 0;
    expect_error([&] { simulate(cylinder_scene(3), massless); }, Exit::data, "joint", "needs inertial parameters");
    Scene one = cylinder_scene(1);
    expect_error([&] { simulate(one, c); }, Exit::data, "fewer than 2 steps");
  }
}

// A transit, two contact steps, a transit: the landing holds at the second contact step, whose
// line is not a transit's. The held line was free (the next step's transit) and the hold never ended.
TEST(Simulate, ALandingOnASingleContactStepBetweenTransitsGoesOn) {
  for (const Arm& arm : arms()) {
    SCOPED_TRACE(arm.name);
    Scene sc = cylinder_scene(8);
    sc.lines.transit = {0, 0, 1, 0, 0, 1, 0, 0};
    robot::SimOptions o;
    o.time_limit_approach = 5;
    const robot::SimResult r = simulate(sc, arm.chain, o);
    EXPECT_EQ(r.summary["transits"]["landings"].get<long>(), 2);
    EXPECT_LT(r.summary["duration_s"].get<double>(), 30);  // 7 steps of 1 s, the settles and landings
  }
}

// Following a plan: the arm starts in the plan's first configuration, presses along its
// contact samples at the plan's times, and keeps the plan's branch (its posture follows the
// plan's configurations: the Panda's elbow is free of the task).
TEST(Simulate, FollowsAPlanInItsTimeAndOnItsBranch) {
  for (const Arm& arm : arms()) {
    SCOPED_TRACE(arm.name);
    const Scene sc = cylinder_scene(6);
    robot::PlanOptions po;
    robot::ReachOptions ro;
    const robot::Plan p = robot::plan_path(arm.chain, sc.lines, po, ro);
    robot::CoverLines lines = robot::plan_lines(p);
    ASSERT_EQ(lines.point.rows(), 6);
    robot::SimOptions o;
    o.plan = &p;
    const robot::SimResult r = robot::simulate(robot::SimArm{arm.chain, robot::Gains{}, 1000},
                                               robot::SimWork{&sc.cloud, &lines, 0.0075, {}, {}}, o);
    EXPECT_TRUE(r.summary["accepted"].get<bool>()) << r.summary["failed_criteria"].dump();
    EXPECT_EQ((r.log.q.row(0) - p.q.row(0)).norm(), 0.0);
    // Following from following_from_s: the contact steps' times are the plan's (5 s of steps).
    const double from = r.summary["following_from_s"].get<double>();
    EXPECT_NEAR(r.summary["duration_s"].get<double>() - from, p.t[15] - p.t[10], 0.01);
    double worst = 0;
    for (Eigen::Index s = 0; s < r.log.t.size(); ++s) {
      if (r.log.t[s] < from) continue;
      const double u = lines.step_at(r.log.t[s] - from);
      const auto k = Eigen::Index(std::floor(u)) + 10;
      if (k + 1 >= 16) break;
      const double a = u - std::floor(u);
      worst = std::max(worst, (r.log.q.row(s) - ((1 - a) * p.q.row(k) + a * p.q.row(k + 1))).cwiseAbs().maxCoeff());
    }
    // rad: the plan's configuration, to the controller's compliance (without the posture
    // term the UR5e's free spin about the tool axis drifts 0.5 rad away; with it 0.02-0.08)
    EXPECT_LT(worst, 0.1);
  }
}
