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
// Refuses (Exit::data, naming file) an operator that is not a Laplacian's: NaN/Inf, M not
// positive, C not symmetric to 1e-10 of its largest entry.
void check_operator(const Eigen::SparseMatrix<double>& C, const Eigen::VectorXd& M, const std::string& file);
// Reads /laplacian/C and /laplacian/M (checked as above); a missing group says which tool makes it.
Stored read_laplacian(const h5::File& f);

}  // namespace tec::laplace
