#include "tec/coverage/poly.hpp"

#include <Eigen/Geometry>
#include <Eigen/QR>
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

Eigen::Vector3d cubic_gradient(const TangentFrame& frame, const Eigen::Matrix<double, Eigen::Dynamic, 2>& uv,
                               const Eigen::VectorXd& value, const Eigen::VectorXd& weight, const Eigen::Vector2d& at,
                               double scale, int degree) {
  const Eigen::Index n = uv.rows();
  const int wanted = degree >= 3 ? 10 : degree == 2 ? 6 : 3;
  const int terms = std::min(wanted, n >= 10 ? 10 : n >= 6 ? 6 : 3);
  // Monomials in scaled coordinates (conditioning): 1, a, b, a², ab, b², a³, a²b, ab², b³.
  Eigen::MatrixXd X(n, terms);
  Eigen::VectorXd y(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double a = uv(i, 0) / scale, b = uv(i, 1) / scale, s = std::sqrt(weight[i]);
    const double m[10] = {1, a, b, a * a, a * b, b * b, a * a * a, a * a * b, a * b * b, b * b * b};
    for (int k = 0; k < terms; ++k) X(i, k) = s * m[k];
    y[i] = s * value[i];
  }
  const Eigen::VectorXd c = X.colPivHouseholderQr().solve(y);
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

}  // namespace tec::coverage
