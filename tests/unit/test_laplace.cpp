#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "tec/core/random.hpp"
#include "tec/io/cloud_io.hpp"
#include "tec/io/h5.hpp"
#include "tec/laplace/laplace.hpp"
#include "tec/spectral/eigs.hpp"
#include "tec/synth/synth.hpp"
#include "test_util.hpp"

using namespace tec;

namespace {

const std::string kRef = std::string(TEC_SHARED_DATA) + "/reference";

Eigen::VectorXd eigenvalues(const laplace::Result& r, int k) {
  spectral::EigsOptions o;
  o.k = k;
  return spectral::smallest_eigenpairs(r.op.C, r.op.M, o).values;
}

double max_abs(const Eigen::SparseMatrix<double>& a) {
  double m = 0;
  for (int k = 0; k < a.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(a, k); it; ++it) m = std::max(m, std::abs(it.value()));
  return m;
}

Points sphere(std::size_t n, std::uint64_t seed = 1) {
  synth::Options o;
  o.n = n;
  o.radius = 1;
  o.seed = seed;
  return synth::generate(o).points;
}

// An icosahedron subdivided `levels` times and projected on the unit sphere.
Cloud icosphere(int levels) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<Eigen::Vector3d> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                    {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                                       {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                                       {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (auto& p : v) p.normalize();
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto middle = [&](int a, int b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back((v[std::size_t(a)] + v[std::size_t(b)]).normalized());
      return mid[key] = int(v.size()) - 1;
    };
    std::vector<std::array<int, 3>> g;
    for (auto [a, b, c] : f) {
      const int ab = middle(a, b), bc = middle(b, c), ca = middle(c, a);
      g.insert(g.end(), {{a, ab, ca}, {b, bc, ab}, {c, ca, bc}, {ab, bc, ca}});
    }
    f = g;
  }
  Cloud c;
  c.points.resize(Eigen::Index(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) c.points.row(Eigen::Index(i)) = v[i].transpose();
  c.faces.resize(Eigen::Index(f.size()), 3);
  for (std::size_t i = 0; i < f.size(); ++i) c.faces.row(Eigen::Index(i)) << f[i][0], f[i][1], f[i][2];
  return c;
}

void expect_valid_operator(const laplace::Result& r) {
  const Eigen::SparseMatrix<double>& c = r.op.C;
  EXPECT_EQ(max_abs(Eigen::SparseMatrix<double>(c - Eigen::SparseMatrix<double>(c.transpose()))), 0.0) << "C not symmetric";
  const Eigen::VectorXd rows = c * Eigen::VectorXd::Ones(c.cols());
  for (Eigen::Index i = 0; i < c.rows(); ++i) {
    if (r.op.unreferenced[std::size_t(i)]) continue;
    ASSERT_LE(std::abs(rows[i]), 1e-12 * c.coeff(i, i)) << "row " << i;
  }
  EXPECT_TRUE((r.op.M.array() > 0).all());
  EXPECT_TRUE(r.op.M.allFinite());
  for (int k = 0; k < c.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(c, k); it; ++it) ASSERT_TRUE(std::isfinite(it.value()));
}

}  // namespace

// --- The reference operator, flaws included (compat mode) ------------------------------------

class CompatReference : public ::testing::TestWithParam<std::string> {};

TEST_P(CompatReference, MatchesRobustLaplacianEigenvalues) {
  const std::string json_path = kRef + "/robust_laplacian_k30.json";
  if (!std::ifstream(json_path)) GTEST_SKIP() << "reference data absent";  // ../shared is optional
  const nlohmann::json ref = nlohmann::json::parse(std::ifstream(json_path))["clouds"][GetParam()];
  const Cloud cloud = io::read_cloud(kRef + "/" + GetParam() + ".ply");
  ASSERT_EQ(cloud.size(), ref["points"].get<Eigen::Index>());
  laplace::Options o;
  o.compat = laplace::Compat::robust_laplacian;
  const laplace::Result r = laplace::point_cloud_laplacian(cloud.points, o);
  EXPECT_EQ(r.op.C.nonZeros(), ref["nnz_C"].get<Eigen::Index>());
  EXPECT_NEAR(r.op.C.diagonal().sum(), ref["trace_C"].get<double>(), 1e-10 * ref["trace_C"].get<double>());
  EXPECT_NEAR(r.op.M.sum(), ref["sum_M"].get<double>(), 1e-10 * ref["sum_M"].get<double>());
  const std::vector<double> expect = ref["eigenvalues"];
  const Eigen::VectorXd got = eigenvalues(r, int(expect.size()));
  for (std::size_t j = 0; j < expect.size(); ++j) {
    if (j == 0) {
      EXPECT_LT(std::abs(got[0]), 1e-8 * expect[1]);
      continue;
    }
    EXPECT_NEAR(got[Eigen::Index(j)], expect[j], 1e-8 * expect[j]) << "eigenvalue " << j;
  }
}

INSTANTIATE_TEST_SUITE_P(Clouds, CompatReference,
                         ::testing::Values("sphere2k", "square2k", "cup_X.vox3mm", "plate_shapes.vox3mm"),
                         [](const auto& i) {
                           std::string s = i.param;
                           std::replace(s.begin(), s.end(), '.', '_');
                           return s;
                         });

TEST(CompatReference, StagesMatchOneByOne) {
  for (const char* name : {"sphere2k", "cup_X.vox3mm"}) {
    const std::string path = kRef + "/" + name + ".stages.h5";
    if (!std::ifstream(path)) GTEST_SKIP() << "reference data absent";
    SCOPED_TRACE(name);
    const h5::File f = h5::File::open(path);
    const Points p = f.read_matrix("/points");
    laplace::Options o;
    o.compat = laplace::Compat::robust_laplacian;
    const laplace::Result r = laplace::point_cloud_laplacian(p, o);
    const h5::RowMatrixXd normals = f.read_matrix("/stages/normals");
    for (Eigen::Index i = 0; i < p.rows(); ++i) ASSERT_NEAR(std::abs(r.normals.row(i).dot(normals.row(i))), 1.0, 1e-12);
    const h5::RowMatrixXd soup = f.read_matrix("/stages/soup_triangles");
    ASSERT_EQ(Eigen::Index(r.soup.size()), soup.rows());
    for (Eigen::Index t = 0; t < soup.rows(); ++t)
      for (int k = 0; k < 3; ++k) ASSERT_EQ(double(r.soup[std::size_t(t)][std::size_t(k)]), soup(t, k)) << "triangle " << t;
    const Eigen::SparseMatrix<double> c = f.read_csc("/laplacian/C");
    EXPECT_LE(max_abs(Eigen::SparseMatrix<double>(r.op.C - c)), 1e-12 * max_abs(c));
    EXPECT_LE((r.op.M - f.read_vector("/laplacian/M")).cwiseAbs().maxCoeff(), 1e-12 * r.op.M.maxCoeff());
  }
}

// --- The default (corrected) operator -----------------------------------------------------------

TEST(Laplace, OperatorIsSymmetricWithZeroRowSumsAndPositiveMass) {
  expect_valid_operator(laplace::point_cloud_laplacian(sphere(3000)));
}

TEST(Laplace, InvariantUnderTranslationAndRotation) {
  const Points p = sphere(3000, 4);
  const Eigen::VectorXd base = eigenvalues(laplace::point_cloud_laplacian(p), 12);
  Points moved = p.rowwise() + Eigen::RowVector3d(10, -3, 7);
  const Eigen::VectorXd shifted = eigenvalues(laplace::point_cloud_laplacian(moved), 12);
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Points turned = p * rot.transpose();
  const Eigen::VectorXd rotated = eigenvalues(laplace::point_cloud_laplacian(turned), 12);
  for (int j = 1; j < 12; ++j) {
    EXPECT_NEAR(shifted[j], base[j], 1e-9 * base[j]) << j;
    EXPECT_NEAR(rotated[j], base[j], 1e-9 * base[j]) << j;
  }
}

TEST(Laplace, ReferenceFlawShowsFarFromTheOrigin) {
  // Moving a cloud changes the reference's operator (its centroid is pulled to the origin) but
  // not ours.
  const Points p = sphere(3000, 5).rowwise() + Eigen::RowVector3d(10, 0, 0);
  laplace::Options compat;
  compat.compat = laplace::Compat::robust_laplacian;
  const Eigen::VectorXd ours = eigenvalues(laplace::point_cloud_laplacian(p), 4);
  const Eigen::VectorXd theirs = eigenvalues(laplace::point_cloud_laplacian(p, compat), 4);
  EXPECT_NEAR(ours[1], 2.0, 0.15);
  EXPECT_GT(std::abs(theirs[1] - ours[1]), 0.05 * ours[1]);
}

TEST(Laplace, UniformSphereFirstModesAreNearlyEqualAndNearTwo) {
  const laplace::Result r = laplace::point_cloud_laplacian(sphere(20000, 6));
  const Eigen::VectorXd ev = eigenvalues(r, 4);
  EXPECT_LT(std::abs(ev[0]), 1e-8);
  const double lo = ev.segment(1, 3).minCoeff(), hi = ev.segment(1, 3).maxCoeff();
  EXPECT_LT(hi / lo - 1, 0.01);
  EXPECT_GT(lo, 1.8);  // l(l+1) = 2, less the method's own small bias
  EXPECT_LT(hi, 2.02);
  EXPECT_EQ(r.op.components, 1);
  EXPECT_EQ(r.boundary_count, 0u);
}

TEST(Laplace, FlatSquareModes) {
  synth::Options o;
  o.shape = synth::Shape::square;
  o.size = 1;
  o.n = 10000;
  const laplace::Result r = laplace::point_cloud_laplacian(synth::generate(o).points);
  const Eigen::VectorXd ev = eigenvalues(r, 6);
  const double pi2 = M_PI * M_PI;
  const double expect[6] = {0, pi2, pi2, 2 * pi2, 4 * pi2, 4 * pi2};
  for (int j = 1; j < 6; ++j) EXPECT_NEAR(ev[j], expect[j], 0.04 * expect[j]) << j;
  EXPECT_GT(r.boundary_count, 50u);  // the rim is seen as boundary
}

TEST(Laplace, IcosphereMeshSpectrum) {
  const Cloud c = icosphere(4);
  ASSERT_EQ(c.size(), 2562);
  const laplace::Result r = laplace::mesh_laplacian(c.points, c.faces);
  expect_valid_operator(r);
  // Exactly as many as the l ≤ 3 clusters hold: the solver's inertia check must find every copy.
  const Eigen::VectorXd ev = eigenvalues(r, 16);
  for (int l = 1; l <= 3; ++l)
    for (int m = l * l; m < (l + 1) * (l + 1); ++m) EXPECT_NEAR(ev[m], l * (l + 1), 0.005 * l * (l + 1)) << "l=" << l;
  // On a manifold Delaunay mesh the tufted and the plain cotan Laplacian agree.
  const laplace::Result plain = laplace::cotan_laplacian(c.points, c.faces);
  EXPECT_LE(max_abs(Eigen::SparseMatrix<double>(plain.op.C - r.op.C)), 1e-6 * max_abs(r.op.C));
  EXPECT_NEAR(r.op.M.sum(), 4 * M_PI, 0.01 * 4 * M_PI);
}

// --- Degenerate inputs ---------------------------------------------------------------------------

TEST(LaplaceDegenerate, TooFewPointsForTheNeighbourhood) {
  Points p(5, 3);
  p << 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0.5, 0.5, 0.1;
  expect_error([&] { laplace::point_cloud_laplacian(p); }, Exit::data, "5 points are too few for 30 neighbours");
  laplace::Options o;
  o.n_neighbors = 4;
  const laplace::Result r = laplace::point_cloud_laplacian(p, o);
  expect_valid_operator(r);
}

TEST(LaplaceDegenerate, CollinearPointsGiveADefinedOperator) {
  Points p(100, 3);
  for (int i = 0; i < 100; ++i) p.row(i) << 0.01 * i, 0, 0;
  const laplace::Result r = laplace::point_cloud_laplacian(p);
  expect_valid_operator(r);
}

TEST(LaplaceDegenerate, HeavyDuplication) {
  const Points base = sphere(500, 7);
  Points p(5000, 3);
  for (int i = 0; i < 5000; ++i) p.row(i) = base.row(i / 10);  // every point ten times
  const laplace::Result r = laplace::point_cloud_laplacian(p);
  expect_valid_operator(r);
  EXPECT_EQ(r.duplicates, 4500u);
  EXPECT_EQ(r.op.unreferenced_count, 4500u);
  // The distinct points carry the operator of the 500-point sphere.
  const Eigen::VectorXd ev = eigenvalues(r, 4), single = eigenvalues(laplace::point_cloud_laplacian(base), 4);
  for (int j = 1; j < 4; ++j) EXPECT_NEAR(ev[j], single[j], 1e-9 * single[j]);
}

TEST(LaplaceDegenerate, TwoComponentsTwoZeroEigenvalues) {
  const Points a = sphere(1500, 8);
  Points p(3000, 3);
  p.topRows(1500) = a;
  p.bottomRows(1500) = a.rowwise() + Eigen::RowVector3d(5, 0, 0);
  const laplace::Result r = laplace::point_cloud_laplacian(p);
  EXPECT_EQ(r.op.components, 2);
  spectral::EigsOptions o;
  o.k = 4;
  const spectral::Eigenpairs e = spectral::smallest_eigenpairs(r.op.C, r.op.M, o);
  EXPECT_EQ(e.zero_count, 2);
  EXPECT_GT(e.values[2], 1.0);
}

TEST(LaplaceDegenerate, NonmanifoldMeshWithIsolatedVertex) {
  // Three triangles on one edge (a "book"), a fourth elsewhere, and a vertex in no face.
  Points p(7, 3);
  p << 0, 0, 0, 1, 0, 0, 0.5, 1, 0, 0.5, -1, 0, 0.5, 0, 1, 3, 3, 3, 9, 9, 9;
  Faces f(3, 3);
  f << 0, 1, 2, 1, 0, 3, 0, 1, 4;
  const laplace::Result r = laplace::mesh_laplacian(p, f);
  expect_valid_operator(r);
  EXPECT_EQ(r.op.unreferenced_count, 2u);  // vertices 5 and 6
  EXPECT_EQ(r.op.C.coeff(6, 6), 1.0);
  double min_mass = INFINITY;
  for (int i = 0; i < 5; ++i) min_mass = std::min(min_mass, r.op.M[i]);
  EXPECT_DOUBLE_EQ(r.op.M[6], 1e-3 * min_mass);
  // Each of the three pages has area ½; the lumped mass adds up to the total area.
  EXPECT_NEAR(r.op.M.head(5).sum(), 1.5, 1e-9);
}

TEST(Laplace, NeighborSpacingOfAGrid) {
  Points p(400, 3);
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) p.row(i * 20 + j) << 0.003 * i, 0.003 * j, 0;
  // All but the 4 corners have 3 neighbours at 3 mm; a corner's third is the diagonal.
  const double corner = 0.003 * (2 + std::sqrt(2.0)) / 3;
  EXPECT_NEAR(laplace::neighbor_spacing(p), (396 * 0.003 + 4 * corner) / 400, 1e-15);
}
