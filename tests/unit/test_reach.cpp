#include <gtest/gtest.h>

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>

#include "tec/core/random.hpp"
#include "tec/robot/plan.hpp"
#include "tec/robot/reach.hpp"
#include "tec/robot/robot.hpp"
#include "test_util.hpp"

using namespace tec;

namespace {

const std::string kPanda = std::string(TEC_SHARE) + "/robots/panda.urdf";
const std::string kUr5e = std::string(TEC_SHARE) + "/robots/ur5e.urdf";

struct Arm {
  const char* name;
  robot::Chain chain;
};
std::vector<Arm> arms() {
  return {{"panda", robot::load_urdf(kPanda, "panda_link0", "panda_link8")}, {"ur5e", robot::load_urdf(kUr5e, "base_link", "tool0")}};
}

Eigen::VectorXd random_q(const robot::Chain& c, Rng& rng) {
  Eigen::VectorXd q(c.dof());
  for (int i = 0; i < c.dof(); ++i) q[i] = rng.uniform(robot::lower_limit(c.joints[std::size_t(i)]), robot::upper_limit(c.joints[std::size_t(i)]));
  return q;
}

}  // namespace

// The UR5e shipped is Universal Robots' published table: built independently in KDL from the
// standard DH parameters, its flange lands where ours does.
TEST(Reach, TheUr5eIsItsPublishedDenavitHartenbergTable) {
  const double d[] = {0.1625, 0, 0, 0.1333, 0.0997, 0.0996}, a[] = {0, -0.425, -0.3922, 0, 0, 0},
               al[] = {M_PI / 2, 0, 0, M_PI / 2, -M_PI / 2, 0};
  KDL::Chain k;
  for (int i = 0; i < 6; ++i) k.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ), KDL::Frame::DH(a[i], al[i], d[i], 0)));
  const robot::Chain c = robot::load_urdf(kUr5e, "base_link", "tool0");
  ASSERT_EQ(c.dof(), 6);
  EXPECT_TRUE(c.notes.empty());  // limits and collision geometry given
  EXPECT_DOUBLE_EQ(c.joints[2].upper, M_PI);
  Rng rng(5);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = random_q(c, rng);
    KDL::JntArray kq(6);
    for (int i = 0; i < 6; ++i) kq(unsigned(i)) = q[i];
    KDL::Frame F;
    KDL::ChainFkSolverPos_recursive(k).JntToCart(kq, F);
    const Eigen::Isometry3d T = robot::flange_pose(c, q);
    for (int r = 0; r < 3; ++r) {
      EXPECT_NEAR(T.translation()[r], F.p(r), 1e-12);
      for (int s = 0; s < 3; ++s) EXPECT_NEAR(T.linear()(r, s), F.M(r, s), 1e-12);
    }
  }
}

// The sweep's own forward pass (Eigen, for speed) agrees with the controller's (CGA motors).
TEST(Reach, ItsForwardKinematicsAndJacobianAreTheControllersOnBothArms) {
  Rng rng(9);
  for (Arm& arm : arms()) {
    arm.chain.tool = robot::parse_offset("0.01,-0.02,0.1,0.1,0.2,0.3");
    robot::Frames f;
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::VectorXd q = random_q(arm.chain, rng);
      robot::forward(arm.chain, q, f);
      const robot::Kinematics k = robot::kinematics(arm.chain, q);
      EXPECT_LT((f.tool.matrix() - k.tool.matrix()).cwiseAbs().maxCoeff(), 1e-12) << arm.name;
      EXPECT_LT((f.J - k.base).cwiseAbs().maxCoeff(), 1e-12) << arm.name;
    }
  }
}

