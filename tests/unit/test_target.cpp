#include <gtest/gtest.h>

#include <fstream>

#include "tec/geometry/kdtree.hpp"
#include "tec/spectral/eigs.hpp"
#include "tec/laplace/laplace.hpp"
#include "tec/synth/synth.hpp"
#include "tec/target/target.hpp"
#include "tec/target/target_h5.hpp"
#include "test_util.hpp"

using namespace tec;

namespace {

Cloud sphere(std::size_t n, synth::Target t = synth::Target::none) {
  synth::Options o;
  o.n = n;
  o.target = t;
  return synth::generate(o);  // radius 0.05 at the origin, exact normals
}

// A binary PGM: white (255) inside the centred disk of `radius` pixels, black elsewhere.
std::string disk_pgm(const TempDir& d, int size, double radius) {
  const std::string path = d / "mask.pgm";
  std::ofstream f(path, std::ios::binary);
  f << "P5\n" << size << " " << size << "\n255\n";
  for (int r = 0; r < size; ++r)
    for (int c = 0; c < size; ++c) {
      const double x = c + 0.5 - size / 2.0, y = r + 0.5 - size / 2.0;
      f.put(char(x * x + y * y <= radius * radius ? 255 : 0));
    }
  return path;
}

}  // namespace

TEST(Target, PaintedXIsRecoveredExactlyFromColour) {
  const Cloud c = sphere(3000, synth::Target::x);
  const Eigen::VectorXd p = target::red_full(c.colors);
  ASSERT_GT(p.sum(), 20);
  EXPECT_EQ(p, c.field("target")->values);
  // The same through HSV (pure red: hue 0, full saturation and value) and RGB distance.
  EXPECT_EQ(target::hsv_select(c.colors, target::parse_hsv("350:10,0.9:1,0.9:1")), p);
  EXPECT_EQ(target::color_within(c.colors, {255, 0, 0}, 10), p);
  const Eigen::VectorXd soft = target::color_soft(c.colors, {255, 0, 0}, 50);
  for (Eigen::Index i = 0; i < p.size(); ++i) EXPECT_EQ(soft[i] == 1.0, p[i] == 1.0);
}

TEST(Target, HsvOfKnownColoursAndWrappingHue) {
  EXPECT_TRUE(target::rgb_to_hsv({255, 0, 0}).isApprox(Eigen::Vector3d(0, 1, 1)));
  EXPECT_TRUE(target::rgb_to_hsv({0, 128, 0}).isApprox(Eigen::Vector3d(120, 1, 128 / 255.0)));
  EXPECT_TRUE(target::rgb_to_hsv({0, 0, 255}).isApprox(Eigen::Vector3d(240, 1, 1)));
  EXPECT_NEAR(target::rgb_to_hsv({255, 0, 64})[0], 360 - 64 * 60 / 255.0, 1e-9);
  Colors c(3, 3);
  c << 255, 0, 64, 255, 64, 0, 0, 255, 0;  // hue 345, 15, 120
  EXPECT_EQ(target::hsv_select(c, target::parse_hsv("340:20,0:1,0:1")), Eigen::Vector3d(1, 1, 0));
  EXPECT_EQ(target::hsv_select(c, target::parse_hsv("10:130,0:1,0:1")), Eigen::Vector3d(0, 1, 1));
  expect_error([] { target::parse_hsv("0:10,0:1"); }, Exit::usage, "H0:H1,S0:S1,V0:V1");
  expect_error([] { target::parse_hsv("0:x,0:1,0:1"); }, Exit::usage, "'x' is not a number");
}

TEST(Target, OrthographicDiskMaskCoversTheSphericalCap) {
  TempDir d;
  Cloud c = sphere(6000);
  const double R = 0.05, width = 0.12, rho = 0.03;  // image 12 cm wide, disk of 3 cm radius
  const int size = 240;
  const target::Image img = target::read_image(disk_pgm(d, size, rho / width * size));
  EXPECT_EQ(img.width, size);
  target::Orthographic o;  // looking down -z from above: the cap z > 0, x² + y² ≤ ρ²
  o.width = width;
  const double h = mean_spacing(c.points), pixel = width / size;
  for (bool with_normals : {true, false}) {
    if (!with_normals) c.normals.resize(0, 3);  // visibility from the depth buffer alone
    const target::Projection pr = target::project(c, img, o, h);
    int checked = 0;
    for (Eigen::Index i = 0; i < c.size(); ++i) {
      const double r = std::hypot(c.points(i, 0), c.points(i, 1));
      if (std::abs(r - rho) < 2 * pixel) continue;  // the disk's pixelated edge
      const bool in_cap = c.points(i, 2) > 0 && r < rho;
      EXPECT_EQ(pr.values[i], in_cap ? 1.0 : 0.0) << i << " normals " << with_normals;
      ++checked;
    }
    EXPECT_GT(checked, 5500);
    // Facing points: the upper hemisphere (with normals); the depth buffer keeps the cap up to its silhouette.
    EXPECT_NEAR(pr.visible, 3000, with_normals ? 150 : 600);
  }
  (void)R;
}

