#include "tec/robot/reach.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

#include <Eigen/Cholesky>

#include "tec/core/random.hpp"
#include "tec/geometry/kdtree.hpp"

namespace tec::robot {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Rotation errors weigh as this many metres per radian in the IK's task: a 0.1 m lever, so a
// degree counts as 1.7 mm.
constexpr double kLever = 0.1;
constexpr double kPositionTolerance = 1e-4;            // m
const double kAxisTolerance = std::cos(0.2 * M_PI / 180);  // 0.2°
constexpr int kIterations = 80;

Eigen::Isometry3d motion(const Joint& j, double q) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (j.prismatic) T.translation() = q * j.axis;
  else T.linear() = Eigen::AngleAxisd(q, j.axis).toRotationMatrix();
  return T;
}

// A unit vector perpendicular to a.
Eigen::Vector3d perpendicular(const Eigen::Vector3d& a) {
  const Eigen::Vector3d t = std::abs(a.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return a.cross(t).normalized();
}

// The lowest height any point of shape s reaches at world pose W.
double lowest(const CollisionShape& s, const Eigen::Isometry3d& W) {
  const Eigen::Vector3d c = W.translation();
  const Eigen::Matrix3d& R = W.linear();
  switch (s.kind) {
    case CollisionShape::sphere: return c.z() - s.half.x();
    case CollisionShape::box: return c.z() - (R.row(2).cwiseAbs().dot(s.half));
    case CollisionShape::cylinder: {
      const double up = std::abs(R(2, 2));
      return c.z() - (up * s.half.z() + std::sqrt(std::max(0.0, 1 - up * up)) * s.half.x());
    }
  }
  return c.z();
}

}  // namespace

const char* reason_name(int r) {
  switch (r) {
    case no_ik: return "no configuration within the joint limits (less the margin) puts the tool there";
    case singular: return "only near a singularity (manipulability below the threshold)";
    case collision: return "only with a link in the cloud or below the table";
    default: return "reachable";
  }
}

double lower_limit(const Joint& j) { return j.lower > -1e8 ? j.lower : -M_PI; }
double upper_limit(const Joint& j) { return j.upper < 1e8 ? j.upper : M_PI; }

void forward(const Chain& c, const Eigen::VectorXd& q, Frames& f) {
  const int n = c.dof();
  f.body.resize(std::size_t(n));
  f.J.resize(6, n);
  Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Vector3d> axis(static_cast<std::size_t>(n)), at(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const Joint& j = c.joints[std::size_t(i)];
    M = M * j.origin;
    axis[std::size_t(i)] = M.linear() * j.axis;
    at[std::size_t(i)] = M.translation();
    M = M * motion(j, q[i]);
    f.body[std::size_t(i)] = M;
  }
  f.tool = M * c.tip_offset * c.tool;
  const Eigen::Vector3d p = f.tool.translation();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d& a = axis[std::size_t(i)];
    if (c.joints[std::size_t(i)].prismatic) f.J.col(i) << Eigen::Vector3d::Zero(), a;
    else f.J.col(i) << a, a.cross(p - at[std::size_t(i)]);
  }
}

double manipulability(const Jacobian& J) {
  const Eigen::Matrix<double, 6, 6> JJ = J * J.transpose();
  return std::sqrt(std::max(0.0, JJ.determinant()));
}

double best_manipulability(const Chain& c, std::uint64_t seed) {
  Rng rng(seed);
  Frames f;
  Eigen::VectorXd q(c.dof());
  double best = 0;
  for (int k = 0; k < 4096; ++k) {
    for (int i = 0; i < c.dof(); ++i) q[i] = rng.uniform(lower_limit(c.joints[std::size_t(i)]), upper_limit(c.joints[std::size_t(i)]));
    forward(c, q, f);
    best = std::max(best, manipulability(f.J));
  }
  return best;
}

double limit_margin(const Chain& c, const Eigen::VectorXd& q) {
  double m = std::numeric_limits<double>::infinity();
  for (int i = 0; i < c.dof(); ++i) {
    const Joint& j = c.joints[std::size_t(i)];
    m = std::min({m, q[i] - lower_limit(j), upper_limit(j) - q[i]});
  }
  return m;
}