// Poses the arm was put in are found again: the tool point and axis of a random configuration
// away from singularities, from the sweep's restarts, on both arms.
TEST(Reach, IkFindsPosesTheArmCanTake) {
  for (Arm& arm : arms()) {
    arm.chain.tool = robot::parse_offset("0,0,0.1");
    robot::ReachOptions o;
    o.margin = 0, o.manipulability = 0, o.tilt = 0, o.table = false;
    const double best = robot::best_manipulability(arm.chain);
    const Points none(0, 3);
    const robot::Obstacles obs(none, o);
    std::vector<Eigen::VectorXd> seeds;
    Rng rng(3);
    for (int k = 0; k < 8; ++k) seeds.push_back(random_q(arm.chain, rng));
    int found = 0, tried = 0;
    robot::Frames f;
    for (int trial = 0; trial < 200; ++trial) {
      const Eigen::VectorXd q = random_q(arm.chain, rng);
      robot::forward(arm.chain, q, f);
      if (robot::manipulability(f.J) < 0.1 * best) continue;
      const robot::ToolTarget t{f.tool.translation(), f.tool.linear().col(2)};
      const robot::PointReach r = robot::reach_point(arm.chain, obs, t, seeds, o);
      ++tried;
      if (!r.reachable) continue;
      ++found;
      robot::forward(arm.chain, r.q, f);
      EXPECT_LT((f.tool.translation() - t.point).norm(), 1e-4);
      EXPECT_GT(f.tool.linear().col(2).dot(t.axis), std::cos(0.2 * M_PI / 180));
    }
    EXPECT_GT(tried, 100) << arm.name;
    EXPECT_GE(found, 0.97 * tried) << arm.name << ": " << found << " of " << tried;
  }
}

namespace {

// A square of side `size` at height z, centred at (x, 0), normals up: n × n points.
void plate(double x, double z, double size, int n, Points& P, Points& N) {
  P.resize(n * n, 3), N.resize(n * n, 3);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      P.row(i * n + j) << x + size * ((j + 0.5) / n - 0.5), size * ((i + 0.5) / n - 0.5), z;
      N.row(i * n + j) << 0, 0, 1;
    }
}

}  // namespace

// The sweep (each point seeded from its neighbour's solution, eight restarts) against brute
// force (24 other random restarts per point, and the middle of the ranges): a 1 m plate in
// front of each arm, its far part out of reach. Away from the border of the reachable set
// (points with a point of the other verdict within 5 cm) they agree on ≥ 99 %.
TEST(Reach, TheSweepAgreesWithBruteForceAwayFromTheBorder) {
  for (Arm& arm : arms()) {
    arm.chain.tool = robot::parse_offset("0,0,0.1");
    Points P, N;
    plate(0.75, 0.05, 1.0, 24, P, N);
    robot::ReachOptions o;
    const robot::ReachResult sweep = robot::reach_cloud(arm.chain, P, N, o);
    robot::ReachOptions b = o;
    b.best = robot::best_manipulability(arm.chain, o.seed);
    const robot::Obstacles obs(P, b);
    Rng rng(99);
    std::vector<Eigen::VectorXd> seeds(1, Eigen::VectorXd::Zero(arm.chain.dof()));
    for (int i = 0; i < arm.chain.dof(); ++i)
      seeds[0][i] = 0.5 * (robot::lower_limit(arm.chain.joints[std::size_t(i)]) + robot::upper_limit(arm.chain.joints[std::size_t(i)]));
    for (int k = 0; k < 24; ++k) seeds.push_back(random_q(arm.chain, rng));
    std::vector<std::uint8_t> brute(std::size_t(P.rows()));
    for (Eigen::Index i = 0; i < P.rows(); ++i)
      brute[std::size_t(i)] = robot::reach_point(arm.chain, obs, {P.row(i).transpose(), -N.row(i).transpose()}, seeds, b).reachable;
    int interior = 0, agree = 0, reachable = 0;
    for (Eigen::Index i = 0; i < P.rows(); ++i) {
      bool border = false;
      for (Eigen::Index j = 0; j < P.rows() && !border; ++j)
        border = (P.row(i) - P.row(j)).norm() < 0.05 && brute[std::size_t(j)] != brute[std::size_t(i)];
      reachable += brute[std::size_t(i)];
      if (border) continue;
      ++interior;
      agree += sweep.points[std::size_t(i)].reachable == bool(brute[std::size_t(i)]);
    }
    SCOPED_TRACE(arm.name);
    EXPECT_GT(reachable, 0.2 * P.rows());  // some of the plate in reach, some not
    EXPECT_LT(reachable, 0.8 * P.rows());
    EXPECT_GT(interior, 0.6 * P.rows());
    EXPECT_GE(agree, 0.99 * interior) << agree << " of " << interior;
  }
}

