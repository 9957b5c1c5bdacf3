#pragma once
// The /eigs group of a tec HDF5 file: values (k,) ascending, vectors (N, k) M-orthonormal.
#include "tec/io/h5.hpp"
#include "tec/spectral/eigs.hpp"

namespace tec::spectral {

void write_eigs(h5::File& f, const Eigenpairs& e, h5::Store store = h5::Store::f8);

struct StoredEigs {
  Eigen::VectorXd values;
  Eigen::MatrixXd vectors;  // N × k
};
// Reads /eigs; a missing group says which tool makes it.
StoredEigs read_eigs(const h5::File& f);

}  // namespace tec::spectral