// Damped least squares on the position (3) and the axis (2: the rotation about the tool axis
// is free, so the rotation error and the Jacobian's rotation rows are taken along two
// directions across the axis); the damping shrinks with the error, so the last steps are
// Gauss–Newton's. The redundancy pulls toward the middle of each joint's range, projected
// into the null space of the five rows. Each step is clamped into the limits less `margin`.
bool solve_ik(const Chain& c, const ToolTarget& t, Eigen::VectorXd& q, Frames& f, double margin) {
  const int n = c.dof();
  Eigen::VectorXd lo(n), hi(n), mid(n), span(n);
  for (int i = 0; i < n; ++i) {
    const Joint& j = c.joints[std::size_t(i)];
    lo[i] = lower_limit(j) + margin, hi[i] = upper_limit(j) - margin;
    if (lo[i] > hi[i]) lo[i] = hi[i] = 0.5 * (lower_limit(j) + upper_limit(j));
    mid[i] = 0.5 * (lo[i] + hi[i]), span[i] = std::max(1e-6, hi[i] - lo[i]);
  }
  q = q.cwiseMax(lo).cwiseMin(hi);
  const Eigen::Vector3d u = perpendicular(t.axis), v = t.axis.cross(u);
  Eigen::Matrix<double, 5, Eigen::Dynamic> A(5, n);
  Eigen::Matrix<double, 5, 1> e;
  for (int it = 0; it < kIterations; ++it) {
    forward(c, q, f);
    const Eigen::Vector3d ep = t.point - f.tool.translation(), z = f.tool.linear().col(2);
    const double cosine = z.dot(t.axis);
    if (ep.norm() < kPositionTolerance && cosine > kAxisTolerance) return true;
    // The rotation taking z onto the axis, as an angle times its unit axis (antiparallel: any
    // perpendicular).
    Eigen::Vector3d w = z.cross(t.axis);
    const double s = w.norm();
    if (s > 1e-12) w *= std::atan2(s, cosine) / s;
    else if (cosine < 0) w = M_PI * u;
    A.row(0) = kLever * u.transpose() * f.J.topRows<3>();
    A.row(1) = kLever * v.transpose() * f.J.topRows<3>();
    A.bottomRows<3>() = f.J.bottomRows<3>();
    e << kLever * u.dot(w), kLever * v.dot(w), ep;
    const double damping = std::min(1e-2, 0.1 * e.squaredNorm()) + 1e-10;
    const Eigen::Matrix<double, 5, 5> AA = A * A.transpose();
    Eigen::VectorXd dq = A.transpose() * (AA + damping * Eigen::Matrix<double, 5, 5>::Identity()).ldlt().solve(e);
    // Toward the middle of the ranges, in the null space of the task.
    const Eigen::VectorXd centre = -0.1 * (q - mid).cwiseQuotient(span);
    dq += centre - A.transpose() * (AA + 1e-10 * Eigen::Matrix<double, 5, 5>::Identity()).ldlt().solve(A * centre);
    const double largest = dq.cwiseAbs().maxCoeff();
    if (largest > 0.4) dq *= 0.4 / largest;
    q = (q + dq).cwiseMax(lo).cwiseMin(hi);
  }
  forward(c, q, f);
  return (t.point - f.tool.translation()).norm() < kPositionTolerance && f.tool.linear().col(2).dot(t.axis) > kAxisTolerance;
}

Obstacles::Obstacles(const Points& P, const ReachOptions& o) : P_(P), o_(o), tree_(std::make_unique<KdTree>(P)) {}
Obstacles::~Obstacles() = default;

bool Obstacles::hit(const Chain& c, const Frames& f, const Eigen::Vector3d& contact) const {
  std::vector<std::pair<std::uint32_t, double>> near;
  const double zone2 = o_.contact_zone * o_.contact_zone;
  const auto check = [&](const CollisionShape& s, const Eigen::Isometry3d& body, bool on_table) {
    const Eigen::Isometry3d W = body * s.pose;
    if (o_.table && !on_table && lowest(s, W) < o_.table_z) return true;
    if (P_.rows() == 0 || !o_.cloud) return false;
    tree_->radius(W.translation(), s.bound() + o_.clearance, near);
    if (near.empty()) return false;
    const Eigen::Isometry3d inv = body.inverse();
    for (const auto& [i, d2] : near) {
      const Eigen::Vector3d x = P_.row(i).transpose();
      if ((x - contact).squaredNorm() < zone2) continue;
      if (s.contains(inv * x, o_.clearance)) return true;
    }
    return false;
  };
  for (const CollisionShape& s : c.base_collision)
    if (check(s, Eigen::Isometry3d::Identity(), true)) return true;
  for (int i = 0; i < c.dof(); ++i)
    for (const CollisionShape& s : c.joints[std::size_t(i)].collision)
      if (check(s, f.body[std::size_t(i)], false)) return true;
  return false;
}

