#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tec/io/atomic.hpp"
#include "tec/io/bytes.hpp"
#include "tec/io/h5.hpp"
#include "test_util.hpp"

using namespace tec;

namespace {

Eigen::SparseMatrix<double> path_laplacian(int n) {
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i + 1 < n; ++i) {
    const double w = 1.0 + 0.1 * i;
    t.emplace_back(i, i, w);
    t.emplace_back(i + 1, i + 1, w);
    t.emplace_back(i, i + 1, -w);
    t.emplace_back(i + 1, i, -w);
  }
  Eigen::SparseMatrix<double> m(n, n);
  m.setFromTriplets(t.begin(), t.end());
  return m;
}

void fill(h5::File& f) {
  h5::RowMatrixXd m(4, 3);
  m << 1, 2, 3, 4, 5, 6, 7, 8, 9, 0.1, 1e-300, -1e300;
  f.write_matrix("/points", m);
  f.write_vector("/laplacian/M", Eigen::Vector4d(0.5, 0.25, 0.125, 1.0 / 3));
  f.write_csc("/laplacian/C", path_laplacian(4));
  f.set_attr("/laplacian", "n_neighbors", std::int64_t(30));
  f.set_attr("/laplacian", "h", 0.01);
  f.set_attr("/", "history", std::string("line one\nline two\n"));
  f.set_attr("/", "shape", std::vector<std::int64_t>{4, 4});
  h5::Series s(f, "/cover/x", {2, 3});
  for (int t = 0; t < 5; ++t) {
    double row[6] = {double(t), 1, 2, 3, 4, double(-t)};
    s.append(row);
  }
}

}  // namespace

TEST(H5, RoundTripOfEveryKind) {
  TempDir d;
  {
    h5::File f = h5::File::create(d / "a.h5");
    fill(f);
  }
  const h5::File f = h5::File::open(d / "a.h5");
  const h5::RowMatrixXd m = f.read_matrix("/points");
  EXPECT_EQ(m(3, 1), 1e-300);
  EXPECT_EQ(m(3, 2), -1e300);
  EXPECT_EQ(f.read_vector("/laplacian/M")[3], 1.0 / 3);
  const Eigen::SparseMatrix<double> c = f.read_csc("/laplacian/C");
  EXPECT_EQ((Eigen::MatrixXd(c) - Eigen::MatrixXd(path_laplacian(4))).norm(), 0.0);
  EXPECT_EQ(f.attr("/laplacian", "n_neighbors").get<std::int64_t>(), 30);
  EXPECT_EQ(*f.attr_double("/laplacian", "h"), 0.01);
  EXPECT_EQ(*f.attr_string("/", "history"), "line one\nline two\n");
  EXPECT_EQ(*f.attr_string("/laplacian/C", "encoding-type"), "csc_matrix");
  EXPECT_EQ(f.attr("/laplacian/C", "shape"), nlohmann::json({4, 4}));
  const auto info = f.info("/cover/x");
  EXPECT_EQ(info.shape, (std::vector<std::uint64_t>{5, 2, 3}));
  std::vector<std::uint64_t> shape;
  const auto x = f.read_flat("/cover/x", shape);
  EXPECT_EQ(x[6 * 4 + 5], -4.0);
  EXPECT_EQ(f.children("/"), (std::vector<std::string>{"cover", "laplacian", "points"}));
  EXPECT_EQ(f.kind("/laplacian"), h5::Kind::group);
  EXPECT_EQ(f.kind("/laplacian/M"), h5::Kind::dataset);
  EXPECT_EQ(f.kind("/nothing/here"), h5::Kind::none);
}

TEST(H5, IdenticalContentGivesIdenticalBytesOnDiskAndInMemory) {
  TempDir d;
  {
    h5::File f = h5::File::create(d / "a.h5");
    fill(f);
  }
  std::string mem;
  {
    h5::File f = h5::File::in_memory();
    fill(f);
    mem = f.image();
  }
  {
    h5::File f = h5::File::create(d / "b.h5");
    fill(f);
  }
  const std::string a = io::read_all(d / "a.h5"), b = io::read_all(d / "b.h5");
  EXPECT_EQ(a, b);
  EXPECT_EQ(a, mem);
}

TEST(H5, ImageRoundTripThroughMemory) {
  std::string bytes;
  {
    h5::File f = h5::File::in_memory();
    fill(f);
    bytes = f.image();
  }
  h5::File g = h5::File::from_image(bytes, "<stdin>", true);
  g.write_vector("/extra", Eigen::Vector2d(1, 2));  // a copy in memory can grow
  const h5::File h = h5::File::from_image(g.image(), "<stdin>", false);
  EXPECT_EQ(h.read_vector("/extra")[1], 2.0);
  EXPECT_EQ(h.read_vector("/laplacian/M")[0], 0.5);
}

TEST(H5, MissingDatasetNamesTheFileAndTheHint) {
  h5::File f = h5::File::in_memory("run.h5");
  f.write_vector("/a", Eigen::Vector2d(1, 2));
  expect_error([&] { f.read_vector("/eigs/values", "run tec-eigs first"); }, Exit::data,
               "run.h5: no dataset '/eigs/values'", "run tec-eigs first");
  expect_error([&] { f.read_csc("/laplacian/C"); }, Exit::data, "no sparse matrix group '/laplacian/C'");
}

TEST(H5, CorruptSparseMatricesAreRejected) {
  h5::File f = h5::File::in_memory("m.h5");
  f.write_csc("/C", path_laplacian(3));
  f.write_i64("/C/indices", {0, 1, 0, 1, 2, 1, 7});  // row 7 in a 3×3 matrix
  expect_error([&] { f.read_csc("/C"); }, Exit::data, "'/C': row index out of range");
  f.write_csc("/D", path_laplacian(3));
  f.write_i64("/D/indptr", {0, 2});
  expect_error([&] { f.read_csc("/D"); }, Exit::data, "indptr length is not cols+1");
}

TEST(H5, NotHdf5AndMissingFiles) {
  TempDir d;
  io::write_file_atomic(d / "x.h5", "hello, not hdf5");
  expect_error([&] { h5::File::open(d / "x.h5"); }, Exit::data, "not an HDF5 file");
  io::write_file_atomic(d / "e.h5", "");
  expect_error([&] { h5::File::open(d / "e.h5"); }, Exit::data, "empty file");
  expect_error([&] { h5::File::open(d / "missing.h5"); }, Exit::no_input, "missing.h5: cannot open");
}

TEST(H5, ReadsFloat32AndIntegerDatasetsAsDouble) {
  h5::File f = h5::File::in_memory();
  f.write_vector("/v32", Eigen::Vector3d(0.1, 0.2, 0.3), h5::Store::f4);
  EXPECT_EQ(f.info("/v32").dtype, "f4");
  EXPECT_EQ(f.read_vector("/v32")[0], double(0.1f));
  f.write_i64("/ints", {1, -2, 3});
  EXPECT_EQ(f.read_vector("/ints")[1], -2.0);
}
