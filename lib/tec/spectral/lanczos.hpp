#pragma once
// Thick-restart Lanczos (Wu & Simon 2000) for the largest eigenpairs of an operator that is
// self-adjoint in the weighted inner product ⟨x, y⟩ = xᵀ diag(w) y — here (C − σM)⁻¹M with
// w = M. Full reorthogonalization by classical Gram–Schmidt twice, in row chunks so that
// both cores share the basis work and the sums do not depend on the thread count.
#include <functional>

#include <Eigen/Core>

namespace tec::spectral {

struct LanczosOptions {
  int nev = 10;           // eigenpairs wanted (largest)
  int ncv = 0;            // basis size; 0: max(2 nev + 1, nev + 32), at most N
  double tolerance = 1e-10;  // ‖op x − θ x‖ ≤ tolerance × θ for each wanted pair
  int max_restarts = 1000;
  std::uint64_t seed = 1;  // the start vector
  // The operator's eigenvalues span many decades (a zero mode not locked): the projected
  // matrix is solved by QR iteration, whose small eigenpairs stay accurate, rather than by the
  // faster divide and conquer.
  bool graded = true;
  // Partial reorthogonalization (Simon 1984): the loss of orthogonality of each new vector is
  // estimated by the ω recurrence and the full Gram–Schmidt pass runs only when it nears
  // √ε, and at the first steps of a cycle and its last; false: every step.
  bool partial = true;
  std::function<void(int converged, int wanted)> on_cycle;  // after each restart cycle
  // After each vector of the first cycle's basis: the first cycle builds all of it, most of
  // the work of a solve, before any pair can converge.
  std::function<void(int built, int basis)> on_first_basis;
};

struct LanczosResult {
  Eigen::VectorXd values;   // descending
  Eigen::MatrixXd vectors;  // N × nev, orthonormal in the weighted product
  int converged = 0;        // leading pairs that met the tolerance
  int restarts = 0, steps = 0;
  int full_passes = 0;  // steps orthogonalized against the whole basis
  int basis = 0;        // vectors in the basis (ncv in effect)
};

using Operator = std::function<void(const double* x, double* y)>;

// `locked` (N × p, orthonormal in the weighted product, may be empty): directions already
// found; the basis is kept orthogonal to them, so the result is the largest pairs of the
// operator restricted to their complement.
LanczosResult thick_restart_lanczos(const Operator& op, const Eigen::VectorXd& weight, const Eigen::MatrixXd& locked,
                                    const LanczosOptions& opt);

}  // namespace tec::spectral
