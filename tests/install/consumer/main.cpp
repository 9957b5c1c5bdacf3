// A program outside tec using three of its floors and no command line: the Laplacian of a flat
// square grid of spacing d (symmetric, annihilates constants, lumped mass d² inside), its first
// eigenpairs (the square's Neumann spectrum: λ₁ = λ₂ = (π/L)²), and a short coverage run on
// them that takes most of a disk target.
#include <cmath>
#include <cstdio>

#include "tec/core/version.hpp"
#include "tec/coverage/cover.hpp"
#include "tec/laplace/laplace.hpp"
#include "tec/spectral/eigs.hpp"

int main() {
  const int n = 21;
  const double d = 0.01, L = (n - 1) * d;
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
  bool ok = row_sum < 1e-9 && asymmetry < 1e-9 && std::abs(centre - d * d) < 0.02 * d * d;

  tec::spectral::EigsOptions eo;
  eo.k = 30;
  const tec::spectral::Eigenpairs e = tec::spectral::smallest_eigenpairs(r.op.C, r.op.M, eo);
  const double exact = (M_PI / L) * (M_PI / L);
  std::printf("lambda_1 %.4g, lambda_2 %.4g ((pi/L)^2 = %.4g)\n", e.values[1], e.values[2], exact);
  ok = ok && e.zero_count == 1 && std::abs(e.values[1] / exact - 1) < 0.05 && std::abs(e.values[2] / exact - 1) < 0.05;

  // A disk of radius L/5 at the centre, the agent started in a corner.
  tec::coverage::Problem pr;
  const tec::coverage::RowMatrixXd phi = e.vectors;
  pr.points = &p;
  pr.phi = &phi;
  pr.lambda = e.values;
  pr.M = r.op.M;
  pr.h = tec::laplace::neighbor_spacing(p);
  pr.p = Eigen::VectorXd::Zero(p.rows());
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    if ((p.row(i) - Eigen::RowVector3d(L / 2, L / 2, 0)).norm() < L / 5) pr.p[i] = 1;
  pr.p /= pr.p.sum();
  tec::coverage::Options o;
  o.steps = 400;
  const tec::coverage::Result run = tec::coverage::run_coverage(pr, {Eigen::Vector3d(0.02, 0.02, 0)}, o, {});
  std::printf("coverage: epsilon %.3f -> %.3f in %ld steps\n", run.epsilon0, run.epsilon, run.steps);
  ok = ok && run.epsilon < 0.5 * run.epsilon0;
  return ok ? 0 : 1;
}
