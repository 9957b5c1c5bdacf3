#include "tec/spectral/cholmod.hpp"

#include <cholmod.h>

#include <cstring>
#include <vector>

#include "tec/core/error.hpp"

namespace tec::spectral {
namespace {

// A's upper triangle as a CHOLMOD matrix marked symmetric (stype 1).
cholmod_sparse* upper_triangle(const Eigen::SparseMatrix<double>& A, cholmod_common& c) {
  Eigen::SparseMatrix<double> upper = A.triangularView<Eigen::Upper>();
  upper.makeCompressed();
  const auto n = std::size_t(A.rows()), nnz = std::size_t(upper.nonZeros());
  cholmod_sparse* s = cholmod_l_allocate_sparse(n, n, nnz, 1, 1, 1, CHOLMOD_REAL, &c);
  if (!s) fail(Exit::internal, "", "CHOLMOD could not allocate the matrix (out of memory?)");
  auto* p = static_cast<SuiteSparse_long*>(s->p);
  auto* i = static_cast<SuiteSparse_long*>(s->i);
  auto* x = static_cast<double*>(s->x);
  for (std::size_t k = 0; k <= n; ++k) p[k] = upper.outerIndexPtr()[k];
  for (std::size_t k = 0; k < nnz; ++k) {
    i[k] = upper.innerIndexPtr()[k];
    x[k] = upper.valuePtr()[k];
  }
  return s;
}

}  // namespace

struct CholmodFactor::Impl {
  cholmod_common c{};
  cholmod_factor* L = nullptr;
  // Workspace reused by every solve (cholmod_l_solve2), so solving allocates nothing.
  mutable cholmod_dense* x = nullptr;
  mutable cholmod_dense* y = nullptr;
  mutable cholmod_dense* e = nullptr;
  mutable cholmod_dense* bb = nullptr;  // the right-hand sides, one column or a block
  Impl() {
    cholmod_l_start(&c);
    c.print = 0;
    c.error_handler = nullptr;
  }
  ~Impl() {
    for (cholmod_dense** d : {&x, &y, &e, &bb})
      if (*d) cholmod_l_free_dense(d, &c);
    if (L) cholmod_l_free_factor(&L, &c);
    cholmod_l_finish(&c);
  }
};

CholmodFactor::CholmodFactor(const Eigen::SparseMatrix<double>& A) : impl_(std::make_unique<Impl>()), n_(A.rows()) {
  if (A.rows() != A.cols()) fail(Exit::internal, "", "Cholesky of a non-square matrix");
  cholmod_common& c = impl_->c;
  cholmod_sparse* s = upper_triangle(A, c);
  impl_->L = cholmod_l_analyze(s, &c);
  const bool ok = impl_->L && cholmod_l_factorize(s, impl_->L, &c);
  const int status = c.status;
  cholmod_l_free_sparse(&s, &c);
  if (!ok || status == CHOLMOD_NOT_POSDEF)
    fail(Exit::data, "", "the shifted matrix C − σM is not positive definite (is C positive semidefinite?)");
  if (status < 0) fail(Exit::internal, "", "CHOLMOD factorization failed (status " + std::to_string(status) + ")");
}

CholmodFactor::~CholmodFactor() = default;

void CholmodFactor::solve(const double* b, double* x) const { solve_block(b, x, 1); }

void CholmodFactor::solve_block(const double* b, double* x, int cols) const {
  Impl& m = *impl_;
  const auto n = std::size_t(n_);
  if (!m.bb || m.bb->ncol != std::size_t(cols)) {
    if (m.bb) cholmod_l_free_dense(&m.bb, &m.c);
    m.bb = cholmod_l_allocate_dense(n, std::size_t(cols), n, CHOLMOD_REAL, &m.c);
    if (!m.bb) fail(Exit::internal, "", "CHOLMOD could not allocate the right-hand sides (out of memory?)");
  }
  std::memcpy(m.bb->x, b, sizeof(double) * n * std::size_t(cols));
  if (!cholmod_l_solve2(CHOLMOD_A, m.L, m.bb, nullptr, &m.x, nullptr, &m.y, &m.e, &m.c))
    fail(Exit::internal, "", "CHOLMOD solve failed");
  std::memcpy(x, m.x->x, sizeof(double) * n * std::size_t(cols));
}

Eigen::Index count_negative_eigenvalues(const Eigen::SparseMatrix<double>& A, const std::vector<std::int64_t>& ordering) {
  cholmod_common c{};
  cholmod_l_start(&c);
  c.print = 0;
  c.error_handler = nullptr;
  c.supernodal = CHOLMOD_SIMPLICIAL;  // LDLᵀ with D explicit
  c.final_ll = 0;
  const auto n = std::size_t(A.rows());
  cholmod_sparse* s = upper_triangle(A, c);
  cholmod_factor* L = nullptr;
  if (ordering.size() == n) {
    // No second search for an ordering (CHOLMOD tries AMD, then METIS where AMD fills much):
    // it was 6.4 s of this check's 22.7 s at a million points (4 % at 100k), and C − μM has the
    // pattern of the C − σM factorized before.
    static_assert(sizeof(SuiteSparse_long) == sizeof(std::int64_t), "CHOLMOD's long is 64 bits");
    c.nmethods = 1;
    c.method[0].ordering = CHOLMOD_GIVEN;
    std::vector<SuiteSparse_long> perm(ordering.begin(), ordering.end());
    L = cholmod_l_analyze_p(s, perm.data(), nullptr, 0, &c);
  } else {
    L = cholmod_l_analyze(s, &c);
  }
  const bool ok = L && cholmod_l_factorize(s, L, &c) && !L->is_super && !L->is_ll;
  Eigen::Index negative = -1;
  if (ok) {
    // Simplicial LDLᵀ keeps D on the diagonal of the unit lower factor: column j starts with it.
    negative = 0;
    const auto* lp = static_cast<const SuiteSparse_long*>(L->p);
    const auto* lx = static_cast<const double*>(L->x);
    for (std::size_t j = 0; j < n; ++j) negative += lx[lp[j]] < 0;
  }
  cholmod_l_free_factor(&L, &c);
  cholmod_l_free_sparse(&s, &c);
  cholmod_l_finish(&c);
  if (negative < 0) fail(Exit::internal, "", "the inertia check could not factorize C − μM");
  return negative;
}

std::vector<std::int64_t> CholmodFactor::ordering() const {
  const cholmod_factor* L = impl_->L;
  const auto* perm = static_cast<const SuiteSparse_long*>(L->Perm);
  return std::vector<std::int64_t>(perm, perm + L->n);
}

double CholmodFactor::factor_nonzeros() const {
  const cholmod_factor* L = impl_->L;
  if (L->is_super) return double(static_cast<const SuiteSparse_long*>(L->px)[L->nsuper]);
  double nz = 0;
  for (std::size_t j = 0; j < L->n; ++j) nz += double(static_cast<const SuiteSparse_long*>(L->nz)[j]);
  return nz;
}

}  // namespace tec::spectral
