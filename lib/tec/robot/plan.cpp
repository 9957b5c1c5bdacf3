#include "tec/robot/plan.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include <Eigen/Eigenvalues>

#include "tec/core/error.hpp"
#include "tec/core/random.hpp"
#include "tec/core/strings.hpp"
#include "tec/geometry/kdtree.hpp"

namespace tec::robot {
namespace {

constexpr int kApproachSamples = 10;
constexpr std::size_t kBranches = 8;  // first configurations tried

struct Waypoint {
  Eigen::Vector3d point, axis;
  std::uint8_t segment;
};

// The path in the base frame: approach, the run's steps, retreat; the axis into the surface
// from the side of the run's first normal (the side simulate presses from: a capture's normals
// face its camera, and a side chosen toward the arm's shoulder put the tool under a cup's
// bottom), kept continuous (a run's fits may flip sign between steps).
std::vector<Waypoint> waypoints(const CoverLines& lines, double approach) {
  std::vector<Waypoint> w;
  const Eigen::Index T = lines.point.rows();
  if (T == 0) fail(Exit::data, "", "the coverage run has no steps");
  Eigen::Vector3d out = lines.normal.row(0).transpose().normalized();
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

// Configurations that reach the first waypoint within the limits less the margin, away from
// singularities: from the middle of the ranges first, then seeded restarts; at most `count`.
std::vector<Eigen::VectorXd> first_configurations(const Chain& c, const ToolTarget& t, const PlanOptions& o, const ReachOptions& ro,
                                                  std::size_t count) {
  Rng rng(ro.seed);
  Frames f;
  std::vector<Eigen::VectorXd> found;
  for (int k = 0; k < std::max(1, ro.restarts) * 4 && found.size() < count; ++k) {
    Eigen::VectorXd q(c.dof());
    for (int i = 0; i < c.dof(); ++i) {
      const Joint& j = c.joints[std::size_t(i)];
      q[i] = k == 0 ? 0.5 * (lower_limit(j) + upper_limit(j)) : rng.uniform(lower_limit(j), upper_limit(j));
    }
    if (!solve_ik(c, t, q, f, o.margin) || manipulability(f.J) < ro.manipulability * ro.best) continue;
    bool known = false;  // the same configuration from another seed
    for (const Eigen::VectorXd& g : found) known = known || (g - q).cwiseAbs().maxCoeff() < 1e-3;
    if (!known) found.push_back(q);
  }
  if (found.empty())
    fail(Exit::data, "", "no configuration within the joint limits less the margin puts the tool above the run's first point "
                         "(tec-track reach shows what the arm reaches; --object-pose moves the object)");
  return found;
}

// The path from q, each sample solved from the one before (one branch), every configuration
// away from singularities and, with `obs`, its links clear of the cloud and the table: the
// samples reached (all of them, or up to the first that fails, with why in `why`).
Eigen::Index follow_branch(const Chain& c, const std::vector<Waypoint>& w, Eigen::VectorXd q, const PlanOptions& o,
                           const ReachOptions& ro, const Obstacles* obs, Plan& p, std::string& why) {
  Frames f;
  p.worst_position = p.worst_angle = 0;
  p.least_manipulability = INFINITY;
  for (std::size_t k = 0; k < w.size(); ++k) {
    const Waypoint& x = w[k];
    Eigen::VectorXd next = q;
    const std::string which = "sample " + std::to_string(k) + " of the plan";
    const std::string where =
        which + " (" + std::string(x.segment == 0 ? "approach" : x.segment == 3 ? "retreat" : "the run's step " + std::to_string(k - kApproachSamples)) + ")";
    if (!solve_ik(c, {x.point, x.axis}, next, f, o.margin)) {
      why = where + ": no configuration within the joint limits less the margin on the branch followed (tec-track reach shows where the arm reaches)";
      return Eigen::Index(k);
    }
    const double jump = (next - q).cwiseAbs().maxCoeff();
    if (k > 0 && jump > o.max_jump) {
      why = which + ": the arm would change branch (a joint jumps " + format_significant(jump, 3) +
            " rad): the path passes a singularity or a joint limit there";
      return Eigen::Index(k);
    }
    const double share = manipulability(f.J) / ro.best;
    if (share < ro.manipulability) {
      why = where + ": the branch followed passes near a singularity (manipulability " + format_significant(share, 2) + " of the arm's best)";
      return Eigen::Index(k);
    }
    if (obs && obs->hit(c, f, x.point)) {
      why = where + ": a link of the arm would hit the cloud or the table on the branch followed";
      return Eigen::Index(k);
    }
    q = next;
    const auto r = Eigen::Index(k);
    p.q.row(r) = q.transpose();
    p.target.row(r) << x.point.transpose(), x.axis.transpose();
    const Eigen::Quaterniond rot(f.tool.linear());
    p.tool.row(r) << f.tool.translation().transpose(), rot.x(), rot.y(), rot.z(), rot.w();
    p.segment[k] = x.segment;
    p.worst_position = std::max(p.worst_position, (f.tool.translation() - x.point).norm());
    p.worst_angle = std::max(p.worst_angle, std::acos(std::clamp(f.tool.linear().col(2).dot(x.axis), -1.0, 1.0)));
    p.least_manipulability = std::min(p.least_manipulability, share);
  }
  return Eigen::Index(w.size());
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

Plan plan_path(const Chain& c, const CoverLines& lines, const PlanOptions& o, const ReachOptions& given, const Points* obstacles) {
  ReachOptions ro = given;
  if (!(ro.best > 0)) ro.best = best_manipulability(c, ro.seed);
  const std::vector<Waypoint> w = waypoints(lines, o.approach);
  const auto K = Eigen::Index(w.size());
  Plan p;
  for (const Joint& j : c.joints) p.joint_names.push_back(j.name);
  p.frame = c.base;
  p.q.resize(K, c.dof());
  p.target.resize(K, 6);
  p.tool.resize(K, 7);
  p.segment.resize(w.size());
  // Of up to kBranches first configurations, the branch that follows the whole path farthest from
  // singularities (the most manipulability at its least): the middle of the ranges alone met a
  // wrist limit halfway round a cup that another posture of the same first pose followed to the end.
  const std::vector<Eigen::VectorXd> starts = first_configurations(c, {w[0].point, w[0].axis}, o, ro, kBranches);
  std::unique_ptr<Obstacles> obs;
  if (obstacles && (ro.cloud || ro.table)) obs = std::make_unique<Obstacles>(*obstacles, ro);
  Eigen::Index farthest = -1;
  std::string why;
  Plan trial = p;
  bool found = false;
  for (const Eigen::VectorXd& q0 : starts) {
    std::string failed;
    const Eigen::Index reached = follow_branch(c, w, q0, o, ro, obs.get(), trial, failed);
    ++p.branches_tried;
    if (reached < K) {
      if (reached > farthest) farthest = reached, why = failed;
      continue;
    }
    ++p.branches_complete;
    if (!found || trial.least_manipulability > p.least_manipulability) {
      const int tried = p.branches_tried, complete = p.branches_complete;
      p = trial, p.branches_tried = tried, p.branches_complete = complete;
    }
    found = true;
  }
  if (!found) fail(Exit::data, "", why + (starts.size() > 1 ? " (the farthest of " + std::to_string(starts.size()) + " branches tried)" : ""));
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

void write_plan(h5::File& f, const Plan& p) {
  f.write_vector("/plan/t", p.t);
  f.write_matrix("/plan/q", p.q);
  f.write_matrix("/plan/dq", p.dq);
  f.write_matrix("/plan/tool_pose", p.tool);
  if (p.target.rows() == p.t.size()) f.write_matrix("/plan/target", p.target);
  if (!p.segment.empty()) {
    f.write_u8("/plan/segment", p.segment.data(), p.segment.size(), 1);
    f.set_attr("/plan", "segments", std::string("0 approach, 1 contact, 2 transit, 3 retreat"));
  }
  std::string names;
  for (const std::string& n : p.joint_names) names += (names.empty() ? "" : ",") + n;
  f.set_attr("/plan", "joint_names", names);
  f.set_attr("/plan", "frame", p.frame);
}

Plan read_plan(const h5::File& f) {
  const std::string& name = f.name();
  if (!f.has("/plan/t")) fail(Exit::data, name, "has no /plan (tec-track plan or tec-bag plan writes one)");
  Plan p;
  p.t = f.read_vector("/plan/t");
  p.q = f.read_matrix("/plan/q");
  p.dq = f.read_matrix("/plan/dq");
  p.tool = f.read_matrix("/plan/tool_pose");
  const Eigen::Index K = p.t.size();
  if (K < 2) fail(Exit::data, name, "/plan has " + std::to_string(K) + " samples (needs at least 2)");
  if (p.q.rows() != K || p.dq.rows() != K || p.dq.cols() != p.q.cols() || p.tool.rows() != K || p.tool.cols() != 7)
    fail(Exit::data, name, "/plan's q, dq and tool_pose do not have one row per sample of t (and 7 tool_pose columns)");
  for (Eigen::Index k = 0; k < K; ++k)
    if (!std::isfinite(p.t[k]) || (k > 0 && !(p.t[k] > p.t[k - 1])))
      fail(Exit::data, name, "/plan/t is not increasing at sample " + std::to_string(k));
  if (!p.q.allFinite() || !p.dq.allFinite() || !p.tool.allFinite()) fail(Exit::data, name, "/plan holds a value that is not finite");
  if (f.has("/plan/target")) {
    p.target = f.read_matrix("/plan/target");
    if (p.target.rows() != K || p.target.cols() != 6) fail(Exit::data, name, "/plan/target is not (samples, 6)");
  } else {
    p.target.resize(K, 6);
    for (Eigen::Index k = 0; k < K; ++k) {
      const Eigen::Quaterniond r(p.tool(k, 6), p.tool(k, 3), p.tool(k, 4), p.tool(k, 5));
      p.target.row(k) << p.tool.row(k).head<3>(), (r.normalized() * Eigen::Vector3d::UnitZ()).transpose();
    }
  }
  if (f.has("/plan/segment")) {
    p.segment = f.read_u8("/plan/segment");
    if (Eigen::Index(p.segment.size()) != K) fail(Exit::data, name, "/plan/segment does not have one value per sample");
    for (std::uint8_t s : p.segment)
      if (s > 3) fail(Exit::data, name, "/plan/segment holds " + std::to_string(int(s)) + " (0 approach, 1 contact, 2 transit, 3 retreat)");
  }
  if (f.has_attr("/plan", "joint_names")) {
    const std::string names = f.attr("/plan", "joint_names").get<std::string>();
    for (std::string_view n : split_tokens(names, ",")) p.joint_names.emplace_back(n);
  }
  if (Eigen::Index(p.joint_names.size()) != p.q.cols())
    fail(Exit::data, name, "/plan's joint_names attribute does not name each of its " + std::to_string(p.q.cols()) + " joints");
  if (f.has_attr("/plan", "frame")) p.frame = f.attr("/plan", "frame").get<std::string>();
  return p;
}

std::vector<std::uint8_t> segments_from_surface(const Plan& p, const Points& cloud, double near) {
  const KdTree tree(cloud);
  const double far = 3 * mean_spacing(cloud);
  const Eigen::Index K = p.t.size();
  std::vector<std::uint8_t> s(std::size_t(K), 0);
  std::vector<std::uint32_t> index;
  std::vector<double> d2;
  Eigen::Index first = -1, last = -1;
  for (Eigen::Index k = 0; k < K; ++k) {
    // On the surface: near the plane of the 8 nearest points (a gap in the sampling is not a
    // lift), and not beyond the cloud's edge.
    const Eigen::Vector3d x = p.tool.row(k).head<3>().transpose();
    tree.knn(x, 8, index, d2);
    bool on = !d2.empty() && d2[0] <= far * far;
    if (on && index.size() >= 3) {
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (std::uint32_t i : index) mean += cloud.row(i).transpose();
      mean /= double(index.size());
      Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
      for (std::uint32_t i : index) cov += (cloud.row(i).transpose() - mean) * (cloud.row(i) - mean.transpose());
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> e(cov);
      on = std::abs((x - mean).dot(e.eigenvectors().col(0))) <= near;
    }
    s[std::size_t(k)] = on ? 1 : 2;
    if (on) last = k, first = first < 0 ? k : first;
  }
  if (first < 0) fail(Exit::data, "", "no sample of the plan puts the tool within " + format_significant(near * 1000, 3) + " mm of the cloud's surface");
  for (Eigen::Index k = 0; k < first; ++k) s[std::size_t(k)] = 0;
  for (Eigen::Index k = last + 1; k < K; ++k) s[std::size_t(k)] = 3;
  return s;
}

CoverLines plan_lines(const Plan& p) {
  std::vector<Eigen::Index> rows;
  for (std::size_t k = 0; k < p.segment.size(); ++k)
    if (p.segment[k] == 1 || p.segment[k] == 2) rows.push_back(Eigen::Index(k));
  if (rows.size() < 2) fail(Exit::data, "", "the plan has fewer than 2 samples in contact or in transit to follow");
  CoverLines c;
  const auto T = Eigen::Index(rows.size());
  c.point.resize(T, 3);
  c.normal.resize(T, 3);
  c.transit.resize(rows.size());
  c.time.resize(rows.size());
  for (Eigen::Index i = 0; i < T; ++i) {
    const Eigen::Index k = rows[std::size_t(i)];
    c.point.row(i) = p.target.row(k).head<3>();
    c.normal.row(i) = -p.target.row(k).tail<3>();
    c.transit[std::size_t(i)] = p.segment[std::size_t(k)] == 2;
    c.time[std::size_t(i)] = p.t[k] - p.t[rows[0]];
  }
  c.dt = c.time.back() / double(T - 1);
  return c;
}

}  // namespace tec::robot
