#pragma once
// The /laplacian group of a tec HDF5 file (see tec-formats(5)).
#include <string>

#include "tec/io/h5.hpp"
#include "tec/laplace/laplace.hpp"

namespace tec::laplace {

struct Stored {
  Eigen::SparseMatrix<double> C;
  Eigen::VectorXd M;
  double h = 0;            // mean distance to the 3 nearest neighbours
  std::string method;      // robust_point_cloud | tufted_mesh | cotan_mesh
};

struct Description {
  std::string method;
  Options options;
  double h = 0;
};

void write_laplacian(h5::File& f, const Result& r, const Description& d);
// Reads /laplacian/C and /laplacian/M; a missing group says which tool makes it.
Stored read_laplacian(const h5::File& f);

}  // namespace tec::laplace