namespace {

// The inside of a cup: a bottom disk at b and a wall of radius R and depth L along `opening`,
// normals into the cup (what a tool cleaning it touches).
void cup(const Eigen::Vector3d& b, double R, double L, const Eigen::Vector3d& opening, int n, Points& P, Points& N) {
  const Eigen::Matrix3d turn = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), opening).toRotationMatrix();
  const int bottom = int(n * R / (R + 2 * L));  // in proportion to the areas
  P.resize(n, 3), N.resize(n, 3);
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d p, m;
    if (i < bottom) {
      const double r = R * std::sqrt((i + 0.5) / bottom), phi = i * 2.399963229728653;
      p = Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), 0), m = Eigen::Vector3d::UnitZ();
    } else {
      const int k = i - bottom;
      const double phi = k * 2.399963229728653, z = L * (k + 0.5) / (n - bottom);
      p = Eigen::Vector3d(R * std::cos(phi), R * std::sin(phi), z), m = -Eigen::Vector3d(std::cos(phi), std::sin(phi), 0);
    }
    P.row(i) = (b + turn * p).transpose();
    N.row(i) = (turn * m).transpose();
  }
}

double share(const robot::ReachResult& r) {
  double k = 0;
  for (const auto& p : r.points) k += p.reachable;
  return k / double(r.points.size());
}

}  // namespace

// The cloud itself blocks the arm: the inside of a pot 25 cm deep lying with its opening away
// from the arm is out of reach but near its rim — the configurations that would put the tool
// deeper pass the links through the pot (they are found when the cloud is not checked) —
// while a cup 12 cm deep, opening up, is in reach on much of its inside, bottom included.
TEST(Reach, TheInsideOfAPotFromTheWrongSideIsBlockedByThePot) {
  for (Arm& arm : arms()) {
    SCOPED_TRACE(arm.name);
    arm.chain.tool = robot::parse_offset("0,0,0.1");
    Points P, N;
    robot::ReachOptions o;
    cup(Eigen::Vector3d(0.45, 0, 0.1), 0.08, 0.12, Eigen::Vector3d::UnitZ(), 400, P, N);
    const robot::ReachResult up = robot::reach_cloud(arm.chain, P, N, o);
    EXPECT_GT(share(up), 0.3);
    int bottom = 0;
    for (int i = 0; i < 400; ++i) bottom += up.points[std::size_t(i)].reachable && P(i, 2) < 0.1 + 1e-9;
    EXPECT_GT(bottom, 20);
    cup(Eigen::Vector3d(0.3, 0, 0.3), 0.08, 0.25, Eigen::Vector3d::UnitX(), 400, P, N);
    const robot::ReachResult away = robot::reach_cloud(arm.chain, P, N, o);
    o.cloud = false;
    const double unblocked = share(robot::reach_cloud(arm.chain, P, N, o));
    EXPECT_LT(share(away), 0.3);
    EXPECT_GT(unblocked, 0.9);
    int collided = 0;
    for (const auto& p : away.points) collided += p.failed_on == robot::collision;
    EXPECT_GT(collided, 0.5 * 400);
  }
}