TEST(Target, PinholeSeesTheCapFacingIt) {
  const Cloud c = sphere(6000);
  target::Image white;
  white.width = white.height = 400;
  white.value.assign(400 * 400, 1.0f);
  target::Pinhole p;
  p.fx = p.fy = 300;
  p.cx = p.cy = 200;
  Eigen::Matrix3d R;  // camera z along world −z, x along world x, y along world −y
  R << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  p.camera_to_world.linear() = R;
  p.camera_to_world.translation() = Eigen::Vector3d(0, 0, 0.3);
  const target::Projection pr = target::project(c, white, p, mean_spacing(c.points));
  // From 0.3 m a sphere of 0.05 m shows the cap z > R²/d.
  const double edge = 0.05 * 0.05 / 0.3;
  for (Eigen::Index i = 0; i < c.size(); ++i) {
    if (std::abs(c.points(i, 2) - edge) < 0.004) continue;
    EXPECT_EQ(pr.values[i], c.points(i, 2) > edge ? 1.0 : 0.0) << i;
  }
  p.camera_to_world.linear().setIdentity();  // the same place, looking up: away from the sphere
  expect_error([&] { target::project(c, white, p, 0.001); }, Exit::data, "sees none of the 6000 points", "behind");
}

TEST(Target, UnreadableImageNamesTheFile) {
  TempDir d;
  std::ofstream(d / "bad.png") << "not a png";
  expect_error([&] { target::read_image(d / "bad.png"); }, Exit::data, d / "bad.png", "cannot read the image");
}

TEST(Target, GraphDistanceIsAGeodesicFromAbove) {
  // On the plane the geodesic is the straight line: graph paths are at least as long and,
  // with ten neighbours on a dense sampling, not much longer.
  synth::Options o;
  o.shape = synth::Shape::square;
  o.n = 4000;
  const Cloud c = synth::generate(o);
  const Eigen::Vector3d from(0, 0, 0);
  const Eigen::VectorXd d = target::graph_distance(c.points, from);
  std::vector<std::uint32_t> idx;
  std::vector<double> d2;
  KdTree(c.points).knn(from, 1, idx, d2);
  const Eigen::RowVector3d start = c.points.row(idx[0]);
  for (Eigen::Index i = 0; i < c.size(); ++i) {
    const double e = (c.points.row(i) - start).norm();
    EXPECT_GE(d[i], e - 1e-12);
    if (e > 0.03) {
      EXPECT_LT(d[i], 1.2 * e) << i;
    }
  }
  // A disk on the sphere: graph distance ≥ the great-circle distance, cap area close to 2πR²(1 − cos(r/R)).
  const Cloud s = sphere(8000);
  const Eigen::VectorXd in = target::disk(s.points, {0, 0, 0.06}, 0.03);
  const double expected = 8000 * (1 - std::cos(0.03 / 0.05)) / 2;
  EXPECT_NEAR(in.sum(), expected, 0.12 * expected);
  const Eigen::VectorXd g = target::gaussian(s.points, {0, 0, 0.06}, 0.01);
  EXPECT_NEAR(g.maxCoeff(), 1, 1e-12);
}

TEST(Target, CombineThresholdNormalize) {
  const Eigen::Vector3d a(1, 0, 2), b(0, 3, 1);
  EXPECT_EQ(target::combine({a, b}, {}, target::Combine::sum), Eigen::Vector3d(1, 3, 3));
  EXPECT_EQ(target::combine({a, b}, {2, 1}, target::Combine::sum), Eigen::Vector3d(2, 3, 5));
  EXPECT_EQ(target::combine({a, b}, {}, target::Combine::max), Eigen::Vector3d(1, 3, 2));
  expect_error([&] { target::combine({a, b}, {1}, target::Combine::sum); }, Exit::usage, "1 weights for 2 sources");
  EXPECT_EQ(target::threshold(Eigen::Vector3d(0.5, 1, 2), 1), Eigen::Vector3d(0, 1, 2));
  EXPECT_EQ(target::normalize(Eigen::Vector3d(1, 1, 2), ""), Eigen::Vector3d(0.25, 0.25, 0.5));
  expect_error([] { target::normalize(Eigen::Vector3d::Zero(), "--red-full: 0 of 3 points"); }, Exit::data,
               "zero everywhere", "--red-full: 0 of 3 points");
}