PointReach reach_point(const Chain& c, const Obstacles& obs, const ToolTarget& t, const std::vector<Eigen::VectorXd>& seeds,
                       const ReachOptions& o) {
  PointReach out;
  out.tilt = out.manipulability = out.margin = kNaN;
  out.failed_on = no_ik;
  Frames f;
  // The normal first, then rings of tilt up to the tolerance: the first valid is the least tilt.
  std::vector<std::pair<double, Eigen::Vector3d>> axes{{0.0, t.axis}};
  if (o.tilt > 0) {
    const Eigen::Vector3d u = perpendicular(t.axis), v = t.axis.cross(u);
    for (int ring = 1; ring <= 3; ++ring) {
      const double th = o.tilt * ring / 3;
      for (int k = 0; k < 8; ++k) {
        const double phi = 2 * M_PI * k / 8;
        axes.emplace_back(th, std::cos(th) * t.axis + std::sin(th) * (std::cos(phi) * u + std::sin(phi) * v));
      }
    }
  }
  Eigen::VectorXd q, last;
  for (std::size_t a = 0; a < axes.size(); ++a) {
    const ToolTarget target{t.point, axes[a].second};
    // The normal from every seed; a tilted axis from the first two (the neighbours') and from
    // where the last converged attempt ended.
    std::vector<std::pair<int, Eigen::VectorXd>> starts;
    for (std::size_t k = 0; k < seeds.size() && (a == 0 || k < 2); ++k) starts.emplace_back(int(k), seeds[k]);
    if (a > 0 && last.size()) starts.emplace_back(-1, last);
    for (auto& [from, start] : starts) {
      q = start;
      if (!solve_ik(c, target, q, f, o.margin)) continue;
      last = q;
      const double w = manipulability(f.J);
      if (w < o.manipulability * o.best) {
        out.failed_on = std::max(out.failed_on, int(singular));
        continue;
      }
      if (obs.hit(c, f, t.point)) {
        out.failed_on = collision;
        continue;
      }
      out.reachable = true;
      out.failed_on = none;
      out.tilt = axes[a].first, out.manipulability = w, out.margin = limit_margin(c, q), out.q = q, out.seed = from;
      return out;
    }
  }
  return out;
}

ReachResult reach_cloud(const Chain& c, const Points& P, const Points& N, const ReachOptions& given,
                        const std::function<void(double)>& progress) {
  ReachOptions o = given;
  if (!(o.best > 0)) o.best = best_manipulability(c, o.seed);
  const auto n = std::size_t(P.rows());
  ReachResult r;
  r.points.resize(n);
  if (n == 0) return r;
  const Obstacles obs(P, o);
  const KdTree tree(P);
  // Restarts: the middle of the ranges, then seeded draws within the limits (the same for
  // every point, so a point's result does not depend on what was swept before it).
  std::vector<Eigen::VectorXd> restarts;
  Eigen::VectorXd mid(c.dof());
  for (int i = 0; i < c.dof(); ++i) mid[i] = 0.5 * (lower_limit(c.joints[std::size_t(i)]) + upper_limit(c.joints[std::size_t(i)]));
  restarts.push_back(mid);
  Rng rng(o.seed);
  for (int k = 1; k < o.restarts; ++k) {
    Eigen::VectorXd q(c.dof());
    for (int i = 0; i < c.dof(); ++i) q[i] = rng.uniform(lower_limit(c.joints[std::size_t(i)]), upper_limit(c.joints[std::size_t(i)]));
    restarts.push_back(q);
  }
  // Breadth first over the 8-nearest-neighbour graph from the point nearest the base; a new
  // tree from the first unvisited point when one runs out.
  std::vector<std::int64_t> parent(n, -1);
  std::vector<std::uint8_t> seen(n, 0);
  std::deque<std::uint32_t> queue;
  std::vector<std::uint32_t> idx;
  std::vector<double> d2;
  Eigen::Index first = 0;
  P.rowwise().squaredNorm().minCoeff(&first);
  std::size_t next_root = 0, done = 0;
  Eigen::VectorXd last_good;
  const auto push_root = [&](std::uint32_t i) { seen[i] = 1, queue.push_back(i); };
  push_root(std::uint32_t(first));
  while (done < n) {
    if (queue.empty()) {
      while (seen[next_root]) ++next_root;
      push_root(std::uint32_t(next_root));
    }
    const std::uint32_t i = queue.front();
    queue.pop_front();
    // The point it was reached from, the last point solved, then the restarts.
    std::vector<Eigen::VectorXd> seeds;
    if (parent[i] >= 0 && r.points[std::size_t(parent[i])].reachable) seeds.push_back(r.points[std::size_t(parent[i])].q);
    if (last_good.size()) seeds.push_back(last_good);
    const int neighbours = int(seeds.size());
    seeds.insert(seeds.end(), restarts.begin(), restarts.end());
    Eigen::Vector3d normal = N.row(i).transpose();
    PointReach& pr = r.points[i];
    if (normal.norm() > 0) {
      pr = reach_point(c, obs, ToolTarget{P.row(i).transpose(), -normal.normalized()}, seeds, o);
    } else {
      pr.tilt = pr.manipulability = pr.margin = kNaN;
      pr.failed_on = no_ik;
    }
    if (pr.reachable) {
      last_good = pr.q;
      if (pr.seed < neighbours) ++r.from_neighbour;  // (−1: from a tilted attempt's end, itself a neighbour's)
    }
    ++done;
    if (progress && done % 256 == 0) progress(double(done) / double(n));
    tree.knn(P.row(i).transpose(), 9, idx, d2);
    for (std::uint32_t j : idx)
      if (!seen[j]) seen[j] = 1, parent[j] = i, queue.push_back(j);
  }
  return r;
}

}  // namespace tec::robot
