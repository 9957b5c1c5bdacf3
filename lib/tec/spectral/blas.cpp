#include "tec/spectral/blas.hpp"

extern "C" {
void dgemv_(const char* trans, const int* m, const int* n, const double* alpha, const double* a, const int* lda,
            const double* x, const int* incx, const double* beta, double* y, const int* incy);
void dgemm_(const char* ta, const char* tb, const int* m, const int* n, const int* k, const double* alpha,
            const double* a, const int* lda, const double* b, const int* ldb, const double* beta, double* c,
            const int* ldc);
void dtrsm_(const char* side, const char* uplo, const char* ta, const char* diag, const int* m, const int* n,
            const double* alpha, const double* a, const int* lda, double* b, const int* ldb);
void dsyevd_(const char* jobz, const char* uplo, const int* n, double* a, const int* lda, double* w, double* work,
             const int* lwork, int* iwork, const int* liwork, int* info);
}

#include <algorithm>
#include <vector>


namespace tec::spectral::blas {

void gemv(bool transpose, long rows, long cols, double alpha, const double* a, long lda, const double* x, double beta,
          double* y) {
  const int m = int(rows), n = int(cols), ld = int(lda), one = 1;
  dgemv_(transpose ? "T" : "N", &m, &n, &alpha, a, &ld, x, &one, &beta, y, &one);
}

void gemm(long m, long n, long k, double alpha, const double* a, long lda, const double* b, long ldb, double beta,
          double* c, long ldc) {
  const int mm = int(m), nn = int(n), kk = int(k), la = int(lda), lb = int(ldb), lc = int(ldc);
  dgemm_("N", "N", &mm, &nn, &kk, &alpha, a, &la, b, &lb, &beta, c, &lc);
}

void gemm_tn(long m, long n, long k, double alpha, const double* a, long lda, const double* b, long ldb, double beta,
             double* c, long ldc) {
  const int mm = int(m), nn = int(n), kk = int(k), la = int(lda), lb = int(ldb), lc = int(ldc);
  dgemm_("T", "N", &mm, &nn, &kk, &alpha, a, &la, b, &lb, &beta, c, &lc);
}

void gram(long rows, long m, long n, const double* a, const double* b, double* g) {
  const int r = int(rows), mm = int(m), nn = int(n);
  const double one = 1, zero = 0;
  dgemm_("T", "N", &mm, &nn, &r, &one, a, &r, b, &r, &zero, g, &mm);
}

void solve_right_lower_transposed(long rows, long n, const double* l, double* b) {
  const int r = int(rows), nn = int(n);
  const double one = 1;
  dtrsm_("R", "L", "T", "N", &r, &nn, &one, l, &nn, b, &r);
}

bool symmetric_eigen(long n, double* a, double* values) {
  const int nn = int(n);
  int info = 0, lwork = -1, liwork = -1, iquery = 0;
  double query = 0;
  dsyevd_("V", "L", &nn, a, &nn, values, &query, &lwork, &iquery, &liwork, &info);
  if (info != 0) return false;
  lwork = int(query);
  liwork = iquery;
  std::vector<double> work(std::size_t(std::max(1, lwork)));
  std::vector<int> iwork(std::size_t(std::max(1, liwork)));
  dsyevd_("V", "L", &nn, a, &nn, values, work.data(), &lwork, iwork.data(), &liwork, &info);
  return info == 0;
}

}  // namespace tec::spectral::blas