TEST(Target, SmoothingConservesMassAndTendsToTheMean) {
  const laplace::Result r = laplace::point_cloud_laplacian(sphere(500).points);
  spectral::EigsOptions eo;
  eo.k = 30;
  const spectral::Eigenpairs e = spectral::smallest_eigenpairs(r.op.C, r.op.M, eo);
  Eigen::VectorXd p = Eigen::VectorXd::Zero(500);
  p.head(50).setOnes();
  const Eigen::VectorXd& M = r.op.M;
  // A long time: only the constant mode is left, the M-weighted mean.
  const Eigen::VectorXd flat = target::smooth(p, M, e.values, e.vectors, 1e3);
  const double mean = M.dot(p) / M.sum();
  EXPECT_LT((flat.array() - mean).abs().maxCoeff(), 1e-9 * mean);
  // A short time: mass kept (the constant is the first mode), values spread but stay ≥ 0.
  const Eigen::VectorXd s = target::smooth(p, M, e.values, e.vectors, 1.0 / e.values[29]);
  EXPECT_GE(s.minCoeff(), 0);
  EXPECT_LT(s.maxCoeff(), 1.0);
  EXPECT_NEAR(M.dot(s), M.dot(p), 0.05 * M.dot(p));
}

TEST(Target, ClosedLoopHalfTheMarkerRemovedHalvesTheMass) {
  const Cloud ref = sphere(4000, synth::Target::x);
  const Eigen::VectorXd previous = target::red_full(ref.colors);
  const double h = mean_spacing(ref.points);
  // The new capture: the same surface, the marker wiped where x < 0.
  Cloud now = ref;
  for (Eigen::Index i = 0; i < now.size(); ++i)
    if (now.points(i, 0) < 0) now.colors.row(i) << 160, 160, 160;
  const Eigen::VectorXd marked = target::red_full(now.colors);
  const target::Transfer t = target::transfer(ref.points, previous, now.points, marked, 0.5 * h);
  EXPECT_EQ(t.seen, 4000);
  EXPECT_EQ(t.values, marked);
  EXPECT_NEAR(t.values.sum() / previous.sum(), 0.5, 0.1);
  // A capture that sees only the half x > 0.02: the rest keeps its previous value.
  std::vector<std::uint32_t> keep;
  for (Eigen::Index i = 0; i < now.size(); ++i)
    if (now.points(i, 0) > 0.02) keep.push_back(std::uint32_t(i));
  Points part(Eigen::Index(keep.size()), 3);
  Eigen::VectorXd part_marked(Eigen::Index(keep.size()));
  for (std::size_t j = 0; j < keep.size(); ++j) {
    part.row(Eigen::Index(j)) = now.points.row(keep[j]);
    part_marked[Eigen::Index(j)] = marked[keep[j]];
  }
  const target::Transfer u = target::transfer(ref.points, previous, part, part_marked, 0.5 * h);
  EXPECT_GE(u.seen, Eigen::Index(keep.size()));
  EXPECT_LE(u.seen, Eigen::Index(keep.size()) + 20);  // a few just across the cut see a kept point
  for (Eigen::Index i = 0; i < ref.size(); ++i) {
    if (ref.points(i, 0) > 0.02) {
      EXPECT_EQ(u.values[i], marked[i]);
    }
    if (ref.points(i, 0) < 0.02 - h) {
      EXPECT_EQ(u.values[i], previous[i]);
    }
  }
  expect_error([&] { target::transfer(ref.points, previous.head(10), part, part_marked, h); }, Exit::data,
               "10 values for 4000 reference points");
}

TEST(Target, TextColumnsByNumberAndName) {
  TempDir d;
  std::ofstream(d / "t.csv") << "# dirt per point\nid, dirt\n0, 0.5\n1, 2\n";
  EXPECT_EQ(target::read_text_column(d / "t.csv", "dirt"), Eigen::Vector2d(0.5, 2));
  EXPECT_EQ(target::read_text_column(d / "t.csv", "1"), Eigen::Vector2d(0, 1));
  std::ofstream(d / "t.txt") << "1 2\n3 4\n5\n";
  EXPECT_EQ(target::read_text_column(d / "t.txt", "1"), Eigen::Vector3d(1, 3, 5));
  expect_error([&] { target::read_text_column(d / "t.txt", "2"); }, Exit::data, "line 3 has 1 columns");
  expect_error([&] { target::read_text_column(d / "t.csv", "mud"); }, Exit::data, "no column named 'mud'");
}