// A plan along a lawnmower path over a plate in front of each arm: every sample's tool within
// 0.5 mm and 2° of the path (the IK's 0.1 mm and 0.2°), joints inside their limits less the
// margin, on one branch, no joint faster than its URDF limit or accelerating beyond the plan's,
// at rest at both ends; a path out of reach fails naming the sample.
TEST(Plan, ALawnmowerPathIsFollowedWithinTheLimitsOnBothArms) {
  robot::CoverLines lines;
  const int T = 400;
  lines.point.resize(T, 3), lines.normal.resize(T, 3);
  for (int k = 0; k < T; ++k) {
    const int row = k / 50, col = row % 2 ? 49 - k % 50 : k % 50;  // eight rows of 50 steps, 2 mm apart
    lines.point.row(k) << 0.45 + 0.004 * col, -0.1 + 0.025 * row, 0.1;
    lines.normal.row(k) << 0, 0, (k % 7 == 3 ? -1 : 1);  // a run's normals may flip sign
  }
  for (Arm& arm : arms()) {
    SCOPED_TRACE(arm.name);
    arm.chain.tool = robot::parse_offset("0,0,0.1");
    robot::PlanOptions o;
    const robot::Plan p = robot::plan_path(arm.chain, lines, o, robot::ReachOptions{});
    ASSERT_EQ(p.q.rows(), T + 20);  // approach and retreat, ten samples each
    EXPECT_EQ(p.segment.front(), 0);
    EXPECT_EQ(p.segment[10], 1);
    EXPECT_EQ(p.segment.back(), 3);
    robot::Frames f;
    for (Eigen::Index k = 0; k < p.q.rows(); ++k) {
      robot::forward(arm.chain, p.q.row(k).transpose(), f);
      ASSERT_LT((f.tool.translation() - p.target.row(k).head<3>().transpose()).norm(), 5e-4) << k;
      ASSERT_GT(f.tool.linear().col(2).dot(p.target.row(k).tail<3>().transpose()), std::cos(2 * M_PI / 180)) << k;
      ASSERT_LT(p.target(k, 5), 0) << k;  // the axis points down, into the plate, whatever the run's sign
      ASSERT_GE(robot::limit_margin(arm.chain, p.q.row(k).transpose()), o.margin - 1e-9) << k;
    }
    EXPECT_LT(p.worst_position, 1e-4);
    EXPECT_EQ(p.dq.row(0).norm(), 0.0);
    EXPECT_EQ(p.dq.row(p.q.rows() - 1).norm(), 0.0);
    for (Eigen::Index k = 1; k < p.q.rows(); ++k) {
      const double d = p.t[k] - p.t[k - 1];
      ASSERT_GT(d, 0);
      for (int j = 0; j < arm.chain.dof(); ++j) {
        ASSERT_LE(std::abs(p.q(k, j) - p.q(k - 1, j)) / d, arm.chain.joints[std::size_t(j)].velocity * (1 + 1e-9)) << k;
        ASSERT_LE(std::abs(p.q(k, j) - p.q(k - 1, j)), o.max_jump) << k;
      }
      if (k + 1 < p.q.rows()) {
        const double d2 = p.t[k + 1] - p.t[k];
        for (int j = 0; j < arm.chain.dof(); ++j) {
          const double a = ((p.q(k + 1, j) - p.q(k, j)) / d2 - (p.q(k, j) - p.q(k - 1, j)) / d) / (0.5 * (d + d2));
          ASSERT_LE(std::abs(a), 10 * (1 + 1e-6)) << k << " joint " << j;
        }
      }
    }
    // The run's own timing: its dt per step, slowed by one factor where the limits need it (at
    // 1 ms a step the joints cannot keep up): the run's steps all take s dt but next to the
    // approach and the retreat, where the acceleration pass may lengthen them.
    robot::CoverLines quick = lines;
    quick.dt = 0.001;
    const robot::Plan r = robot::plan_path(arm.chain, quick, o, robot::ReachOptions{});
    EXPECT_GT(r.slowdown, 1);
    int uniform = 0;
    for (Eigen::Index k = 10; k + 11 < r.q.rows(); ++k) uniform += std::abs(r.t[k + 1] - r.t[k] - r.slowdown * quick.dt) < 1e-9 * r.slowdown * quick.dt;
    EXPECT_GT(uniform, 0.9 * (T - 1));
    robot::CoverLines far = lines;
    far.point.col(0).array() += 1.5;
    expect_error([&] { robot::plan_path(arm.chain, far, o, robot::ReachOptions{}); }, Exit::data, "puts the tool above the run's first point");
  }
}

