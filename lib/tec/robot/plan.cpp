#include "tec/robot/plan.hpp"

#include <algorithm>
#include <cmath>

#include "tec/core/error.hpp"
#include "tec/core/random.hpp"
#include "tec/core/strings.hpp"

namespace tec::robot {
namespace {

constexpr int kApproachSamples = 10;

struct Waypoint {
  Eigen::Vector3d point, axis;
  std::uint8_t segment;
};

// The path in the base frame: approach, the run's steps, retreat; the axis into the surface,
// its sign chosen so that the first normal faces the arm's shoulder and kept continuous.
std::vector<Waypoint> waypoints(const Chain& c, const CoverLines& lines, double approach) {
  std::vector<Waypoint> w;
  const Eigen::Index T = lines.point.rows();
  if (T == 0) fail(Exit::data, "", "the coverage run has no steps");
  Eigen::Vector3d shoulder = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < std::min<std::size_t>(2, c.joints.size()); ++i) shoulder += c.joints[i].origin.translation();
  Eigen::Vector3d out = lines.normal.row(0).transpose().normalized();
  if (out.dot(shoulder - lines.point.row(0).transpose()) < 0) out = -out;
  std::vector<Eigen::Vector3d> outs(static_cast<std::size_t>(T));
  for (Eigen::Index k = 0; k < T; ++k) {
    Eigen::Vector3d n = lines.normal.row(k).transpose();
    n = n.norm() > 0 ? Eigen::Vector3d(n.normalized()) : out;
    if (n.dot(out) < 0) n = -n;
    outs[std::size_t(k)] = out = n;
  }
  const auto line = [&](const Eigen::Vector3d& from, const Eigen::Vector3d& to, const Eigen::Vector3d& n, std::uint8_t seg, bool end) {
    for (int s = end ? 1 : 0; s <= kApproachSamples - (end ? 0 : 1); ++s)
      w.push_back({from + (to - from) * (double(s) / kApproachSamples), -n, seg});
  };
  const Eigen::Vector3d p0 = lines.point.row(0).transpose(), pT = lines.point.row(T - 1).transpose();
  line(p0 + approach * outs.front(), p0, outs.front(), 0, false);
  for (Eigen::Index k = 0; k < T; ++k)
    w.push_back({lines.point.row(k).transpose(), -outs[std::size_t(k)], std::uint8_t(lines.in_transit(k) ? 2 : 1)});
  line(pT, pT + approach * outs.back(), outs.back(), 3, true);
  return w;
}

// The first configuration: from the middle of the ranges and seeded restarts, the first that
// reaches the first waypoint within the limits less the margin.
Eigen::VectorXd first_configuration(const Chain& c, const ToolTarget& t, const PlanOptions& o, const ReachOptions& ro, Frames& f) {
  Rng rng(ro.seed);
  for (int k = 0; k < std::max(1, ro.restarts) * 4; ++k) {
    Eigen::VectorXd q(c.dof());
    for (int i = 0; i < c.dof(); ++i) {
      const Joint& j = c.joints[std::size_t(i)];
      q[i] = k == 0 ? 0.5 * (lower_limit(j) + upper_limit(j)) : rng.uniform(lower_limit(j), upper_limit(j));
    }
    if (solve_ik(c, t, q, f, o.margin) && manipulability(f.J) >= ro.manipulability * ro.best) return q;
  }
  fail(Exit::data, "", "no configuration within the joint limits less the margin puts the tool above the run's first point "
                       "(tec-track reach shows what the arm reaches; --object-pose moves the object)");
}

// Segment durations within the velocity limits, then lengthened where a joint's acceleration
// at a waypoint (the change of its segment velocities over the mean of the two durations;
// at rest before the first and after the last) exceeds its limit: by the square root of the
// excess, which the acceleration scales with.
// `d` holds each segment's wanted duration (0: as short as the velocity limits allow).
Eigen::VectorXd durations(const Eigen::MatrixXd& q, const Eigen::VectorXd& vmax, const Eigen::VectorXd& amax, Eigen::VectorXd d) {
  const Eigen::Index K = q.rows(), n = q.cols();
  for (Eigen::Index k = 0; k + 1 < K; ++k)
    d[k] = std::max({d[k], 1e-3, ((q.row(k + 1) - q.row(k)).cwiseAbs().transpose().cwiseQuotient(vmax)).maxCoeff()});
  for (int pass = 0; pass < 200; ++pass) {
    bool changed = false;
    for (Eigen::Index k = 0; k < K; ++k) {
      const Eigen::VectorXd before = k > 0 ? Eigen::VectorXd((q.row(k) - q.row(k - 1)).transpose() / d[k - 1]) : Eigen::VectorXd::Zero(n);
      const Eigen::VectorXd after = k + 1 < K ? Eigen::VectorXd((q.row(k + 1) - q.row(k)).transpose() / d[k]) : Eigen::VectorXd::Zero(n);
      const double span = 0.5 * ((k > 0 ? d[k - 1] : 0.0) + (k + 1 < K ? d[k] : 0.0));
      if (!(span > 0)) continue;
      const double excess = ((after - before).cwiseAbs() / span).cwiseQuotient(amax).maxCoeff();
      if (excess <= 1 + 1e-9) continue;
      const double f = std::sqrt(excess) * (1 + 1e-6);
      if (k > 0) d[k - 1] *= f;
      if (k + 1 < K) d[k] *= f;
      changed = true;
    }
    if (!changed) break;
  }
  return d;
}

}  // namespace

