// A program outside tec using its library: the Laplacian of a flat grid of spacing d, whose
// weak Laplacian is symmetric and annihilates constants, and whose lumped mass at an interior
// point is about the d² of surface it stands for (the mean over the interior: exactly that).
#include <cmath>
#include <cstdio>

#include "tec/core/version.hpp"
#include "tec/laplace/laplace.hpp"

int main() {
  const int n = 21;
  const double d = 0.01;
  tec::Points p(n * n, 3);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)  // jittered: a square grid's co-circular points have no unique Delaunay fan
      p.row(i * n + j) << (i + 0.1 * std::sin(7.3 * i + 3.1 * j)) * d, (j + 0.1 * std::cos(5.7 * i - 2.3 * j)) * d, 0.0;
  const tec::laplace::Result r = tec::laplace::point_cloud_laplacian(p);
  const Eigen::SparseMatrix<double> C = r.op.C;
  const double row_sum = (C * Eigen::VectorXd::Ones(p.rows())).cwiseAbs().maxCoeff();
  const double asymmetry = (Eigen::SparseMatrix<double>(C.transpose()) - C).norm();
  double interior = 0;  // mean mass of the points two rows or more from the edge
  int count = 0;
  for (int i = 2; i < n - 2; ++i)
    for (int j = 2; j < n - 2; ++j) interior += r.op.M[i * n + j], ++count;
  const double centre = interior / count;
  std::printf("tec %s: |C 1| %.2e, |C - C^T| %.2e, mean interior M %.4g (d^2 %.4g)\n", tec::kVersion, row_sum, asymmetry, centre, d * d);
  return row_sum < 1e-9 && asymmetry < 1e-9 && std::abs(centre - d * d) < 0.02 * d * d ? 0 : 1;
}