// /plan written and read back; a plan without segments (as from a ROS file) gets them from the
// surface: contact where the tool is on it, transit where it is lifted, approach and retreat.
TEST(Plan, ItsFileRoundTripsAndItsSegmentsComeBackFromTheSurface) {
  robot::CoverLines lines;
  const int T = 60;
  lines.point.resize(T, 3), lines.normal.resize(T, 3);
  lines.transit.assign(T, 0);
  for (int k = 0; k < T; ++k) {
    const bool air = k >= 25 && k < 35;  // a flight 2 cm up between two parts of the plate
    lines.point.row(k) << 0.45 + 0.003 * k, 0, 0.1 + (air ? 0.02 : 0);
    lines.normal.row(k) << 0, 0, 1;
    lines.transit[std::size_t(k)] = air;
  }
  Points plate(3600, 3);
  for (int i = 0; i < 60; ++i)
    for (int j = 0; j < 60; ++j) plate.row(i * 60 + j) << 0.42 + 0.0042 * i, -0.12 + 0.004 * j, 0.1;
  for (Arm& arm : arms()) {
    SCOPED_TRACE(arm.name);
    arm.chain.tool = robot::parse_offset("0,0,0.1");
    const robot::Plan p = robot::plan_path(arm.chain, lines, robot::PlanOptions{}, robot::ReachOptions{});
    ASSERT_EQ(p.segment[35], 2);
    TempDir d;
    {
      h5::File f = h5::File::create(d / "p.h5");
      robot::write_plan(f, p);
    }
    const robot::Plan back = robot::read_plan(h5::File::open(d / "p.h5"));
    EXPECT_EQ(back.t, p.t);
    EXPECT_EQ(back.q, p.q);
    EXPECT_EQ(back.dq, p.dq);
    EXPECT_EQ(back.tool, p.tool);
    EXPECT_EQ(back.segment, p.segment);
    EXPECT_EQ(back.joint_names, p.joint_names);
    EXPECT_EQ(back.frame, arm.chain.base);
    const std::vector<std::uint8_t> s = robot::segments_from_surface(p, plate, 0.002);
    for (std::size_t k = 0; k < s.size(); ++k) EXPECT_EQ(int(s[k]), int(p.segment[k])) << k;
  }
  // What a damaged file says.
  TempDir d;
  {
    h5::File f = h5::File::create(d / "bad.h5");
    f.write_vector("/plan/t", Eigen::Vector3d(0, 2, 1));
    f.write_matrix("/plan/q", Eigen::MatrixXd::Zero(3, 6));
    f.write_matrix("/plan/dq", Eigen::MatrixXd::Zero(3, 6));
    f.write_matrix("/plan/tool_pose", Eigen::MatrixXd::Zero(3, 7));
  }
  expect_error([&] { robot::read_plan(h5::File::open(d / "bad.h5")); }, Exit::data, "bad.h5", "/plan/t is not increasing at sample 2");
}

// A plan's links are checked against the object: a path down the inside wall of the pot lying
// with its opening away from the arm is refused, naming the sample, where the same plan without
// the cloud goes through (its links pass through the pot); every branch tried is reported, and
// the branch kept stays above the manipulability share.
TEST(Plan, ItsLinksAreCheckedAgainstTheObject) {
  Points P, N;
  cup(Eigen::Vector3d(0.3, 0, 0.3), 0.08, 0.25, Eigen::Vector3d::UnitX(), 400, P, N);
  robot::CoverLines lines;
  const int T = 30;
  lines.point.resize(T, 3), lines.normal.resize(T, 3);
  for (int k = 0; k < T; ++k) {  // from near the rim toward the bottom, on the wall's top
    lines.point.row(k) << 0.3 + 0.24 - 0.006 * k, 0, 0.3 + 0.08;
    lines.normal.row(k) << 0, 0, -1;
  }
  for (Arm& arm : arms()) {
    SCOPED_TRACE(arm.name);
    arm.chain.tool = robot::parse_offset("0,0,0.1");
    robot::ReachOptions ro;
    const robot::Plan free = robot::plan_path(arm.chain, lines, robot::PlanOptions{}, ro);
    EXPECT_GE(free.branches_complete, 1);
    EXPECT_GE(free.least_manipulability, ro.manipulability);
    expect_error([&] { robot::plan_path(arm.chain, lines, robot::PlanOptions{}, ro, &P); }, Exit::data,
                 "a link of the arm would hit the cloud or the table on the branch followed", "branches tried");
  }
}
