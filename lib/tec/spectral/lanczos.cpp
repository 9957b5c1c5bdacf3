#include "tec/spectral/lanczos.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include <omp.h>

#include "tec/core/error.hpp"
#include "tec/core/pool.hpp"
#include "tec/core/random.hpp"
#include "tec/spectral/blas.hpp"

namespace tec::spectral {
namespace {

// Rows per chunk of the basis kernels: the partial sums are added in chunk order, so the
// result is the same with any number of threads.
constexpr Eigen::Index kChunk = 2048;

Eigen::Index chunks(Eigen::Index n) { return (n + kChunk - 1) / kChunk; }

// Threads for a kernel over `work` matrix entries: below about a millisecond of work, waking
// a helper costs more than it saves, and on a shared machine much more (measured in
// docs/benchmarks.md).
constexpr double kParallelEntries = 4e6;
int threads_for(double work) { return work >= kParallelEntries ? omp_get_max_threads() : 1; }

// h = B(:, 0:cols)ᵀ g
Eigen::VectorXd project(const Eigen::MatrixXd& B, Eigen::Index cols, const Eigen::VectorXd& g) {
  const Eigen::Index n = B.rows(), nc = chunks(n);
  if (cols == 0) return Eigen::VectorXd::Zero(0);
  if (nc == 1) {
    Eigen::VectorXd h(cols);
    blas::gemv(true, n, cols, 1.0, B.data(), B.rows(), g.data(), 0.0, h.data());
    return h;
  }
  Eigen::MatrixXd part(cols, nc);
  parallel_chunks(nc, threads_for(double(n) * double(cols)), [&](std::int64_t c) {
    const Eigen::Index r0 = c * kChunk, len = std::min(kChunk, n - r0);
    blas::gemv(true, len, cols, 1.0, B.data() + r0, B.rows(), g.data() + r0, 0.0, part.col(c).data());
  });
  Eigen::VectorXd h = part.col(0);
  for (Eigen::Index c = 1; c < nc; ++c) h += part.col(c);
  return h;
}

// x −= B(:, 0:cols) h
void subtract(const Eigen::MatrixXd& B, Eigen::Index cols, const Eigen::VectorXd& h, Eigen::Ref<Eigen::VectorXd> x) {
  const Eigen::Index n = B.rows(), nc = chunks(n);
  if (cols == 0) return;
  parallel_chunks(nc, threads_for(double(n) * double(cols)), [&](std::int64_t c) {
    const Eigen::Index r0 = c * kChunk, len = std::min(kChunk, n - r0);
    blas::gemv(false, len, cols, -1.0, B.data() + r0, B.rows(), h.data(), 1.0, x.data() + r0);
  });
}

// B(:, 0:out) = B(:, 0:in) Y, Y in × out with out ≤ in, in place by row chunks.
void rotate(Eigen::MatrixXd& B, Eigen::Index in, const Eigen::MatrixXd& Y) {
  const Eigen::Index n = B.rows(), nc = chunks(n), out = Y.cols();
  parallel_chunks(nc, threads_for(double(n) * double(in) * double(out) / 64), [&](std::int64_t c) {
    const Eigen::Index r0 = c * kChunk, len = std::min(kChunk, n - r0);
    Eigen::MatrixXd rows(len, out);
    blas::gemm(len, out, in, 1.0, B.data() + r0, B.rows(), Y.data(), Y.rows(), 0.0, rows.data(), len);
    B.block(r0, 0, len, out) = rows;
  });
}

double weighted_norm(const Eigen::VectorXd& x, const Eigen::VectorXd& w) {
  return std::sqrt(x.cwiseProduct(w).dot(x));
}

class Basis {
 public:
  Basis(const Eigen::VectorXd& w, const Eigen::MatrixXd& locked, Eigen::Index size)
      : w_(w), locked_(locked), V_(w.size(), size) {}
  Eigen::MatrixXd& V() { return V_; }
  // Orthogonalizes x against the locked directions and the first `cols` basis vectors by
  // classical Gram–Schmidt, a second pass only when the first removed most of x (Kahan's
  // "twice is enough"); returns the coefficients on the basis.
  Eigen::VectorXd orthogonalize(Eigen::Ref<Eigen::VectorXd> x, Eigen::Index cols) const {
    Eigen::VectorXd total = Eigen::VectorXd::Zero(cols);
    double before = weighted_norm(x, w_);
    for (int pass = 0; pass < 3; ++pass) {
      const Eigen::VectorXd g = x.cwiseProduct(w_);
      if (locked_.cols() > 0) subtract(locked_, locked_.cols(), project(locked_, locked_.cols(), g), x);
      const Eigen::VectorXd h = project(V_, cols, g);
      subtract(V_, cols, h, x);
      total += h;
      const double after = weighted_norm(x, w_);
      if (after > 0.7 * before) break;
      before = after;
    }
    return total;
  }