Plan plan_path(const Chain& c, const CoverLines& lines, const PlanOptions& o, const ReachOptions& given) {
  ReachOptions ro = given;
  if (!(ro.best > 0)) ro.best = best_manipulability(c, ro.seed);
  const std::vector<Waypoint> w = waypoints(c, lines, o.approach);
  const auto K = Eigen::Index(w.size());
  Plan p;
  p.q.resize(K, c.dof());
  p.target.resize(K, 6);
  p.tool.resize(K, 7);
  p.segment.resize(w.size());
  Frames f;
  Eigen::VectorXd q = first_configuration(c, {w[0].point, w[0].axis}, o, ro, f);
  for (Eigen::Index k = 0; k < K; ++k) {
    const Waypoint& x = w[std::size_t(k)];
    Eigen::VectorXd next = q;
    if (!solve_ik(c, {x.point, x.axis}, next, f, o.margin))
      fail(Exit::data, "", "sample " + std::to_string(k) + " of the plan (" + std::string(x.segment == 0 ? "approach" : x.segment == 3 ? "retreat" : "the run's step " + std::to_string(k - kApproachSamples)) +
                               "): no configuration within the joint limits less the margin on the branch followed (tec-track reach shows where the arm reaches)");
    const double jump = (next - q).cwiseAbs().maxCoeff();
    if (k > 0 && jump > o.max_jump)
      fail(Exit::data, "", "sample " + std::to_string(k) + " of the plan: the arm would change branch (a joint jumps " + format_significant(jump, 3) +
                               " rad): the path passes a singularity or a joint limit there");
    q = next;
    p.q.row(k) = q.transpose();
    p.target.row(k) << x.point.transpose(), x.axis.transpose();
    const Eigen::Quaterniond r(f.tool.linear());
    p.tool.row(k) << f.tool.translation().transpose(), r.x(), r.y(), r.z(), r.w();
    p.segment[std::size_t(k)] = x.segment;
    p.worst_position = std::max(p.worst_position, (f.tool.translation() - x.point).norm());
    p.worst_angle = std::max(p.worst_angle, std::acos(std::clamp(f.tool.linear().col(2).dot(x.axis), -1.0, 1.0)));
  }
  Eigen::VectorXd vmax(c.dof()), amax(c.dof());
  for (int i = 0; i < c.dof(); ++i) {
    const Joint& j = c.joints[std::size_t(i)];
    vmax[i] = o.velocity_scale * (j.velocity > 0 ? j.velocity : 1.0);
    amax[i] = o.acceleration.empty() ? 10.0 : o.acceleration[std::size_t(std::min<int>(i, int(o.acceleration.size()) - 1))];
  }
  // The run's segments at its dt, slowed by one factor for the whole run where a joint's
  // velocity or acceleration (uniform timing: Δ²q / (dt s)²) needs it.
  Eigen::VectorXd want = Eigen::VectorXd::Zero(std::max<Eigen::Index>(K - 1, 0));
  if (o.timing == PlanOptions::Timing::run && lines.dt > 0) {
    double s = 1;
    for (Eigen::Index k = 0; k + 1 < K; ++k) {
      if (p.segment[std::size_t(k)] == 0 || p.segment[std::size_t(k + 1)] == 3) continue;
      s = std::max(s, ((p.q.row(k + 1) - p.q.row(k)).cwiseAbs().transpose().cwiseQuotient(vmax)).maxCoeff() / lines.dt);
      if (k > 0 && p.segment[std::size_t(k - 1)] != 0)
        s = std::max(s, std::sqrt(((p.q.row(k + 1) - 2 * p.q.row(k) + p.q.row(k - 1)).cwiseAbs().transpose().cwiseQuotient(amax)).maxCoeff()) /
                            lines.dt);
    }
    p.slowdown = s;
    for (Eigen::Index k = 0; k + 1 < K; ++k)
      if (p.segment[std::size_t(k)] != 0 && p.segment[std::size_t(k + 1)] != 3) want[k] = s * lines.dt;
  }
  const Eigen::VectorXd d = durations(p.q, vmax, amax, want);
  p.t.resize(K);
  p.dq = Eigen::MatrixXd::Zero(K, c.dof());
  p.t[0] = 0;
  for (Eigen::Index k = 1; k < K; ++k) p.t[k] = p.t[k - 1] + d[k - 1];
  for (Eigen::Index k = 1; k + 1 < K; ++k)
    p.dq.row(k) = 0.5 * ((p.q.row(k + 1) - p.q.row(k)) / d[k] + (p.q.row(k) - p.q.row(k - 1)) / d[k - 1]);
  return p;
}

}  // namespace tec::robot
