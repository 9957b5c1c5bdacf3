#include "tec/laplace/laplace_h5.hpp"

#include <algorithm>
#include <cmath>

#include "tec/core/error.hpp"
#include "tec/core/strings.hpp"

namespace tec::laplace {

void write_laplacian(h5::File& f, const Result& r, const Description& d) {
  f.write_csc("/laplacian/C", r.op.C);
  f.set_attr("/laplacian/C", "sign", std::string("positive_semidefinite"));
  f.write_vector("/laplacian/M", r.op.M);
  const auto n = std::uint64_t(r.op.M.size());
  std::vector<std::uint8_t> flags(r.op.unreferenced.size());
  if (!r.boundary.empty()) {
    f.write_u8("/laplacian/boundary", r.boundary.data(), n, 0);
  }
  for (std::size_t i = 0; i < flags.size(); ++i) flags[i] = r.op.unreferenced[i];
  f.write_u8("/laplacian/unreferenced", flags.data(), n, 0);
  f.set_attr("/laplacian", "method", d.method);
  // Only the settings the method used.
  if (d.method == "robust_point_cloud") {
    f.set_attr("/laplacian", "n_neighbors", std::int64_t(d.options.n_neighbors));
    f.set_attr("/laplacian", "compat",
               std::string(d.options.compat == Compat::robust_laplacian ? "robust_laplacian" : "none"));
  }
  if (d.method != "cotan_mesh") f.set_attr("/laplacian", "mollify_factor", d.options.mollify_factor);
  f.set_attr("/laplacian", "h", d.h);
  f.set_attr("/laplacian", "components", std::int64_t(r.op.components));
  f.set_attr("/laplacian", "boundary_points", std::int64_t(r.boundary_count));
  f.set_attr("/laplacian", "unreferenced_points", std::int64_t(r.op.unreferenced_count));
}

void check_operator(const Eigen::SparseMatrix<double>& C, const Eigen::VectorXd& M, const std::string& file) {
  if (!M.allFinite() || (M.size() && !(M.minCoeff() > 0)))
    fail(Exit::data, file, "/laplacian/M must be positive and finite (a lumped mass per point)");
  double largest = 0;
  for (Eigen::Index k = 0; k < C.nonZeros(); ++k) {
    const double v = C.valuePtr()[k];
    if (!std::isfinite(v)) fail(Exit::data, file, "/laplacian/C holds NaN or Inf");
    largest = std::max(largest, std::abs(v));
  }
  // C is a weak Laplacian: symmetric. An asymmetric one gives the eigensolver a problem it
  // does not solve (residuals of 10⁶), so it is refused here, with the worst entry.
  const Eigen::SparseMatrix<double> Ct = C.transpose();
  const Eigen::SparseMatrix<double> D = C - Ct;
  double worst = 0;
  Eigen::Index wi = 0, wj = 0;
  for (Eigen::Index j = 0; j < D.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(D, j); it; ++it)
      if (std::abs(it.value()) > worst) {
        worst = std::abs(it.value());
        wi = it.row();
        wj = it.col();
      }
  if (worst > 1e-10 * std::max(largest, 1e-300))
    fail(Exit::data, file, "/laplacian/C is not symmetric: C(" + std::to_string(wi) + "," + std::to_string(wj) + ") − C(" +
                               std::to_string(wj) + "," + std::to_string(wi) + ") = " + format_double(C.coeff(wi, wj) - C.coeff(wj, wi)));
}

Stored read_laplacian(const h5::File& f) {
  const std::string hint = "make it with tec-laplace";
  Stored s;
  s.C = f.read_csc("/laplacian/C", hint);
  s.M = f.read_vector("/laplacian/M", hint);
  if (s.C.rows() != s.M.size() || s.C.cols() != s.M.size())
    fail(Exit::data, f.name(), "/laplacian/C and /laplacian/M sizes differ");
  check_operator(s.C, s.M, f.name());
  s.h = f.attr_double("/laplacian", "h").value_or(0.0);
  s.method = f.attr_string("/laplacian", "method").value_or("");
  return s;
}

}  // namespace tec::laplace
