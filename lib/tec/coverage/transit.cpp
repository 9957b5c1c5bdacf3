#include "tec/coverage/transit.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "tec/geometry/kdtree.hpp"

namespace tec::coverage {

bool Flight::advance(double step, Eigen::Vector3d& x, Eigen::Vector3d& normal) {
  along = std::min(length, along + step);
  double walked = 0;
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const double seg = (path[k + 1] - path[k]).norm();
    if (walked + seg >= along && seg > 0) {
      const double f = (along - walked) / seg;
      x = path[k] + f * (path[k + 1] - path[k]);
      normal = (f < 0.5 ? normals[k] : normals[k + 1]);
      return along >= length;
    }
    walked += seg;
  }
  x = path.back();
  normal = normals.back();
  return true;
}

Transits::Transits(const Points& P, const Points* normals, const KdTree& tree, const Eigen::SparseMatrix<double>* C,
                   const Options& o, double radius, double v_max)
    : P_(P), normals_(normals && normals->rows() == P.rows() ? normals : nullptr), tree_(tree), o_(o), radius_(radius), v_max_(v_max) {
  clearance_ = o.clearance > 0 ? o.clearance : radius;
  speed_ = o.transit_speed > 0 ? o.transit_speed : v_max;
  piece_ = pieces_at(P, 2 * radius);
  part_ = C && C->rows() == P.rows() ? graph_components(*C, P, 2 * radius) : piece_;
  members_.resize(std::size_t(part_.count()));
  centroid_.assign(std::size_t(part_.count()), Eigen::Vector3d::Zero());
  for (std::size_t i = 0; i < part_.of.size(); ++i) {
    members_[std::size_t(part_.of[i])].push_back(std::uint32_t(i));
    centroid_[std::size_t(part_.of[i])] += P.row(Eigen::Index(i)).transpose();
  }
  reachable_.resize(std::size_t(part_.count()));
  for (int k = 0; k < part_.count(); ++k) {
    centroid_[std::size_t(k)] /= double(part_.points[std::size_t(k)]);
    reachable_[std::size_t(k)] = part_.points[std::size_t(k)] >= std::size_t(std::max(1, o.min_neighbors)) && part_.extent[std::size_t(k)] >= radius;
  }
}

double Transits::unreachable_mass(const Eigen::VectorXd& p) const {
  double m = 0;
  for (std::size_t i = 0; i < part_.of.size(); ++i)
    if (!reachable_[std::size_t(part_.of[i])]) m += p[Eigen::Index(i)];
  return p.sum() > 0 ? m / p.sum() : 0.0;
}

void Transits::remeasured(const CoverageField& field) {
  first_.assign(std::size_t(parts()), 0.0);
  for (std::size_t i = 0; i < part_.of.size(); ++i) first_[std::size_t(part_.of[i])] += std::pow(field.target()[Eigen::Index(i)], 2);
  left_ = first_;
}

void Transits::refresh(const CoverageField& field) {
  left_.assign(std::size_t(parts()), 0.0);
  for (std::size_t i = 0; i < part_.of.size(); ++i) left_[std::size_t(part_.of[i])] += field.source(std::uint32_t(i));
}

std::optional<Flight> Transits::leave(const AgentState& a, std::uint32_t nearest, const CoverageField& field) const {
  if (parts() < 2) return std::nullopt;
  const auto share = [&](std::size_t k) { return first_[k] > 0 ? left_[k] / first_[k] : 0.0; };
  const auto here = std::size_t(part_.of[nearest]);
  // The best other part: most source left per (distance + a footprint's width), among the
  // reachable parts at least 1 / transit_depletion times as fresh as this one.
  int best = -1;
  double score = 0;
  for (std::size_t k = 0; k < std::size_t(parts()); ++k) {
    if (k == here || !reachable_[k] || !(left_[k] > 0) || !(share(here) < o_.transit_depletion * share(k))) continue;
    const double s = left_[k] / ((centroid_[k] - a.projected).norm() + 2 * radius_);
    if (s > score) score = s, best = int(k);
  }
  if (best < 0) return std::nullopt;
  // Land where the part's source is (at least a quarter of its largest), nearest the agent:
  // the field takes over from there.
  const auto& pts = members_[std::size_t(best)];
  double top = 0;
  for (std::uint32_t i : pts) top = std::max(top, field.source(i));
  std::uint32_t q = pts.front();
  double d2 = std::numeric_limits<double>::infinity();
  for (std::uint32_t i : pts)
    if (field.source(i) >= 0.25 * top)
      if (const double d = (P_.row(i).transpose() - a.projected).squaredNorm(); d < d2) d2 = d, q = i;
  return fly(a, q, piece_.of[nearest] != piece_.of[q]);
}

