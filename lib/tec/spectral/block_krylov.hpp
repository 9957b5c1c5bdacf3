#pragma once
// Block Krylov–Schur (Stewart 2001, with blocks; for a self-adjoint operator it is thick-restart
// block Lanczos with full reorthogonalization) for the largest eigenpairs of an operator
// self-adjoint in ⟨x, y⟩ = xᵀ diag(w) y, here (C − σM)⁻¹M with w = M. The operator is applied
// to a block of vectors at once (CHOLMOD's solve with several right-hand sides runs its
// triangular solves as BLAS-3), and the basis is orthogonalized block against basis in dgemm
// (classical Gram–Schmidt twice), in row chunks whose sums do not depend on the thread count.
#include <cstdint>
#include <functional>

#include <Eigen/Core>

#include "tec/spectral/lanczos.hpp"

namespace tec::spectral {

// y = op(x) for x, y n × cols, column-major with leading dimension n.
using BlockOperator = std::function<void(const double* x, double* y, int cols)>;

struct BlockKrylovOptions {
  int nev = 10;               // eigenpairs wanted (largest)
  int block = 8;              // vectors per block
  int ncv = 0;                // basis size, rounded up to whole blocks; 0: max(2.5 nev, nev + 4 blocks)
  double tolerance = 1e-10;   // ‖op x − θ x‖ ≤ tolerance × θ for each wanted pair
  int max_restarts = 1000;
  std::uint64_t seed = 1;     // the start block
  // The random start block multiplied by the operator this many times first (block_krylov.cpp):
  // its roughest components otherwise stay in the basis and spoil the residuals in C.
  int start_smoothing = 2;
  bool graded = true;         // projected matrix by QR iteration (see LanczosOptions::graded)
  std::function<void(int converged, int wanted)> on_cycle;
  std::function<void(int built, int basis)> on_first_basis;  // after each block of the first cycle
};

// As thick_restart_lanczos: `locked` (N × p, weighted-orthonormal) are directions already
// found, the basis is kept orthogonal to them. LanczosResult::steps counts operator columns.
LanczosResult block_krylov_schur(const BlockOperator& op, const Eigen::VectorXd& weight, const Eigen::MatrixXd& locked,
                                 const BlockKrylovOptions& opt);

}  // namespace tec::spectral
