#include "tec/spectral/lanczos.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include <omp.h>

#include "tec/core/error.hpp"
#include "tec/core/pool.hpp"
#include "tec/core/random.hpp"
#include "tec/spectral/blas.hpp"
#include "tec/spectral/serial_eigen.hpp"

namespace tec::spectral {
namespace {

// Rows per chunk of the basis kernels: the partial sums are added in chunk order, so the
// result is the same with any number of threads.
constexpr Eigen::Index kChunk = 2048;

constexpr double kEps = 1.1102230246251565e-16;  // unit roundoff
// The loss of orthogonality a new vector may carry before the full pass: semi-orthogonality
// (√ε) keeps the projected matrix exact to rounding (Simon 1984).
constexpr double kSemiOrthogonal = 1.0e-8;

Eigen::Index chunks(Eigen::Index n) { return (n + kChunk - 1) / kChunk; }

// Two kinds of kernel, chosen by the size of the work only, so that the result is the same
// with any --threads: below about a millisecond of work, OpenBLAS on the calling thread;
// above, Eigen's kernels on the helper threads too. Debian's serial OpenBLAS 0.3.21 is not
// safe to call from two threads at once (at 100k points its dgemv calls returned garbage and
// the Lanczos matrix went NaN), and work that size streams the basis from memory, where the
// two kinds run alike.
constexpr double kParallelEntries = 4e6;
bool parallel_work(double entries) { return entries >= kParallelEntries; }
int threads_for(bool parallel) { return parallel ? omp_get_max_threads() : 1; }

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
  const bool parallel = parallel_work(double(n) * double(cols));
  parallel_chunks(nc, threads_for(parallel), [&](std::int64_t c) {
    const Eigen::Index r0 = c * kChunk, len = std::min(kChunk, n - r0);
    if (parallel) part.col(c).noalias() = B.block(r0, 0, len, cols).transpose() * g.segment(r0, len);
    else blas::gemv(true, len, cols, 1.0, B.data() + r0, B.rows(), g.data() + r0, 0.0, part.col(c).data());
  });
  Eigen::VectorXd h = part.col(0);
  for (Eigen::Index c = 1; c < nc; ++c) h += part.col(c);
  return h;
}

// x −= B(:, 0:cols) h
void subtract(const Eigen::MatrixXd& B, Eigen::Index cols, const Eigen::VectorXd& h, Eigen::Ref<Eigen::VectorXd> x) {
  const Eigen::Index n = B.rows(), nc = chunks(n);
  if (cols == 0) return;
  const bool parallel = parallel_work(double(n) * double(cols));
  parallel_chunks(nc, threads_for(parallel), [&](std::int64_t c) {
    const Eigen::Index r0 = c * kChunk, len = std::min(kChunk, n - r0);
    if (parallel) x.segment(r0, len).noalias() -= B.block(r0, 0, len, cols) * h;
    else blas::gemv(false, len, cols, -1.0, B.data() + r0, B.rows(), h.data(), 1.0, x.data() + r0);
  });
}

// B(:, 0:out) = B(:, 0:in) Y, Y in × out with out ≤ in, in place by row chunks.
void rotate(Eigen::MatrixXd& B, Eigen::Index in, const Eigen::MatrixXd& Y) {
  const Eigen::Index n = B.rows(), nc = chunks(n), out = Y.cols();
  // A product is compute-bound, where OpenBLAS is 3 times Eigen's baseline kernels: on
  // threads only from 4·10⁹ multiply-adds (30k points at the paper's k).
  const bool parallel = parallel_work(double(n) * double(in) * double(out) / 1000);
  parallel_chunks(nc, threads_for(parallel), [&](std::int64_t c) {
    const Eigen::Index r0 = c * kChunk, len = std::min(kChunk, n - r0);
    Eigen::MatrixXd rows(len, out);  // beta = 0: BLAS does not read it
    if (parallel) rows.noalias() = B.block(r0, 0, len, in) * Y;
    else blas::gemm(len, out, in, 1.0, B.data() + r0, B.rows(), Y.data(), Y.rows(), 0.0, rows.data(), len);
    B.block(r0, 0, len, out) = rows;
  });
}

// X = X L⁻ᵀ with L L ᵀ = Xᵀ diag(w) X: columns orthonormal in the weighted product.
void orthonormalize(Eigen::MatrixXd& X, const Eigen::VectorXd& w) {
  const Eigen::Index n = X.rows(), k = X.cols();
  if (k == 0) return;
  const Eigen::MatrixXd wx = w.asDiagonal() * X;
  Eigen::MatrixXd g(k, k);
  blas::gram(n, k, k, X.data(), wx.data(), g.data());
  Eigen::LLT<Eigen::MatrixXd> llt(g);
  if (llt.info() != Eigen::Success) return;  // far from orthonormal: left as Lanczos made them
  const Eigen::MatrixXd l = llt.matrixL();
  blas::solve_right_lower_transposed(n, k, l.data(), X.data());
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
  // Against the locked directions only (every step: they are the operator's largest, so
  // rounding toward them grows fastest).
  void orthogonalize_locked(Eigen::Ref<Eigen::VectorXd> x) const {
    if (locked_.cols() == 0) return;
    const Eigen::VectorXd g = x.cwiseProduct(w_);
    subtract(locked_, locked_.cols(), project(locked_, locked_.cols(), g), x);
  }

 private:
  const Eigen::VectorXd& w_;
  const Eigen::MatrixXd& locked_;
  Eigen::MatrixXd V_;
};

}  // namespace

