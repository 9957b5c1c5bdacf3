// Helper for test_h5_interop.py: writes a file with every kind of tec HDF5 object whose values
// follow known formulas, or reads a file written by h5py/scipy and prints what it found.
#include <iostream>
#include <nlohmann/json.hpp>

#include "tec/io/cloud_io.hpp"
#include "tec/io/h5.hpp"

int main(int argc, char** argv) {
  if (argc != 3) return 2;
  const std::string mode = argv[1], path = argv[2];
  if (mode == "write") {
    const int n = 30;
    std::vector<Eigen::Triplet<double>> t;
    for (int i = 0; i < n; ++i) {  // tridiagonal: C[i,i] = 2 + i, C[i,i±1] = −1 − 0.5·min(i, j)
      t.emplace_back(i, i, 2.0 + i);
      if (i + 1 < n) {
        t.emplace_back(i, i + 1, -1.0 - 0.5 * i);
        t.emplace_back(i + 1, i, -1.0 - 0.5 * i);
      }
    }
    Eigen::SparseMatrix<double> c(n, n);
    c.setFromTriplets(t.begin(), t.end());
    tec::h5::File f = tec::h5::File::create(path);
    tec::io::write_root_attrs(f, {"h5_interop write"}, R"({"n":30})");
    f.write_csc("/laplacian/C", c);
    f.set_attr("/laplacian/C", "sign", std::string("positive_semidefinite"));
    Eigen::VectorXd m(n);
    for (int i = 0; i < n; ++i) m[i] = 1.0 / (i + 1);
    f.write_vector("/laplacian/M", m);
    tec::h5::RowMatrixXd v(n, 4);
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < 4; ++k) v(i, k) = i * 10 + k;
    f.write_matrix("/eigs/vectors", v);
    tec::h5::Series s(f, "/cover/x", {2, 3});
    for (int step = 0; step < 7; ++step) {
      double row[6];
      for (int k = 0; k < 6; ++k) row[k] = step + 0.125 * k;
      s.append(row);
    }
    return 0;
  }
  if (mode == "read") {
    const tec::h5::File f = tec::h5::File::open(path);
    const Eigen::SparseMatrix<double> c = f.read_csc("/py/C");
    const Eigen::VectorXd v = f.read_vector("/py/v");
    nlohmann::json j;
    j["rows"] = c.rows();
    j["cols"] = c.cols();
    j["nnz"] = c.nonZeros();
    j["sum"] = c.sum();
    nlohmann::json entries = nlohmann::json::array();
    for (int k = 0; k < c.outerSize(); ++k)
      for (Eigen::SparseMatrix<double>::InnerIterator it(c, k); it; ++it) entries.push_back({it.row(), it.col(), it.value()});
    j["entries"] = entries;
    j["v"] = std::vector<double>(v.data(), v.data() + v.size());
    std::cout << j.dump() << "\n";
    return 0;
  }
  return 2;
}
