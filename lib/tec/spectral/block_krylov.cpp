#include "tec/spectral/block_krylov.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "tec/core/error.hpp"
#include "tec/core/random.hpp"
#include "tec/spectral/blas.hpp"
#include "tec/spectral/serial_eigen.hpp"

namespace tec::spectral {
namespace {

// Every basis product is OpenBLAS on the calling thread: Debian's serial OpenBLAS is not safe
// from two threads at once (two concurrent dgemm calls gave wrong sums in 4 to 9 of 100 tries
// here), and splitting the rows between it and Eigen's kernels on a helper gained 1.2× at 8
// columns, where the passes are bound by memory bandwidth, and cost 1.5× on one thread. So the
// result does not depend on --threads, and the second core is idle in this solver.

// h = A(:, from:from+ca)ᵀ G, G n × cb.
Eigen::MatrixXd project_onto(const Eigen::MatrixXd& A, Eigen::Index from, Eigen::Index ca, const Eigen::MatrixXd& G) {
  Eigen::MatrixXd h(ca, G.cols());
  if (ca == 0 || G.cols() == 0) return h;
  blas::gemm_tn(ca, G.cols(), A.rows(), 1.0, A.col(from).data(), A.rows(), G.data(), G.rows(), 0.0, h.data(), ca);
  return h;
}

// X −= A(:, from:from+ca) h.
void subtract_along(const Eigen::MatrixXd& A, Eigen::Index from, Eigen::Index ca, const Eigen::MatrixXd& h, Eigen::MatrixXd& X) {
  if (ca == 0 || X.cols() == 0) return;
  blas::gemm(X.rows(), X.cols(), ca, -1.0, A.col(from).data(), A.rows(), h.data(), h.rows(), 1.0, X.data(), X.rows());
}

// B(:, 0:out) = B(:, 0:in) Y, in place by row chunks (a copy of the whole basis would double
// its memory at a million points).
void rotate_basis(Eigen::MatrixXd& B, Eigen::Index in, const Eigen::MatrixXd& Y) {
  constexpr Eigen::Index kChunk = 2048;
  const Eigen::Index n = B.rows(), out = Y.cols();
  Eigen::MatrixXd rows(std::min(kChunk, n), out);
  for (Eigen::Index r0 = 0; r0 < n; r0 += kChunk) {
    const Eigen::Index len = std::min(kChunk, n - r0);
    blas::gemm(len, out, in, 1.0, B.data() + r0, n, Y.data(), Y.rows(), 0.0, rows.data(), rows.rows());
    B.block(r0, 0, len, out) = rows.topRows(len);
  }
}

class BlockBasis {
 public:
  BlockBasis(const Eigen::VectorXd& w, const Eigen::MatrixXd& locked, Eigen::Index cols, std::uint64_t seed)
      : w_(w), locked_(locked), V_(w.size(), cols), rng_(seed) {}
  Eigen::MatrixXd& V() { return V_; }

  // X (n × b) orthogonalized against the locked directions and V(:, 0:cols), in dgemm: first
  // against V(:, local:cols) (the blocks the recurrence couples X to: in exact arithmetic the
  // rest is zero), then against the whole basis once for what rounding let in, and once more
  // only where that pass still removed most of a column (Kahan's "twice is enough"); then
  // orthonormalized within itself column by column (twice); a column that vanishes (an
  // invariant subspace, or a block not of full rank) is replaced by a random direction
  // orthogonal to everything. Returns the coefficients: h (cols × b) on the basis and R (b × b,
  // upper triangular) on X's new columns, so that X_in = V h + X_out R.
  void orthonormalize(Eigen::MatrixXd& X, Eigen::Index cols, Eigen::Index local, Eigen::MatrixXd& h, Eigen::MatrixXd& R) {
    const Eigen::Index b = X.cols();
    h = Eigen::MatrixXd::Zero(cols, b);
    const auto pass = [&](Eigen::Index from) {
      const Eigen::MatrixXd G = w_.asDiagonal() * X;
      if (locked_.cols() > 0) subtract_along(locked_, 0, locked_.cols(), project_onto(locked_, 0, locked_.cols(), G), X);
      if (cols == from) return;
      const Eigen::MatrixXd hp = project_onto(V_, from, cols - from, G);
      subtract_along(V_, from, cols - from, hp, X);
      h.bottomRows(cols - from) += hp;
    };
    const auto norms = [&] { return (X.cwiseProduct(w_.asDiagonal() * X)).colwise().sum().cwiseSqrt().eval(); };
    const Eigen::RowVectorXd given = norms();
    if (local > 0) pass(local);
    Eigen::RowVectorXd before = norms();
    for (int full = 0; full < 2; ++full) {
      pass(0);
      const Eigen::RowVectorXd after = norms();
      if ((after.array() > 0.7 * before.array()).all()) break;
      before = after;
    }
    R = Eigen::MatrixXd::Zero(b, b);
    for (Eigen::Index c = 0; c < b; ++c) {
      auto x = X.col(c);
      for (int twice = 0; twice < 2; ++twice) {
        const Eigen::VectorXd g = x.cwiseProduct(w_);
        const Eigen::VectorXd coeff = X.leftCols(c).transpose() * g;
        x -= X.leftCols(c) * coeff;
        R.col(c).head(c) += coeff;
      }
      // Vanished: left with rounding of what came in (relative to the column itself: the
      // residual of a converged pair is small against the largest Ritz value by design, and
      // dropping it would leave an error the residual estimate does not see).
      const double norm = std::sqrt(x.cwiseProduct(w_).dot(x));
      if (norm > 1e-13 * given[c] && norm > 1e-300) {
        R(c, c) = norm;
        x /= norm;
      } else {
        x = fresh(X, cols, c);  // R(c, c) = 0: nothing of the input lies along it
      }
    }
  }