std::optional<Flight> Transits::shortcut(const AgentState& a, std::uint32_t goal, double along_surface) const {
  if (!(o_.transit_shortcut > 0) || !std::isfinite(along_surface)) return std::nullopt;
  const double budget = o_.transit_shortcut * along_surface / v_max_ * speed_;  // the longest flight that pays, in m
  // No flight is shorter than the chord and the lift and descent.
  if ((P_.row(goal).transpose() - a.projected).norm() + 2 * clearance_ > budget) return std::nullopt;
  Flight f = fly(a, goal, true);
  if (!f.clear || f.length > budget) return std::nullopt;
  return f;
}

// The landing point's normal: the cloud's where it has them, else the principal axis of its
// neighbours, facing the side the agent comes from (or, when it comes along the surface's
// plane, the same way as the lift-off normal).
Eigen::Vector3d Transits::landing_normal(std::uint32_t q, const Eigen::Vector3d& from, const Eigen::Vector3d& lift) const {
  Eigen::Vector3d n;
  if (normals_ && normals_->row(q).norm() > 0) {
    n = normals_->row(q).transpose().normalized();
  } else {
    std::vector<std::uint32_t> idx;
    std::vector<double> d2;
    tree_.knn(P_.row(q).transpose(), std::size_t(std::max(3, o_.min_neighbors)), idx, d2);
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (std::uint32_t i : idx) mean += P_.row(i).transpose();
    mean /= double(idx.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (std::uint32_t i : idx) cov += (P_.row(i).transpose() - mean) * (P_.row(i).transpose() - mean).transpose();
    n = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors().col(0);
  }
  const Eigen::Vector3d towards = from - P_.row(q).transpose();
  if (std::abs(n.dot(towards)) > 0.1 * towards.norm()) return n.dot(towards) >= 0 ? n : Eigen::Vector3d(-n);
  return n.dot(lift) >= 0 ? n : Eigen::Vector3d(-n);
}

// Up `clearance` along the agent's normal, across, down along the landing normal; the crossing
// sampled every half clearance and each sample pushed out to `clearance` from its nearest
// point (three passes); a glide is the straight segment.
Flight Transits::fly(const AgentState& a, std::uint32_t q, bool lifted) const {
  Flight f;
  f.landing = q;
  f.lifted = lifted;
  const Eigen::Vector3d A0 = a.projected, B0 = P_.row(q).transpose();
  Eigen::Vector3d lift = a.normal.normalized();
  if (!normals_) {  // the agent's normal sign follows its start: lift toward the other part when that is clear
    const Eigen::Vector3d d = B0 - A0;
    if (std::abs(lift.dot(d)) > 0.1 * d.norm() && lift.dot(d) < 0) lift = -lift;
  }
  if (!f.lifted) {
    f.path = {A0, B0};
    f.normals = {lift, landing_normal(q, A0 + clearance_ * lift, lift)};
  } else {
    const Eigen::Vector3d A1 = A0 + clearance_ * lift;
    const Eigen::Vector3d land = landing_normal(q, A1, lift);
    const Eigen::Vector3d B1 = B0 + clearance_ * land;
    const auto samples = std::size_t(std::clamp(std::ceil((B1 - A1).norm() / (0.5 * clearance_)), 1.0, 2000.0));
    std::vector<Eigen::Vector3d> mid(samples + 1);
    for (std::size_t k = 0; k <= samples; ++k) mid[k] = A1 + (B1 - A1) * (double(k) / double(samples));
    std::vector<std::uint32_t> idx;
    std::vector<double> d2;
    for (int pass = 0; pass < 3; ++pass)
      for (Eigen::Vector3d& s : mid) {
        tree_.knn(s, 1, idx, d2);
        const Eigen::Vector3d y = P_.row(idx[0]).transpose(), away = s - y;
        if (away.norm() >= clearance_) continue;
        if (pass == 0) f.clear = false;
        s = y + clearance_ * (away.norm() > 1e-12 * clearance_ ? Eigen::Vector3d(away.normalized()) : lift);
      }
    f.path.push_back(A0);
    f.normals.push_back(lift);
    for (std::size_t k = 0; k <= samples; ++k) {
      f.path.push_back(mid[k]);
      f.normals.push_back(k * 2 <= samples ? lift : land);
      tree_.knn(mid[k], 1, idx, d2);
      f.min_clearance = std::min(f.min_clearance, std::sqrt(d2[0]));
    }
    f.path.push_back(B0);
    f.normals.push_back(land);
  }
  for (std::size_t k = 0; k + 1 < f.path.size(); ++k) f.length += (f.path[k + 1] - f.path[k]).norm();
  return f;
}

}  // namespace tec::coverage
