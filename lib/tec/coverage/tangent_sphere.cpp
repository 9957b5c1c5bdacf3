#include "tec/coverage/tangent_sphere.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

#include "tec/core/error.hpp"

namespace tec::coverage {
namespace {

using Vec5 = Eigen::Matrix<double, 5, 1>;
using Mat5 = Eigen::Matrix<double, 5, 5>;

Vec5 embed(const Eigen::Vector3d& x) {
  Vec5 w;
  w << x, -1.0, -0.5 * x.squaredNorm();
  return w;
}

// S² in the null basis (e∞·e₀ = −1): s·s − 2 s₄ s₅.
double square(const Vec5& s) { return s.head<3>().squaredNorm() - 2 * s[3] * s[4]; }

}  // namespace

TangentFit fit_tangent(const Points& p, const std::vector<std::uint32_t>& idx, const Eigen::Vector3d& origin, double scale) {
  if (idx.size() < 4) fail(Exit::data, "", "a tangent fit needs at least 4 neighbours, got " + std::to_string(idx.size()));
  Mat5 B = Mat5::Zero();
  for (std::uint32_t i : idx) {
    const Vec5 w = embed((p.row(i).transpose() - origin) / scale);
    B.selfadjointView<Eigen::Lower>().rankUpdate(w);
  }
  B = B.selfadjointView<Eigen::Lower>();
  // B S = λ 𝒞 S with B positive definite: with B = LLᵀ and y = LᵀS, L⁻¹𝒞L⁻ᵀ y = (1/λ) y, a
  // symmetric problem; the smallest positive λ is the largest positive 1/λ.
  Mat5 metric = Mat5::Identity();
  metric(3, 3) = metric(4, 4) = 0;
  metric(3, 4) = metric(4, 3) = -1;
  // A tiny ridge keeps B definite when the neighbours are exactly coplanar (then λ = 0 is the plane).
  const double ridge = 1e-14 * B.trace();
  Eigen::LLT<Mat5> llt(B + ridge * Mat5::Identity());
  const Mat5 Linv = llt.matrixL().solve(Mat5::Identity());
  const Mat5 A = Linv * metric * Linv.transpose();
  Eigen::SelfAdjointEigenSolver<Mat5> es(A);
  const Eigen::Index top = 4;  // eigenvalues ascending: the largest μ = 1/λ
  if (!(es.eigenvalues()[top] > 0)) fail(Exit::internal, "", "the tangent fit found no positive eigenvalue");
  Vec5 S = llt.matrixU().solve(es.eigenvectors().col(top));
  S /= std::sqrt(std::max(square(S), std::numeric_limits<double>::min()));
  TangentFit f;
  f.origin = origin;
  f.scale = scale;
  if (S[4] < 0) S = -S;  // sign: s₅ ≥ 0 (the centre is then s/s₅)
  f.S = S;
  const double radius = 1.0 / std::max(std::abs(S[4]), 1e-300);  // √(S²)/|s₅| with S² = 1
  if (radius > 1e4) {
    f.plane = true;
    f.radius = std::numeric_limits<double>::infinity();
    const double len = S.head<3>().norm();
    f.normal = S.head<3>() / len;
    f.offset = S[3] / len * scale + f.normal.dot(origin);
  } else {
    f.center = S.head<3>() / S[4] * scale + origin;
    f.radius = radius * scale;
  }
  return f;
}

std::vector<double> fit_residuals(const TangentFit& f, const Points& p, const std::vector<std::uint32_t>& idx) {
  std::vector<double> r(idx.size());
  for (std::size_t k = 0; k < idx.size(); ++k)
    r[k] = std::abs(embed((p.row(idx[k]).transpose() - f.origin) / f.scale).dot(f.S)) * f.scale;
  return r;
}

Projected project_onto(const TangentFit& f, const Eigen::Vector3d& x) {
  Projected out;
  if (f.plane) {
    out.normal = f.normal;
    out.point = x - (f.normal.dot(x) - f.offset) * f.normal;
    return out;
  }
  Eigen::Vector3d d = x - f.center;
  const double len = d.norm();
  // At the centre every direction is normal: keep the last axis (never happens for a fit
  // through neighbours around x, but must not divide by zero).
  out.normal = len > 0 ? Eigen::Vector3d(d / len) : Eigen::Vector3d::UnitZ();
  out.point = f.center + f.radius * out.normal;
  return out;
}

}  // namespace tec::coverage
