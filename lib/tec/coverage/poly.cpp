#include "tec/coverage/poly.hpp"

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

namespace tec::coverage {

TangentFrame tangent_frame(const Eigen::Vector3d& origin, const Eigen::Vector3d& normal) {
  TangentFrame f;
  f.origin = origin;
  f.normal = normal.normalized();
  Eigen::Index axis = 0;
  f.normal.cwiseAbs().minCoeff(&axis);
  const Eigen::Vector3d seed = Eigen::Vector3d::Unit(axis);
  f.e1 = (seed - seed.dot(f.normal) * f.normal).normalized();
  f.e2 = f.normal.cross(f.e1);
  return f;
}

namespace {

// The weighted design matrix in scaled coordinates (conditioning): rows √wᵢ (1, a, b, a², ab,
// b², a³, a²b, ab², b³) up to the terms the degree and the number of points allow.
Eigen::MatrixXd design(const Eigen::Matrix<double, Eigen::Dynamic, 2>& uv, const Eigen::VectorXd& weight, double scale,
                       int degree) {
  const Eigen::Index n = uv.rows();
  const int wanted = degree >= 3 ? 10 : degree == 2 ? 6 : 3;
  const int terms = std::min(wanted, n >= 10 ? 10 : n >= 6 ? 6 : 3);
  Eigen::MatrixXd X(n, terms);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double a = uv(i, 0) / scale, b = uv(i, 1) / scale, s = std::sqrt(weight[i]);
    const double m[10] = {1, a, b, a * a, a * b, b * b, a * a * a, a * a * b, a * b * b, b * b * b};
    for (int k = 0; k < terms; ++k) X(i, k) = s * m[k];
  }
  return X;
}

// ∂/∂a and ∂/∂b of each monomial at `at` (scaled): the gradient is (da·c, db·c).
void monomial_derivatives(int terms, const Eigen::Vector2d& at, double scale, Eigen::VectorXd& da, Eigen::VectorXd& db) {
  const double a = at[0] / scale, b = at[1] / scale;
  const double dA[10] = {0, 1, 0, 2 * a, b, 0, 3 * a * a, 2 * a * b, b * b, 0};
  const double dB[10] = {0, 0, 1, 0, a, 2 * b, 0, a * a, 2 * a * b, 3 * b * b};
  da = Eigen::Map<const Eigen::VectorXd>(dA, terms);
  db = Eigen::Map<const Eigen::VectorXd>(dB, terms);
}

}  // namespace

Eigen::Vector3d cubic_gradient(const TangentFrame& frame, const Eigen::Matrix<double, Eigen::Dynamic, 2>& uv,
                               const Eigen::VectorXd& value, const Eigen::VectorXd& weight, const Eigen::Vector2d& at,
                               double scale, int degree) {
  const Eigen::MatrixXd X = design(uv, weight, scale, degree);
  const Eigen::VectorXd y = weight.cwiseSqrt().cwiseProduct(value);
  const Eigen::VectorXd c = X.colPivHouseholderQr().solve(y);
  const Eigen::Index terms = X.cols();
  const double a = at[0] / scale, b = at[1] / scale;
  double ga = c[1], gb = c[2];
  if (terms >= 6) {
    ga += 2 * c[3] * a + c[4] * b;
    gb += c[4] * a + 2 * c[5] * b;
  }
  if (terms == 10) {
    ga += 3 * c[6] * a * a + 2 * c[7] * a * b + c[8] * b * b;
    gb += c[7] * a * a + 2 * c[8] * a * b + 3 * c[9] * b * b;
  }
  return (ga * frame.e1 + gb * frame.e2) / scale;
}

Eigen::Vector3d published_gradient(const TangentFrame& frame, const Eigen::Matrix<double, Eigen::Dynamic, 2>& uv,
                                   const Eigen::VectorXd& value) {
  const Eigen::Index n = uv.rows();
  if (n == 0) return Eigen::Vector3d::Zero();
  // The monomials uⁱvʲ in the published order: i = 0..3, j = 0..3−i.
  int powers[10][2], terms = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4 - i; ++j) powers[terms][0] = i, powers[terms][1] = j, ++terms;
  const double rmax = uv.rowwise().norm().maxCoeff();
  Eigen::MatrixXd F(n, terms);
  Eigen::VectorXd w(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const double r = uv.row(k).norm();
    w[k] = rmax > 0 ? std::exp(-(1 / rmax) * r * r) : 1.0;
    for (int m = 0; m < terms; ++m) F(k, m) = std::pow(uv(k, 0), powers[m][0]) * std::pow(uv(k, 1), powers[m][1]);
  }
  const Eigen::MatrixXd A = F.transpose() * w.asDiagonal() * F;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::VectorXd sv = svd.singularValues();
  Eigen::VectorXd inv = Eigen::VectorXd::Zero(sv.size());
  for (Eigen::Index k = 0; k < sv.size(); ++k)
    if (sv[k] > 1e-15 * sv[0]) inv[k] = 1 / sv[k];
  const Eigen::MatrixXd pinv = svd.matrixV() * inv.asDiagonal() * svd.matrixU().transpose();
  const Eigen::VectorXd c = (pinv * F.transpose()) * w.cwiseProduct(value);
  const double u0 = uv(0, 0), v0 = uv(0, 1);
  double gu = 0, gv = 0;
  for (int m = 0; m < terms; ++m) {
    const int i = powers[m][0], j = powers[m][1];
    if (i > 0) gu += c[m] * i * std::pow(u0, i - 1) * std::pow(v0, j);
    if (j > 0) gv += c[m] * j * std::pow(u0, i) * std::pow(v0, j - 1);
  }
  const Eigen::Vector3d g = gu * frame.e1 + gv * frame.e2;
  const double len = g.norm();
  return len > 0 ? Eigen::Vector3d(g / len) : g;
}

Eigen::Matrix<double, 2, Eigen::Dynamic> gradient_operator(const Eigen::Matrix<double, Eigen::Dynamic, 2>& uv,
                                                           const Eigen::VectorXd& weight, const Eigen::Vector2d& at,
                                                           double scale, int degree) {
  const Eigen::MatrixXd X = design(uv, weight, scale, degree);
  const Eigen::Index n = X.rows(), terms = X.cols();
  Eigen::Matrix<double, 2, Eigen::Dynamic> G = Eigen::Matrix<double, 2, Eigen::Dynamic>::Zero(2, n);
  if (n == 0) return G;
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(X);
  // Eigen's solve keeps the first r = nonzeroPivots() pivoted columns: c = P [R₁₁⁻¹ Q₁ᵀ y; 0],
  // so the functional d·c is (Q₁ R₁₁⁻ᵀ (Pᵀd)₁..r)ᵀ y: one triangular solve and one Q per derivative.
  const Eigen::Index r = qr.nonzeroPivots();
  if (r == 0) return G;
  Eigen::VectorXd da, db;
  monomial_derivatives(int(terms), at, scale, da, db);
  const Eigen::VectorXd sw = weight.cwiseSqrt();
  const auto R = qr.matrixQR().topLeftCorner(r, r).triangularView<Eigen::Upper>();
  for (int k = 0; k < 2; ++k) {
    const Eigen::VectorXd pd = qr.colsPermutation().transpose() * (k == 0 ? da : db);
    Eigen::VectorXd q = Eigen::VectorXd::Zero(n);
    q.head(r) = R.transpose().solve(pd.head(r));
    q = qr.householderQ() * q;
    G.row(k) = sw.cwiseProduct(q).transpose() / scale;
  }
  return G;
}

}  // namespace tec::coverage