 private:
  const Eigen::VectorXd& w_;
  const Eigen::MatrixXd& locked_;
  Eigen::MatrixXd V_;
};

}  // namespace

LanczosResult thick_restart_lanczos(const Operator& op, const Eigen::VectorXd& weight, const Eigen::MatrixXd& locked,
                                    const LanczosOptions& opt) {
  const Eigen::Index n = weight.size();
  const Eigen::Index free_dims = n - locked.cols();
  const Eigen::Index nev = std::min<Eigen::Index>(opt.nev, free_dims);
  const Eigen::Index m = std::min<Eigen::Index>(
      free_dims, opt.ncv > 0 ? std::max<Eigen::Index>(opt.ncv, nev + 1) : std::max<Eigen::Index>(2 * nev + 1, nev + 32));
  LanczosResult r;
  if (nev <= 0) return r;
  Basis basis(weight, locked, m + 1);
  Eigen::MatrixXd& V = basis.V();
  Rng rng(opt.seed);
  const auto fresh_vector = [&](Eigen::Index cols) {
    // A random direction orthogonal to what is there (start, or after an invariant subspace).
    Eigen::VectorXd x(n);
    for (Eigen::Index i = 0; i < n; ++i) x[i] = rng.uniform(-1, 1);
    basis.orthogonalize(x, cols);
    return Eigen::VectorXd(x / weighted_norm(x, weight));
  };
  V.col(0) = fresh_vector(0);
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(m, m);
  Eigen::VectorXd beta = Eigen::VectorXd::Zero(m);
  Eigen::Index kept = 0;  // leading basis vectors that are Ritz vectors from the last cycle
  Eigen::VectorXd w(n);
  double scale = 0;  // the largest Ritz value seen: breakdowns and tiny values are relative to it
  for (;;) {
    for (Eigen::Index j = kept; j < m; ++j) {
      op(V.col(j).data(), w.data());
      ++r.steps;
      // The three-term recurrence (or, right after a restart, the couplings to the kept Ritz
      // vectors) first; the full pass then only removes what rounding let in.
      if (j == kept && kept > 0) {
        subtract(V, kept, T.col(kept).head(kept), w);
      } else if (j > 0) {
        w -= beta[j - 1] * V.col(j - 1);
      }
      double alpha = w.cwiseProduct(weight).dot(V.col(j));
      w -= alpha * V.col(j);
      alpha += basis.orthogonalize(w, j + 1)[j];
      T(j, j) = alpha;
      scale = std::max(scale, std::abs(alpha));
      const double b = weighted_norm(w, weight);
      if (b <= 1e-13 * scale) {
        // An invariant subspace: the recurrence decouples and goes on from a fresh direction.
        beta[j] = 0;
        V.col(j + 1) = fresh_vector(j + 1);
      } else {
        beta[j] = b;
        V.col(j + 1) = w / b;
      }
      if (j + 1 < m) T(j, j + 1) = T(j + 1, j) = beta[j];
    }
    // Graded (θ over seven decades, a zero mode at 1/|σ|): Eigen's QR iteration; LAPACK's
    // divide and conquer, 3 times faster at 1.5k points, lost the small pairs' last
    // components there (residuals 200 times larger).
    Eigen::VectorXd theta(m);  // ascending
    Eigen::MatrixXd Y;
    if (opt.graded) {
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(T);
      theta = es.eigenvalues();
      Y = es.eigenvectors();
    } else {
      Y = T;
      if (!blas::symmetric_eigen(m, Y.data(), theta.data()))
        fail(Exit::internal, "", "the eigensolver of the Lanczos matrix did not converge");
    }
    scale = std::max(scale, std::abs(theta[m - 1]));
    // Ritz residual of pair i: |β_m · y_{m,i}|; count leading converged pairs.
    int converged = 0;
    for (Eigen::Index i = 0; i < nev; ++i) {
      const Eigen::Index col = m - 1 - i;
      const double res = std::abs(beta[m - 1] * Y(m - 1, col));
      if (res > opt.tolerance * std::max(std::abs(theta[col]), 1e-12 * scale)) break;
      ++converged;
    }
    r.converged = converged;
    if (opt.on_cycle) opt.on_cycle(converged, int(nev));
    if (converged == nev || r.restarts >= opt.max_restarts || m == free_dims) {
      const Eigen::MatrixXd top = Y.rightCols(nev).rowwise().reverse();
      r.values = theta.tail(nev).reverse();
      rotate(V, m, top);
      r.vectors = V.leftCols(nev);
      if (m == free_dims) r.converged = int(nev);  // the whole space: exact up to rounding
      return r;
    }
    ++r.restarts;
    // Keep the wanted pairs and half of the others (they speed up the wanted ones); fewer
    // or more measured slower at 3k and 6k points.
    const Eigen::Index keep = std::min<Eigen::Index>(m - 2, nev + (m - nev) / 2);
    const Eigen::MatrixXd top = Y.rightCols(keep).rowwise().reverse();
    const Eigen::VectorXd coupling = beta[m - 1] * top.row(m - 1).transpose();
    const Eigen::VectorXd next = V.col(m);
    rotate(V, m, top);
    V.col(keep) = next;
    T.setZero();
    for (Eigen::Index i = 0; i < keep; ++i) {
      T(i, i) = theta[m - 1 - i];
      T(i, keep) = T(keep, i) = coupling[i];
    }
    kept = keep;
  }
}

}  // namespace tec::spectral
