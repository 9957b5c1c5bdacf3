#include "tec/robot/reach.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

#include <Eigen/Cholesky>

#include "tec/core/paths.hpp"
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
constexpr double kAxisSlack = 0.2 * M_PI / 180;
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

Eigen::Isometry3d object_in_front(const Points& cloud, const Eigen::Vector3d& up) {
  Eigen::Isometry3d P = Eigen::Isometry3d::Identity();
  if (up.norm() > 0) P.linear() = Eigen::Quaterniond::FromTwoVectors(up.normalized(), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d centre = cloud.rows() ? Eigen::Vector3d(cloud.colwise().mean().transpose()) : Eigen::Vector3d::Zero();
  P.translation() = Eigen::Vector3d(0.5, 0, 0.2) - P.linear() * centre;
  return P;
}

bool shipped_arm(const std::string& name, std::string& urdf, std::string& base, std::string& tip) {
  if (name == "panda") urdf = data_file("robots/panda.urdf"), base = "panda_link0", tip = "panda_link8";
  else if (name == "ur5e") urdf = data_file("robots/ur5e.urdf"), base = "base_link", tip = "tool0";
  else return false;
  return true;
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
bool solve_ik(const Chain& c, const ToolTarget& t, Eigen::VectorXd& q, Frames& f, double margin, double* miss, double cone) {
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
  double best = std::numeric_limits<double>::infinity();
  int best_at = 0;
  for (int it = 0; it < kIterations; ++it) {
    forward(c, q, f);
    const Eigen::Vector3d ep = t.point - f.tool.translation(), z = f.tool.linear().col(2);
    const double cosine = z.dot(t.axis);
    Eigen::Vector3d w = z.cross(t.axis);
    const double s = w.norm(), angle = std::atan2(s, cosine);
    // Within a cone: only the part of the angle beyond it is an error.
    const double off = cone > 0 ? std::max(0.0, angle - cone) : angle;
    if (miss) *miss = ep.norm();
    if (ep.norm() < kPositionTolerance && (cone > 0 ? angle <= cone + kAxisSlack : cosine > kAxisTolerance)) return true;
    // Stuck (a joint limit, a target out of reach): no tenth better in 15 steps.
    const double err = ep.norm() + kLever * (cone > 0 ? std::max(0.0, angle - cone) : angle);
    if (err < 0.9 * best) best = err, best_at = it;
    else if (it - best_at > 15) return false;
    // The rotation taking z toward the axis by `off`, as an angle times its unit axis
    // (antiparallel: any perpendicular).
    if (s > 1e-12) w *= off / s;
    else w = cosine < 0 ? Eigen::Vector3d(M_PI * u) : Eigen::Vector3d::Zero();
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
  if (miss) *miss = (t.point - f.tool.translation()).norm();
  const double cosine = f.tool.linear().col(2).dot(t.axis);
  return (t.point - f.tool.translation()).norm() < kPositionTolerance &&
         (cone > 0 ? std::acos(std::clamp(cosine, -1.0, 1.0)) <= cone + kAxisSlack : cosine > kAxisTolerance);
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

double arm_reach(const Chain& c) {
  double r = c.tip_offset.translation().norm() + c.tool.translation().norm();
  for (std::size_t i = 1; i < c.joints.size(); ++i) r += c.joints[i].origin.translation().norm();
  return r;
}

PointReach reach_point(const Chain& c, const Obstacles& obs, const ToolTarget& t, const std::vector<Eigen::VectorXd>& seeds,
                       const ReachOptions& o) {
  PointReach out;
  out.tilt = out.manipulability = out.margin = kNaN;
  out.failed_on = no_ik;
  // Farther from the first joint than the links and the tool are long: out of reach, no IK.
  if ((t.point - c.joints.front().origin.translation()).norm() > arm_reach(c) * (1 + 1e-9)) return out;
  Frames f;
  // Along the normal from every seed; then, if none gave a valid configuration, within the
  // cone of the tilt tolerance (the IK leaning no more than it must).
  Eigen::VectorXd q;
  double closest = std::numeric_limits<double>::infinity();
  // A tilt moves the flange by at most the tool's length times its sine: where every attempt
  // along the normal stopped farther than that (and a centimetre) from the point, no tilt helps.
  const double tilt_reach = c.tool.translation().norm() * std::sin(o.tilt) + 0.01;
  // Whether the configuration at q (its frames in f) is one the arm may take; notes why not.
  const auto valid = [&](double& w) {
    w = manipulability(f.J);
    if (w < o.manipulability * o.best) {
      out.failed_on = std::max(out.failed_on, int(singular));
      return false;
    }
    if (obs.hit(c, f, t.point)) {
      out.failed_on = collision;
      return false;
    }
    return true;
  };
  const auto tilt_of = [&] { return std::acos(std::clamp(f.tool.linear().col(2).dot(t.axis), -1.0, 1.0)); };
  for (int pass = 0; pass < (o.tilt > 0 ? 2 : 1); ++pass) {
    if (pass == 1 && closest > tilt_reach) break;
    for (std::size_t k = 0; k < seeds.size(); ++k) {
      q = seeds[k];
      double miss = 0, w = 0;
      const bool solved = solve_ik(c, t, q, f, o.margin, &miss, pass == 0 ? 0.0 : o.tilt);
      closest = std::min(closest, miss);
      if (!solved || !valid(w)) continue;
      out.reachable = true;
      out.failed_on = none;
      out.tilt = pass == 0 ? 0.0 : tilt_of(), out.manipulability = w, out.margin = limit_margin(c, q), out.q = q, out.seed = int(k);
      // In the cone the IK stops at the first tilt that serves: halve it while a valid
      // configuration is found from there (three times at most), so the tilt reported is near
      // the least.
      for (int halving = 0; halving < 3 && pass == 1 && out.tilt > kAxisSlack; ++halving) {
        Eigen::VectorXd r = out.q;
        if (!solve_ik(c, t, r, f, o.margin, nullptr, 0.5 * out.tilt) || !valid(w)) break;
        out.tilt = tilt_of(), out.manipulability = w, out.margin = limit_margin(c, r), out.q = r;
      }
      out.failed_on = none;
      return out;
    }
  }
  // The cone's configurations met an obstacle or a singularity: other leanings may not. Eight
  // azimuths at each of three tilts, from the neighbours' seeds.
  if (o.tilt > 0 && out.failed_on != no_ik) {
    const Eigen::Vector3d u = perpendicular(t.axis), v = t.axis.cross(u);
    for (int ring = 1; ring <= 3; ++ring)
      for (int a = 0; a < 8; ++a) {
        const double th = o.tilt * ring / 3, phi = 2 * M_PI * a / 8;
        const ToolTarget leaning{t.point, std::cos(th) * t.axis + std::sin(th) * (std::cos(phi) * u + std::sin(phi) * v)};
        for (std::size_t k = 0; k < std::min<std::size_t>(seeds.size(), 3); ++k) {
          q = seeds[k];
          double w = 0;
          if (!solve_ik(c, leaning, q, f, o.margin) || !valid(w)) continue;
          out.reachable = true;
          out.failed_on = none;
          out.tilt = tilt_of(), out.manipulability = w, out.margin = limit_margin(c, q), out.q = q, out.seed = int(k);
          return out;
        }
      }
  }
  return out;
}

ReachResult reach_cloud(const Chain& c, const Points& P, const Points& N, const ReachOptions& given,
                        const std::function<void(double)>& progress, const Points* obstacles) {
  ReachOptions o = given;
  if (!(o.best > 0)) o.best = best_manipulability(c, o.seed);
  const auto n = std::size_t(P.rows());
  ReachResult r;
  r.points.resize(n);
  if (n == 0) return r;
  const Obstacles obs(obstacles ? *obstacles : P, o);
  const KdTree tree(P);
  // Restarts: the middle of the ranges, then seeded draws within the limits (the same for
  // every point, so a point's result does not depend on what was swept before it).
  std::vector<Eigen::VectorXd> restarts;
  Eigen::VectorXd mid(c.dof());
  for (int i = 0; i < c.dof(); ++i) mid[i] = 0.5 * (lower_limit(c.joints[std::size_t(i)]) + upper_limit(c.joints[std::size_t(i)]));
  restarts.push_back(mid);
  Rng rng(o.brute_force > 0 ? o.seed ^ 0x9e3779b97f4a7c15ULL : o.seed);
  for (int k = 1; k < (o.brute_force > 0 ? o.brute_force + 1 : o.restarts); ++k) {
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
    if (o.brute_force == 0 && parent[i] >= 0 && r.points[std::size_t(parent[i])].reachable) seeds.push_back(r.points[std::size_t(parent[i])].q);
    if (o.brute_force == 0 && last_good.size()) seeds.push_back(last_good);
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

namespace {

// The grid's poses: the cloud placed by `base`, turned by yaw about the vertical through its
// centre, the centre moved to (x, y) at its height.
std::vector<Eigen::Isometry3d> grid_poses(const Points& cloud, const Eigen::Isometry3d& base, const PlaceOptions& po) {
  const Eigen::Vector3d centre = base * Eigen::Vector3d(cloud.colwise().mean().transpose());
  std::vector<Eigen::Isometry3d> out;
  const auto count = [&](double a, double b) { return std::max(1, int(std::floor((b - a) / po.step + 1e-9)) + 1); };
  const int nx = count(po.x0, po.x1), ny = count(po.y0, po.y1);
  for (int ix = 0; ix < nx; ++ix)
    for (int iy = 0; iy < ny; ++iy)
      for (int k = 0; k < po.yaws; ++k) {
        Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
        T.linear() = Eigen::AngleAxisd(2 * M_PI * k / po.yaws, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        T.translation() = Eigen::Vector3d(po.x0 + ix * po.step, po.y0 + iy * po.step, centre.z()) - T.linear() * centre;
        out.push_back(T * base);
      }
  return out;
}

}  // namespace

PlaceResult place_object(const Chain& c, const Points& cloud, const Points& normals, const Eigen::VectorXd& p,
                         const Eigen::Isometry3d& base, const ReachOptions& given, const PlaceOptions& po,
                         const std::function<void(double)>& progress) {
  PlaceResult r;
  ReachOptions o = given;
  if (!(o.best > 0)) o.best = best_manipulability(c, o.seed);
  // The target's points (every point without a target), a stride through them.
  std::vector<std::uint32_t> target;
  for (Eigen::Index i = 0; i < cloud.rows(); ++i)
    if (p.size() == 0 || p[i] > 0) target.push_back(std::uint32_t(i));
  const std::size_t stride = std::max<std::size_t>(1, (target.size() + std::size_t(po.max_points) - 1) / std::size_t(std::max(1, po.max_points)));
  for (std::size_t k = 0; k < target.size(); k += stride) r.evaluated.push_back(target[k]);
  Eigen::VectorXd w(Eigen::Index(r.evaluated.size()));
  for (std::size_t k = 0; k < r.evaluated.size(); ++k) w[Eigen::Index(k)] = p.size() ? p[r.evaluated[k]] : 1.0;
  if (w.sum() > 0) w /= w.sum();
  const std::vector<Eigen::Isometry3d> poses = grid_poses(cloud, base, po);
  Points all(cloud.rows(), 3), P(Eigen::Index(r.evaluated.size()), 3), N(P.rows(), 3);
  for (std::size_t t = 0; t < poses.size(); ++t) {
    const Eigen::Isometry3d& T = poses[t];
    all = placed(cloud, T);
    for (std::size_t k = 0; k < r.evaluated.size(); ++k) {
      P.row(Eigen::Index(k)) = all.row(r.evaluated[k]);
      N.row(Eigen::Index(k)) = (T.linear() * Eigen::Vector3d(normals.row(r.evaluated[k]).transpose())).transpose();
    }
    const ReachResult rr = reach_cloud(c, P, N, o, {}, &all);
    std::vector<std::uint8_t> in(r.evaluated.size());
    double share = 0, dexterity = 0;
    for (std::size_t k = 0; k < in.size(); ++k) {
      in[k] = rr.points[k].reachable;
      if (in[k]) share += w[Eigen::Index(k)], dexterity += w[Eigen::Index(k)] * rr.points[k].manipulability / o.best;
    }
    share = std::min(1.0, share);
    r.tried.push_back({T, share, share > 0 ? dexterity / share : 0.0});
    r.reach.push_back(std::move(in));
    // The most mass in reach; of poses alike in it (to rounding), the most dexterous.
    const Placement& b = r.tried[r.best];
    if (share > b.share + 1e-9 || (share > b.share - 1e-9 && r.tried.back().dexterity > b.dexterity)) r.best = t;
    if (progress) progress(double(t + 1) / double(poses.size()));
  }
  // Setups: greedy set cover of what any pose reaches.
  std::vector<std::uint8_t> any(r.evaluated.size(), 0), got(r.evaluated.size(), 0);
  for (const auto& in : r.reach)
    for (std::size_t k = 0; k < in.size(); ++k) any[k] |= in[k];
  for (std::size_t k = 0; k < any.size(); ++k) r.any += any[k] ? w[Eigen::Index(k)] : 0.0;
  while (r.by_setups < po.cover * r.any - 1e-12) {
    std::size_t pick = 0;
    double add = 0;
    for (std::size_t t = 0; t < r.reach.size(); ++t) {
      double a = 0;
      for (std::size_t k = 0; k < got.size(); ++k) a += r.reach[t][k] && !got[k] ? w[Eigen::Index(k)] : 0.0;
      if (a > add + 1e-15) add = a, pick = t;
    }
    if (!(add > 0)) break;
    // The first setup is the best pose (ties broken by dexterity, as there).
    if (r.setups.empty()) pick = r.best, add = r.tried[r.best].share;
    for (std::size_t k = 0; k < got.size(); ++k) got[k] |= r.reach[pick][k];
    r.setups.push_back(pick);
    r.setup_adds.push_back(add);
    r.by_setups += add;
  }
  return r;
}

Points placed(const Points& points, const Eigen::Isometry3d& pose) {
  Points out(points.rows(), 3);
  for (Eigen::Index i = 0; i < points.rows(); ++i) out.row(i) = (pose * Eigen::Vector3d(points.row(i).transpose())).transpose();
  return out;
}

Points turned(const Points& directions, const Eigen::Isometry3d& pose) {
  Points out(directions.rows(), 3);
  for (Eigen::Index i = 0; i < directions.rows(); ++i)
    out.row(i) = (pose.linear() * Eigen::Vector3d(directions.row(i).transpose())).transpose();
  return out;
}

}  // namespace tec::robot
