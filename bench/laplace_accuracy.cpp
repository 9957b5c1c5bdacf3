// Figures for docs/benchmarks.md: where the reference's flaw shows and the corrected operator
// does not. Prints λ1..λ3 of a uniform unit sphere (dense: the flaw's regime) and λ3 of a
// cloud before and after moving it 10 m, in both modes.
// Run: build/bench/laplace_accuracy [points]   (default 100000)
// Exit 1 unless the corrected operator is translation invariant (|change| < 1e-9) and the
// reference's operator shows its flaw (|change| > 1 %): the smoke test rests on both.
#include <cmath>
#include <cstdio>
#include <string>

#include "tec/laplace/laplace.hpp"
#include "tec/spectral/eigs.hpp"
#include "tec/synth/synth.hpp"

namespace {

Eigen::VectorXd first(const tec::Points& p, tec::laplace::Compat compat, int k) {
  tec::laplace::Options o;
  o.compat = compat;
  const tec::laplace::Result r = tec::laplace::point_cloud_laplacian(p, o);
  tec::spectral::EigsOptions e;
  e.k = k;
  return tec::spectral::smallest_eigenpairs(r.op.C, r.op.M, e).values;
}

}  // namespace

int main(int argc, char** argv) {
  const std::size_t n = argc > 1 ? std::stoul(argv[1]) : 100000;
  tec::synth::Options o;
  o.n = n;
  o.radius = 1;
  const tec::Points sphere = tec::synth::generate(o).points;
  std::printf("unit sphere, %zu uniform points (exact: 2, 2, 2)\n", n);
  for (auto compat : {tec::laplace::Compat::none, tec::laplace::Compat::robust_laplacian}) {
    const Eigen::VectorXd ev = first(sphere, compat, 4);
    std::printf("  %-17s lambda1..3 = %.4f %.4f %.4f\n", compat == tec::laplace::Compat::none ? "default" : "robust_laplacian",
                ev[1], ev[2], ev[3]);
  }
  tec::synth::Options cup;
  cup.shape = tec::synth::Shape::cylinder;
  cup.radius = 0.04;
  cup.height = 0.1;
  cup.n = 1500;
  cup.view = Eigen::Vector3d(-1, 0, 0);
  const tec::Points near = tec::synth::generate(cup).points;
  const tec::Points far = near.rowwise() + Eigen::RowVector3d(10, 0, 0);
  std::printf("half cup, %zu points, at the origin and moved 10 m\n", cup.n);
  int status = 0;
  for (auto compat : {tec::laplace::Compat::none, tec::laplace::Compat::robust_laplacian}) {
    const Eigen::VectorXd a = first(near, compat, 4), b = first(far, compat, 4);
    const double change = (b[3] - a[3]) / a[3];
    std::printf("  %-17s lambda3 = %.2f at the origin, %.2f moved (%.2g relative change)\n",
                compat == tec::laplace::Compat::none ? "default" : "robust_laplacian", a[3], b[3], change);
    if (compat == tec::laplace::Compat::none && !(std::abs(change) < 1e-9)) {
      std::printf("laplace_accuracy: the corrected operator changed when the cloud moved\n");
      status = 1;
    }
    if (compat == tec::laplace::Compat::robust_laplacian && !(std::abs(change) > 0.01)) {
      std::printf("laplace_accuracy: --compat robust_laplacian no longer shows the reference's flaw\n");
      status = 1;
    }
  }
  return status;
}