// Long because the thick-restart iteration keeps its state (basis, tridiagonal, Ritz pairs,
// the partial reorthogonalization's estimates) in one loop every phase reads; the block
// Krylov–Schur solver (block_krylov.cpp) takes over from 10,000 points.
LanczosResult thick_restart_lanczos(const Operator& op, const Eigen::VectorXd& weight, const Eigen::MatrixXd& locked,
                                    const LanczosOptions& opt) {
  const SerialEigen serial_eigen;
  const Eigen::Index n = weight.size();
  const Eigen::Index free_dims = n - locked.cols();
  const Eigen::Index nev = std::min<Eigen::Index>(opt.nev, free_dims);
  const Eigen::Index m = std::min<Eigen::Index>(
      free_dims, opt.ncv > 0 ? std::max<Eigen::Index>(opt.ncv, nev + 1) : std::max<Eigen::Index>(2 * nev + 1, nev + 32));
  LanczosResult r;
  if (nev <= 0) return r;
  r.basis = int(m);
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
  Eigen::MatrixXd omega = Eigen::MatrixXd::Zero(m + 1, m + 1);
  const double root_n = std::sqrt(double(n));
  // Vector i was just orthogonalized against all before it: its estimates drop to rounding.
  const auto orthogonal_to_all = [&](Eigen::Index i) {
    omega.row(i).head(i).setConstant(kEps * root_n);
    omega.col(i).head(i).setConstant(kEps * root_n);
  };
  for (;;) {
    // ω(i, k): estimates of ⟨v_i, v_k⟩ (Simon's recurrence), for the vectors of this cycle.
    // The kept Ritz vectors and the first two new ones are orthogonalized in full.
    for (Eigen::Index i = 0; i <= kept; ++i) {
      omega.row(i).head(kept + 1).setConstant(kEps * root_n);
      omega(i, i) = 1;
    }
    bool force_next = false;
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
      bool full = !opt.partial || j <= kept + 1 || j == m - 1 || force_next;
      force_next = false;
      double b = 0;
      if (!full) {
        basis.orthogonalize_locked(w);
        const double again = w.cwiseProduct(weight).dot(V.col(j));  // local: v_j once more
        w -= again * V.col(j);
        alpha += again;
        b = weighted_norm(w, weight);
        // β_j ω(j+1, k) = Σ_i T(i, k) ω(j, i) − α_j ω(j, k) − β_{j−1} ω(j−1, k), plus rounding.
        double worst = 0;
        for (Eigen::Index k = 0; k < j; ++k) {
          double t = T(k, k) * omega(j, k);
          if (k < kept) {
            t += T(kept, k) * omega(j, kept);
          } else {
            if (k > kept) t += T(k - 1, k) * omega(j, k - 1);
            else
              for (Eigen::Index i = 0; i < kept; ++i) t += T(i, kept) * omega(j, i);
            t += T(k + 1, k) * omega(j, k + 1);
          }
          t -= alpha * omega(j, k) + beta[j - 1] * omega(j - 1, k);
          t += std::copysign(kEps * scale * 3, t);
          const double o = b > 0 ? t / b : 1;
          omega(j + 1, k) = omega(k, j + 1) = o;
          worst = std::max(worst, std::abs(o));
        }
        if (worst > kSemiOrthogonal) {
          full = true;
          force_next = true;  // the next vector too: its recurrence carries this one's loss
        }
      }
      if (full) {
        alpha += basis.orthogonalize(w, j + 1)[j];
        b = weighted_norm(w, weight);
        orthogonal_to_all(j + 1);
        ++r.full_passes;
      } else {
        omega(j + 1, j) = omega(j, j + 1) = kEps * root_n;
      }
      omega(j + 1, j + 1) = 1;
      T(j, j) = alpha;
      scale = std::max(scale, std::abs(alpha));
      if (b <= 1e-13 * scale) {
        // An invariant subspace: the recurrence decouples and goes on from a fresh direction.
        beta[j] = 0;
        V.col(j + 1) = fresh_vector(j + 1);
        orthogonal_to_all(j + 1);
        force_next = true;
      } else {
        beta[j] = b;
        V.col(j + 1) = w / b;
      }
      if (j + 1 < m) T(j, j + 1) = T(j + 1, j) = beta[j];
      if (opt.on_first_basis && r.restarts == 0) opt.on_first_basis(int(j + 1), int(m));
    }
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
    if (!theta.allFinite() || !Y.allFinite())
      fail(Exit::internal, "", "the Lanczos matrix became non-finite after " + std::to_string(r.steps) +
                                   " steps (" + std::to_string(r.full_passes) + " fully orthogonalized); please report it");
    scale = std::max(scale, std::abs(theta[m - 1]));
    // Ritz residual of pair i: |β_m · y_{m,i}|; count leading converged pairs.
    int converged = 0;
    for (Eigen::Index i = 0; i < nev; ++i) {
      const Eigen::Index col = m - 1 - i;
      const double res = std::abs(beta[m - 1] * Y(m - 1, col));
      if (!(res <= opt.tolerance * std::max(std::abs(theta[col]), 1e-12 * scale))) break;  // NaN: not converged
      ++converged;
    }
    r.converged = converged;
    if (opt.on_cycle) opt.on_cycle(converged, int(nev));
    if (converged == nev || r.restarts >= opt.max_restarts || m == free_dims) {
      const Eigen::MatrixXd top = Y.rightCols(nev).rowwise().reverse();
      r.values = theta.tail(nev).reverse();
      rotate(V, m, top);
      r.vectors = V.leftCols(nev);
      // A semi-orthogonal basis gives Ritz vectors orthogonal to about √ε: one Cholesky QR
      // in the weighted product restores ε (the vectors move by that much).
      if (opt.partial) orthonormalize(r.vectors, weight);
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
