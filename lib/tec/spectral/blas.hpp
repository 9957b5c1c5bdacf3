#pragma once
// The few BLAS and LAPACK routines the Lanczos basis work needs, by their Fortran names: tec links
// OpenBLAS (Debian's libopenblas0-serial), whose kernels are chosen for the CPU at run time;
// Eigen's own kernels are compiled for the baseline x86-64 and run at about half the speed.
namespace tec::spectral::blas {

// y = alpha op(A) x + beta y, A column-major rows × cols with leading dimension lda.
void gemv(bool transpose, long rows, long cols, double alpha, const double* a, long lda, const double* x, double beta,
          double* y);
// C = alpha A B + beta C (no transposes), A m × k, B k × n, C m × n, all column-major.
void gemm(long m, long n, long k, double alpha, const double* a, long lda, const double* b, long ldb, double beta,
          double* c, long ldc);

// C = alpha Aᵀ B + beta C, A k × m (leading dimension lda), B k × n, C m × n.
void gemm_tn(long m, long n, long k, double alpha, const double* a, long lda, const double* b, long ldb, double beta,
             double* c, long ldc);
// G = Aᵀ B, A rows × m, B rows × n (column-major, leading dimension rows).
void gram(long rows, long m, long n, const double* a, const double* b, double* g);
// B = B L⁻ᵀ for B rows × n and L lower triangular n × n: B's columns orthonormalized when L is
// the Cholesky factor of their Gram matrix.
void solve_right_lower_transposed(long rows, long n, const double* l, double* b);
// All eigenpairs of the symmetric n × n matrix a (column-major, overwritten by the
// eigenvectors), eigenvalues ascending: LAPACK's divide and conquer (dsyevd); false if it did
// not converge. Accurate relative to the largest eigenvalue only.
bool symmetric_eigen(long n, double* a, double* values);

}  // namespace tec::spectral::blas
