#include "tec/spectral/eigs_h5.hpp"

#include <algorithm>

#include "tec/core/error.hpp"
#include "tec/core/strings.hpp"

namespace tec::spectral {

void write_eigs(h5::File& f, const Eigenpairs& e, h5::Store store) {
  f.write_vector("/eigs/values", e.values);  // always f8: the exponent e^(−λτ) needs them exact
  const h5::RowMatrixXd v = e.vectors;        // (N, k) row-major, as numpy sees it
  f.write_matrix("/eigs/vectors", v, store);
  f.write_vector("/eigs/residuals", e.residuals);
  f.set_attr("/eigs", "method", e.method);
  f.set_attr("/eigs", "sigma", e.sigma);
  f.set_attr("/eigs", "zero_eigenvalues", std::int64_t(e.zero_count));
  f.set_attr("/eigs", "normalization", std::string("M-orthonormal; largest-magnitude entry of each vector positive"));
}

StoredEigs read_eigs(const h5::File& f) {
  const std::string hint = "make it with tec-eigs";
  StoredEigs s;
  s.values = f.read_vector("/eigs/values", hint);
  s.vectors = f.read_matrix("/eigs/vectors", hint);
  if (s.vectors.cols() != s.values.size()) fail(Exit::data, f.name(), "/eigs/vectors and /eigs/values disagree in k");
  // A Laplacian's eigenvalues are finite and ≥ 0 (to rounding): anything else would turn the
  // diffusion e^(−λτ) into NaN or 10²⁸.
  if (!s.values.allFinite()) fail(Exit::data, f.name(), "/eigs/values holds NaN or Inf");
  const double largest = s.values.size() ? s.values.cwiseAbs().maxCoeff() : 0.0;
  for (Eigen::Index i = 0; i < s.values.size(); ++i)
    if (s.values[i] < -1e-8 * std::max(largest, 1.0))
      fail(Exit::data, f.name(), "/eigs/values[" + std::to_string(i) + "] = " + format_double(s.values[i]) +
                                     " is negative: not the spectrum of a Laplacian (positive semi-definite)");
  if (!s.vectors.allFinite()) fail(Exit::data, f.name(), "/eigs/vectors holds NaN or Inf");
  return s;
}

}  // namespace tec::spectral