 private:
  // A random unit direction orthogonal to the locked ones, V(:, 0:cols) and X(:, 0:c).
  Eigen::VectorXd fresh(const Eigen::MatrixXd& X, Eigen::Index cols, Eigen::Index c) {
    const Eigen::Index n = w_.size();
    Eigen::MatrixXd x(n, 1);
    for (Eigen::Index i = 0; i < n; ++i) x(i, 0) = rng_.uniform(-1, 1);
    for (int pass = 0; pass < 2; ++pass) {
      const Eigen::MatrixXd g = w_.asDiagonal() * x;
      if (locked_.cols() > 0) subtract_along(locked_, 0, locked_.cols(), project_onto(locked_, 0, locked_.cols(), g), x);
      subtract_along(V_, 0, cols, project_onto(V_, 0, cols, g), x);
      const Eigen::VectorXd coeff = X.leftCols(c).transpose() * g.col(0);
      x.col(0) -= X.leftCols(c) * coeff;
    }
    return x.col(0) / std::sqrt(x.col(0).cwiseProduct(w_).dot(x.col(0)));
  }

  const Eigen::VectorXd& w_;
  const Eigen::MatrixXd& locked_;
  Eigen::MatrixXd V_;
  Rng rng_;
};

}  // namespace

// Long because the restarted iteration keeps its state (basis, projected matrix, Ritz pairs,
// the residual block) in one loop every phase reads, as thick_restart_lanczos does.
LanczosResult block_krylov_schur(const BlockOperator& op, const Eigen::VectorXd& weight, const Eigen::MatrixXd& locked,
                                 const BlockKrylovOptions& opt) {
  const SerialEigen serial_eigen;
  const Eigen::Index n = weight.size();
  const Eigen::Index free_dims = n - locked.cols();
  const Eigen::Index nev = std::min<Eigen::Index>(opt.nev, free_dims);
  LanczosResult r;
  if (nev <= 0) return r;
  // The basis holds m vectors and one more block (the residual's); m is whole blocks, at
  // least nev + 2 blocks so that a restart keeps every wanted pair and adds a block.
  Eigen::Index b = std::max(1, opt.block);
  while (b > 1 && nev + 3 * b > free_dims) b /= 2;
  if (nev + 3 * b > free_dims)
    fail(Exit::internal, "", "block Krylov-Schur needs a space of at least nev + 3 dimensions (use the dense solver)");
  // 2.5 nev: with 2 nev (single-vector Lanczos's basis) a block basis needed 2 to 4 restarts at
  // 6k to 100k points, each rotating the whole basis (1.4 s at 100k); 2.5 nev needs one.
  const Eigen::Index wanted_m = opt.ncv > 0 ? opt.ncv : std::max<Eigen::Index>(5 * nev / 2, nev + 4 * b);
  Eigen::Index m = std::max<Eigen::Index>((wanted_m + b - 1) / b, (nev + 2 * b + b - 1) / b) * b;
  m = std::min<Eigen::Index>(m, (free_dims / b - 1) * b);
  r.basis = int(m);
  BlockBasis basis(weight, locked, m + b, opt.seed);
  Eigen::MatrixXd& V = basis.V();
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(m + b, m);
  double scale = 0;  // the largest Ritz value seen: tiny values are relative to it
  {
    Rng start(opt.seed);
    Eigen::MatrixXd X(n, b);
    for (Eigen::Index j = 0; j < b; ++j)
      for (Eigen::Index i = 0; i < n; ++i) X(i, j) = start.uniform(-1, 1);
    Eigen::MatrixXd h, R;
    // The start block in the range of the operator, twice (ARPACK's dgetv0 applies OP once):
    // a random block is as rough as a vector can be, its components along the pencil's
    // largest eigenvalues (up to 1e11 where the mass is small) stay in the unwanted Ritz
    // vectors, and rounding in the projected matrix's eigenvectors mixes them into the wanted
    // ones, where C amplifies them. 16 solves; the largest residual fell 2-8x on six clouds,
    // below Lanczos's on four of them (docs/benchmarks.md, "Residuals").
    for (int smooth = 0; smooth < opt.start_smoothing; ++smooth) {
      basis.orthonormalize(X, 0, 0, h, R);
      Eigen::MatrixXd Y(n, b);
      op(X.data(), Y.data(), int(b));
      r.steps += int(b);
      X = std::move(Y);
    }
    basis.orthonormalize(X, 0, 0, h, R);
    V.leftCols(b) = X;
  }
  Eigen::Index kept = 0;
  Eigen::MatrixXd W(n, b), h, R;
  for (;;) {
    for (Eigen::Index j = kept; j < m; j += b) {
      op(V.col(j).data(), W.data(), int(b));
      r.steps += int(b);
      r.full_passes += int(b);  // every column against the whole basis
      basis.orthonormalize(W, j + b, j == kept ? 0 : j - b, h, R);
      H.block(0, j, j + b, b) = h;
      H.block(j + b, j, b, b) = R;
      V.middleCols(j + b, b) = W;
      for (Eigen::Index c = 0; c < b; ++c) scale = std::max(scale, std::abs(h(j + c, c)));
      if (opt.on_first_basis && r.restarts == 0) opt.on_first_basis(int(j + b), int(m));
    }
    // Rayleigh–Ritz on the projected matrix (symmetric up to rounding).
    const Eigen::MatrixXd S = 0.5 * (H.topRows(m) + H.topRows(m).transpose());
    Eigen::VectorXd theta(m);  // ascending
    Eigen::MatrixXd Y;
    if (opt.graded) {
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(S);
      theta = es.eigenvalues();
      Y = es.eigenvectors();
    } else {
      Y = S;
      if (!blas::symmetric_eigen(m, Y.data(), theta.data()))
        fail(Exit::internal, "", "the eigensolver of the projected matrix did not converge");
    }
    if (!theta.allFinite() || !Y.allFinite())
      fail(Exit::internal, "", "the projected matrix became non-finite after " + std::to_string(r.steps) + " solves; please report it");
    scale = std::max(scale, std::abs(theta[m - 1]));
    // op V = V S + V_next E with E = R_last on the last block's columns: pair i's residual is
    // ‖R_last y_i(last block)‖.
    const Eigen::MatrixXd E = H.block(m, m - b, b, b);
    const Eigen::MatrixXd residual_rows = E * Y.bottomRows(b);  // b × m
    int converged = 0;
    for (Eigen::Index i = 0; i < nev; ++i) {
      const Eigen::Index col = m - 1 - i;
      const double res = residual_rows.col(col).norm();
      if (!(res <= opt.tolerance * std::max(std::abs(theta[col]), 1e-12 * scale))) break;
      ++converged;
    }
    r.converged = converged;
    if (opt.on_cycle) opt.on_cycle(converged, int(nev));
    if (converged == nev || r.restarts >= opt.max_restarts) {
      const Eigen::MatrixXd top = Y.rightCols(nev).rowwise().reverse();
      r.values = theta.tail(nev).reverse();
      rotate_basis(V, m, top);
      r.vectors = V.leftCols(nev);
      return r;
    }
    ++r.restarts;
    // Keep the wanted pairs and about half of the others, in whole blocks.
    const Eigen::Index keep0 = nev + (m - nev) / 2;
    const Eigen::Index keep = m - std::max<Eigen::Index>(1, (m - keep0) / b) * b;
    const Eigen::MatrixXd top = Y.rightCols(keep).rowwise().reverse();
    const Eigen::MatrixXd coupling = E * top.bottomRows(b);  // b × keep
    const Eigen::MatrixXd next = V.middleCols(m, b);
    rotate_basis(V, m, top);
    V.middleCols(keep, b) = next;
    H.setZero();
    for (Eigen::Index i = 0; i < keep; ++i) H(i, i) = theta[m - 1 - i];
    H.block(keep, 0, b, keep) = coupling;
    kept = keep;
  }
}

}  // namespace tec::spectral
