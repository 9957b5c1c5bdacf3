#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "tec/geometry/pieces.hpp"
#include "tec/io/ply.hpp"
#include "tec/synth/synth.hpp"
#include "test_util.hpp"

using namespace tec;
using synth::Shape;

namespace {

synth::Options opts(Shape s, std::size_t n = 4000) {
  synth::Options o;
  o.shape = s;
  o.n = n;
  return o;
}

}  // namespace

TEST(Synth, PointsLieOnTheirSurfaceWithUnitNormals) {
  for (Shape s : {Shape::sphere, Shape::hemisphere, Shape::cylinder, Shape::square, Shape::disk, Shape::torus})
    for (auto sampling : {synth::Sampling::uniform, synth::Sampling::uneven, synth::Sampling::regular}) {
      synth::Options o = opts(s, 1000);
      o.sampling = sampling;
      const Cloud c = synth::generate(o);
      SCOPED_TRACE(std::string(synth::shape_name(s)) + " sampling " + std::to_string(int(sampling)));
      ASSERT_GT(c.size(), 900);
      for (Eigen::Index i = 0; i < c.size(); ++i) {
        const Eigen::Vector3d p = c.points.row(i), n = c.normals.row(i);
        ASSERT_NEAR(n.norm(), 1.0, 1e-12);
        switch (s) {
          case Shape::sphere: ASSERT_NEAR(p.norm(), o.radius, 1e-12); ASSERT_NEAR(n.dot(p.normalized()), 1, 1e-9); break;
          case Shape::hemisphere: ASSERT_NEAR(p.norm(), o.radius, 1e-12); ASSERT_LE(p.z(), 1e-15); ASSERT_NEAR(n.dot(p.normalized()), -1, 1e-9); break;
          case Shape::cylinder: ASSERT_NEAR(std::hypot(p.x(), p.y()), o.radius, 1e-12); ASSERT_GE(p.z(), 0); ASSERT_LE(p.z(), o.height); ASSERT_NEAR(n.z(), 0, 1e-12); break;
          case Shape::square: ASSERT_EQ(p.z(), 0); ASSERT_LE(p.head<2>().cwiseAbs().maxCoeff(), o.size / 2); break;
          case Shape::disk: ASSERT_EQ(p.z(), 0); ASSERT_LE(p.head<2>().norm(), o.radius + 1e-15); break;
          case Shape::torus: ASSERT_NEAR(std::hypot(std::hypot(p.x(), p.y()) - o.radius, p.z()), o.tube_radius, 1e-12); break;
          case Shape::corner: case Shape::saddle: case Shape::strip: case Shape::box: case Shape::step: case Shape::can: case Shape::rounded: case Shape::channel: FAIL() << "has a test of its own below";
        }
      }
    }
}

TEST(Synth, UniformSamplingIsAreaUniform) {
  // The share of points in a polar cap of height h is h / 2R on a sphere (Archimedes).
  synth::Options o = opts(Shape::sphere, 40000);
  const Cloud c = synth::generate(o);
  const double share = double((c.points.col(2).array() > 0.5 * o.radius).count()) / double(c.size());
  EXPECT_NEAR(share, 0.25, 4 * std::sqrt(0.25 * 0.75 / 40000));
  // Torus: the outer half (cos θ > 0) holds (π R + 2r)/(2π R) of the area.
  synth::Options t = opts(Shape::torus, 40000);
  const Cloud ct = synth::generate(t);
  int outer = 0;
  for (Eigen::Index i = 0; i < ct.size(); ++i) outer += std::hypot(ct.points(i, 0), ct.points(i, 1)) > t.radius;
  const double expect = (M_PI * t.radius + 2 * t.tube_radius) / (2 * M_PI * t.radius);
  EXPECT_NEAR(double(outer) / ct.size(), expect, 4 * std::sqrt(expect * (1 - expect) / 40000));
}

TEST(Synth, UnevenSamplingHasTheRequestedDensityRatio) {
  synth::Options o = opts(Shape::square, 40000);
  o.sampling = synth::Sampling::uneven;
  o.uneven_ratio = 4;
  const Cloud c = synth::generate(o);
  const double edge = 0.1 * o.size / 2;  // strips of width 5% of the side at both ends
  const auto lo = (c.points.col(0).array() < -o.size / 2 + edge).count();
  const auto hi = (c.points.col(0).array() > o.size / 2 - edge).count();
  // Density is linear from 1/4 to 1; strip means are 0.25 + 0.75*0.025 and 1 − 0.75*0.025.
  EXPECT_NEAR(double(hi) / double(lo), (1 - 0.75 * 0.025) / (0.25 + 0.75 * 0.025), 0.35);
}

TEST(Synth, SameSeedSameBytesOtherSeedOtherPoints) {
  synth::Options o = opts(Shape::cylinder, 500);
  o.noise = 1e-3;
  o.outliers = 0.05;
  o.target = synth::Target::x;
  const std::string a = ply::serialize(cloud_to_ply(synth::generate(o)));
  const std::string b = ply::serialize(cloud_to_ply(synth::generate(o)));
  EXPECT_EQ(a, b);
  o.seed = 2;
  EXPECT_NE(ply::serialize(cloud_to_ply(synth::generate(o))), a);
}

TEST(Synth, PartialViewKeepsOnlyPointsFacingTheCamera) {
  synth::Options o = opts(Shape::sphere, 3000);
  o.view = Eigen::Vector3d(0, 0, -1);  // camera above, looking down
  const Cloud c = synth::generate(o);
  EXPECT_EQ(c.size(), 3000);
  EXPECT_GT(c.points.col(2).minCoeff(), 0.0);
  EXPECT_EQ(synth::analytic(o, 5)["eigenvalues"], nullptr);  // no closed form for a cap
}

TEST(Synth, NoiseMovesPointsAlongTheNormalOnly) {
  synth::Options o = opts(Shape::sphere, 20000);
  o.noise = 1e-3;
  const Cloud c = synth::generate(o);
  const Eigen::ArrayXd dr = c.points.rowwise().norm().array() - o.radius;
  EXPECT_NEAR(std::sqrt(dr.square().mean()), 1e-3, 3e-5);
}

TEST(Synth, OutliersAreFlaggedAndCounted) {
  synth::Options o = opts(Shape::square, 1000);
  o.outliers = 0.1;
  const Cloud c = synth::generate(o);
  EXPECT_EQ(c.size(), 1100);
  ASSERT_NE(c.field("outlier"), nullptr);
  EXPECT_EQ(c.field("outlier")->values.sum(), 100);
  EXPECT_EQ(c.field("outlier")->values.tail(100).sum(), 100);
}

TEST(Synth, TargetsAreRedWhereTheMaskIsAndHaveTheRightArea) {
  // A disk target of radius L on the plane covers π L² of the square's area.
  synth::Options o = opts(Shape::square, 40000);
  o.target = synth::Target::disk;
  o.target_size = 0.05;
  const Cloud c = synth::generate(o);
  const Eigen::VectorXd& m = c.field("target")->values;
  for (Eigen::Index i = 0; i < c.size(); ++i) ASSERT_EQ(c.colors(i, 0) == 255 && c.colors(i, 1) == 0, m[i] > 0);
  EXPECT_NEAR(m.mean(), M_PI * 0.05 * 0.05 / (o.size * o.size), 0.01);
  // On the sphere the disk is geodesic: cap area 2πR²(1 − cos(L/R)).
  synth::Options s = opts(Shape::sphere, 40000);
  s.target = synth::Target::disk;
  s.target_size = 0.04;
  const double share = synth::generate(s).field("target")->values.mean();
  EXPECT_NEAR(share, (1 - std::cos(0.04 / s.radius)) / 2, 0.01);
  // The X has two strokes: its area is about 2·(2√2·L)·w − w², w = L/4.
  synth::Options x = opts(Shape::square, 40000);
  x.target = synth::Target::x;
  x.target_size = 0.05;
  const double xs = synth::generate(x).field("target")->values.mean() * x.size * x.size;
  const double w = 0.05 / 4, arm = 2 * std::sqrt(2.0) * 0.05;
  EXPECT_NEAR(xs, 2 * arm * w - w * w, 0.15 * xs);
}

TEST(Synth, AnalyticSpectra) {
  synth::Options s = opts(Shape::sphere);
  s.radius = 1;
  const auto ev = synth::analytic_eigenvalues(s, 16);
  ASSERT_EQ(ev.size(), 16u);
  EXPECT_EQ(ev[0], 0);
  EXPECT_EQ(ev[1], 2);
  EXPECT_EQ(ev[3], 2);
  EXPECT_EQ(ev[4], 6);
  EXPECT_EQ(ev[9], 12);
  synth::Options h = opts(Shape::hemisphere);
  h.radius = 1;
  const auto eh = synth::analytic_eigenvalues(h, 6);  // 0; 2 ×2; 6 ×3
  EXPECT_EQ(eh, (std::vector<double>{0, 2, 2, 6, 6, 6}));
  synth::Options q = opts(Shape::square);
  q.size = 1;
  const auto eq = synth::analytic_eigenvalues(q, 4);
  EXPECT_NEAR(eq[1], M_PI * M_PI, 1e-12);
  EXPECT_NEAR(eq[3], 2 * M_PI * M_PI, 1e-12);
  synth::Options d = opts(Shape::disk);
  d.radius = 1;
  const auto ed = synth::analytic_eigenvalues(d, 4);  // j'_{1,1} = 1.841183781, j'_{2,1} = 3.054236928
  EXPECT_NEAR(ed[1], 1.841183781 * 1.841183781, 1e-7);
  EXPECT_EQ(ed[1], ed[2]);
  EXPECT_NEAR(ed[3], 3.054236928 * 3.054236928, 1e-7);
  synth::Options c = opts(Shape::cylinder);
  c.radius = 1;
  c.height = M_PI;  // modes k² + m²: 0, 1, 1, 1, 2, 2, …
  const auto ec = synth::analytic_eigenvalues(c, 5);
  EXPECT_NEAR(ec[1], 1, 1e-12);
  EXPECT_NEAR(ec[3], 1, 1e-12);
  EXPECT_NEAR(ec[4], 2, 1e-12);
  EXPECT_NEAR(synth::area(c), 2 * M_PI * M_PI, 1e-12);
}

TEST(Synth, RejectsImpossibleOptions) {
  synth::Options o = opts(Shape::torus);
  o.tube_radius = o.radius * 2;
  expect_error([&] { synth::generate(o); }, Exit::usage, "tube-radius must be smaller");
  synth::Options v = opts(Shape::square);
  v.view = Eigen::Vector3d(0, 0, 1);  // looking at the back of the plate
  expect_error([&] { synth::generate(v); }, Exit::usage, "no");
}

TEST(Synth, CornerSaddleAndStripLieOnTheirSurfaces) {
  synth::Options k = opts(Shape::corner, 3000);
  k.size = 0.1;
  const Cloud corner = synth::generate(k);
  int faces[3] = {0, 0, 0};
  for (Eigen::Index i = 0; i < corner.size(); ++i) {
    const Eigen::Vector3d p = corner.points.row(i), n = corner.normals.row(i);
    ASSERT_GE(p.minCoeff(), 0);
    ASSERT_LE(p.maxCoeff(), k.size);
    // On a face: the coordinate along its normal is 0; the normal points into the corner's inside.
    int f = -1;
    for (int d = 0; d < 3; ++d)
      if (n[d] == 1) f = d;
    ASSERT_GE(f, 0) << i;
    ASSERT_EQ(p[f], 0) << i;
    ++faces[f];
  }
  for (int f = 0; f < 3; ++f) EXPECT_NEAR(faces[f], 1000, 4 * std::sqrt(1000 * 2.0 / 3)) << f;  // a third of the area each
  EXPECT_NEAR(synth::area(k), 0.03, 1e-15);

  synth::Options s = opts(Shape::saddle, 3000);
  s.size = 0.2;
  s.radius = 0.1;
  const Cloud saddle = synth::generate(s);
  for (Eigen::Index i = 0; i < saddle.size(); ++i) {
    const Eigen::Vector3d p = saddle.points.row(i), n = saddle.normals.row(i);
    ASSERT_NEAR(p.z(), (p.x() * p.x() - p.y() * p.y()) / (2 * s.radius), 1e-15);
    ASSERT_NEAR(n.dot(Eigen::Vector3d(1, 0, p.x() / s.radius)), 0, 1e-12);  // normal to both tangents
    ASSERT_NEAR(n.dot(Eigen::Vector3d(0, 1, -p.y() / s.radius)), 0, 1e-12);
  }
  // Area-uniform, not uniform in (x, y): the steep corners (|x|, |y| > 5 cm) hold more than a quarter.
  int steep = 0;
  for (Eigen::Index i = 0; i < saddle.size(); ++i) steep += std::min(std::abs(saddle.points(i, 0)), std::abs(saddle.points(i, 1))) > 0.05;
  EXPECT_GT(double(steep) / saddle.size(), 0.27);
  EXPECT_GT(synth::area(s), s.size * s.size);  // the saddle's area exceeds its plan's
  EXPECT_LT(synth::area(s), 1.3 * s.size * s.size);

  synth::Options t = opts(Shape::strip, 2000);
  t.size = 0.3;
  t.width = 0.04;
  const Cloud strip = synth::generate(t);
  EXPECT_LE(strip.points.col(0).cwiseAbs().maxCoeff(), 0.15);
  EXPECT_LE(strip.points.col(1).cwiseAbs().maxCoeff(), 0.02);
  EXPECT_EQ(strip.points.col(2).cwiseAbs().maxCoeff(), 0);
  // Neumann modes of a rectangle: π²(a²/L² + b²/W²); a 30 × 4 cm strip's first seven are along its length.
  const auto ev = synth::analytic_eigenvalues(t, 8);
  EXPECT_NEAR(ev[1], M_PI * M_PI / (0.3 * 0.3), 1e-9);
  EXPECT_NEAR(ev[7], 49 * M_PI * M_PI / (0.3 * 0.3), 1e-9);
}

TEST(Synth, HolesRemoveEveryPointWithinTheirRadiusAndNothingElse) {
  synth::Options o = opts(Shape::square, 4000);
  const Cloud whole = synth::generate(o);
  o.holes = 3;
  o.hole_radius = 0.015;
  const Cloud holed = synth::generate(o);
  // The same capture, less the points within 1.5 cm of three centres: a subsequence of it.
  ASSERT_LT(holed.size(), whole.size());
  Eigen::Index j = 0;
  std::vector<Eigen::Vector3d> removed;
  for (Eigen::Index i = 0; i < whole.size(); ++i) {
    if (j < holed.size() && whole.points.row(i) == holed.points.row(j)) ++j;
    else removed.push_back(whole.points.row(i).transpose());
  }
  ASSERT_EQ(j, holed.size());
  EXPECT_NEAR(double(removed.size()), 3 * M_PI * 0.015 * 0.015 / (0.2 * 0.2) * 4000, 0.5 * 3 * M_PI * 0.015 * 0.015 / 0.04 * 4000);
  // Removed points form at most three discs of radius 1.5 cm: linked within 3 cm, at most three groups.
  std::vector<int> group(removed.size());
  for (std::size_t k = 0; k < removed.size(); ++k) group[k] = int(k);
  const std::function<int(int)> root = [&](int k) { return group[std::size_t(k)] == k ? k : group[std::size_t(k)] = root(group[std::size_t(k)]); };
  for (std::size_t a = 0; a < removed.size(); ++a)
    for (std::size_t b = a + 1; b < removed.size(); ++b)
      if ((removed[a] - removed[b]).norm() <= 2 * o.hole_radius) group[std::size_t(root(int(a)))] = root(int(b));
  std::set<int> groups;
  for (std::size_t k = 0; k < removed.size(); ++k) groups.insert(root(int(k)));
  EXPECT_LE(groups.size(), 3u);
  EXPECT_TRUE(synth::analytic(o, 4)["area"].is_null());  // holes: no closed form claimed
  EXPECT_TRUE(synth::analytic_eigenvalues(o, 4).empty());
  o.holes = -1;
  expect_error([&] { synth::generate(o); }, Exit::usage, "--holes");
}

TEST(Synth, CapturesInPiecesACutDropoutsAndAnOccludersShadow) {
  synth::Options o;
  o.shape = synth::Shape::square;
  o.size = 0.4;
  o.n = 3000;
  o.cut = 0.12;
  const Cloud cut = synth::generate(o);
  // A gap of 12 cm across x (the slab at the middle of the sampled range), and no more.
  double left = -1, right = 1;
  for (Eigen::Index i = 0; i < cut.size(); ++i) {
    const double x = cut.points(i, 0);
    if (x < 0) left = std::max(left, x);
    else right = std::min(right, x);
  }
  EXPECT_GE(right - left, 0.12);
  EXPECT_LT(right - left, 0.125);
  EXPECT_EQ(pieces_at(cut.points, 0.1).count(), 2);
  EXPECT_EQ(pieces_at(cut.points, 0.13).count(), 1);
  EXPECT_TRUE(synth::analytic_eigenvalues(o, 5).empty());  // no longer the square's spectrum
  // Dropout bands: seeded, fewer points, the same again with the same seed.
  o.cut = 0;
  o.dropouts = 3;
  o.dropout_width = 0.02;
  const Cloud bands = synth::generate(o);
  EXPECT_LT(bands.size(), 3000);
  EXPECT_EQ(synth::generate(o).points, bands.points);
  // An occluder 10 cm above the middle, the camera looking down: its shadow (a disk of about its
  // radius below it) is empty, the rest kept.
  o.dropouts = 0;
  o.view = Eigen::Vector3d(0, 0, -1);
  o.occluder = Eigen::Vector4d(0, 0, 0.1, 0.05);
  const Cloud shadow = synth::generate(o);
  int under = 0, outside = 0;
  for (Eigen::Index i = 0; i < shadow.size(); ++i) {
    const double r = shadow.points.row(i).head<2>().norm();
    under += r < 0.05;
    outside += r >= 0.05;
  }
  EXPECT_EQ(under, 0);
  EXPECT_EQ(outside, shadow.size());
  o.view.reset();
  expect_error([&] { synth::generate(o); }, Exit::usage, "--occluder needs --view");
}

TEST(Synth, ABoxIsSixFacesWithTheirNormalsInProportionToTheirAreas) {
  synth::Options o;
  o.shape = synth::Shape::box;
  o.size = 0.1;
  o.height = 0.05;
  o.n = 8000;
  const Cloud c = synth::generate(o);
  int top = 0, side = 0;
  for (Eigen::Index i = 0; i < c.size(); ++i) {
    const Eigen::Vector3d p = c.points.row(i).transpose(), n = c.normals.row(i).transpose();
    // On a face, its normal the face's axis, pointing out.
    const Eigen::Vector3d half(0.05, 0.05, 0.025), centre(0, 0, 0.025);
    const Eigen::Vector3d q = (p - centre).cwiseQuotient(half);
    Eigen::Index axis = 0;
    q.cwiseAbs().maxCoeff(&axis);
    ASSERT_NEAR(std::abs(q[axis]), 1, 1e-12) << i;
    EXPECT_EQ(n, Eigen::Vector3d::Unit(axis) * (q[axis] > 0 ? 1.0 : -1.0)) << i;
    top += axis == 2 && q[2] > 0;
    side += axis == 0 && q[0] > 0;
  }
  // The top (0.01 m²) against one side (0.005 m²) of a total 0.04 m².
  EXPECT_NEAR(top / 8000.0, 0.25, 0.02);
  EXPECT_NEAR(side / 8000.0, 0.125, 0.015);
  EXPECT_NEAR(synth::area(o), 0.04, 1e-15);
  o.sampling = synth::Sampling::regular;
  EXPECT_NEAR(double(synth::generate(o).size()), 8000, 800);
}

namespace {

// Each undirected edge in exactly two triangles, each directed edge once (consistently wound),
// and V − E + F = 2: a closed oriented surface of genus 0.
void expect_closed_genus_zero(const Cloud& c) {
  std::map<std::pair<int, int>, int> directed;
  for (Eigen::Index f = 0; f < c.faces.rows(); ++f)
    for (int k = 0; k < 3; ++k) ++directed[{c.faces(f, k), c.faces(f, (k + 1) % 3)}];
  std::size_t undirected = 0;
  for (const auto& [e, count] : directed) {
    ASSERT_EQ(count, 1) << "edge " << e.first << "-" << e.second << " wound twice alike";
    ASSERT_EQ(directed.count({e.second, e.first}), 1u) << "edge " << e.first << "-" << e.second << " on one triangle only";
    undirected += e.first < e.second;
  }
  EXPECT_EQ(std::int64_t(c.size()) - std::int64_t(undirected) + std::int64_t(c.faces.rows()), 2);
}

double mesh_area(const Cloud& c) {
  double a = 0;
  for (Eigen::Index f = 0; f < c.faces.rows(); ++f) {
    const Eigen::Vector3d p0 = c.points.row(c.faces(f, 0)), p1 = c.points.row(c.faces(f, 1)), p2 = c.points.row(c.faces(f, 2));
    a += 0.5 * (p1 - p0).cross(p2 - p0).norm();
  }
  return a;
}

}  // namespace

TEST(Synth, AStepAndACanLieOnTheirFacesInProportionToTheirAreas) {
  synth::Options o;
  o.shape = synth::Shape::step;
  o.size = 0.12, o.height = 0.06, o.n = 10000;
  // 2 s² + 3.5 s h: the block's, less the lowered quarter's side and two half-sides, plus the riser.
  EXPECT_NEAR(synth::area(o), 2 * 0.0144 + 3.5 * 0.12 * 0.06, 1e-15);
  Cloud c = synth::generate(o);
  int riser = 0, lower = 0;
  for (Eigen::Index i = 0; i < c.size(); ++i) {
    const Eigen::Vector3d p = c.points.row(i).transpose(), n = c.normals.row(i).transpose();
    // Inside the block's bounds, and on the lowered half no higher than its top.
    ASSERT_LE(p.head<2>().cwiseAbs().maxCoeff(), 0.06 + 1e-15);
    if (p.x() > 1e-12) {
      ASSERT_LE(p.z(), 0.03 + 1e-15) << i;
    }
    riser += n.x() == 1 && std::abs(p.x()) < 1e-15;
    lower += n.z() == 1 && std::abs(p.z() - 0.03) < 1e-15;
  }
  const double total = synth::area(o);
  EXPECT_NEAR(riser / 10000.0, 0.12 * 0.03 / total, 0.01);
  EXPECT_NEAR(lower / 10000.0, 0.5 * 0.0144 / total, 0.015);
  o.shape = synth::Shape::can;
  o.radius = 0.04, o.height = 0.08;
  EXPECT_NEAR(synth::area(o), 2 * M_PI * 0.04 * 0.08 + 2 * M_PI * 0.0016, 1e-15);
  c = synth::generate(o);
  int caps = 0;
  for (Eigen::Index i = 0; i < c.size(); ++i) {
    const Eigen::Vector3d p = c.points.row(i).transpose(), n = c.normals.row(i).transpose();
    const bool cap = std::abs(n.z()) == 1;
    if (cap) {
      ASSERT_LE(p.head<2>().norm(), 0.04 + 1e-15);
      ASSERT_EQ(p.z(), n.z() > 0 ? 0.08 : 0.0);
    } else {
      ASSERT_NEAR(p.head<2>().norm(), 0.04, 1e-12);
      ASSERT_NEAR(n.dot(Eigen::Vector3d(p.x(), p.y(), 0).normalized()), 1, 1e-12);
    }
    caps += cap;
  }
  EXPECT_NEAR(caps / 10000.0, 2 * 0.0016 / (2 * 0.04 * 0.08 + 2 * 0.0016), 0.015);
}

TEST(Synth, TheSolidsMeshedAreClosedWithTheirAreaAndUnevenWhenAsked) {
  for (const synth::Shape s : {synth::Shape::box, synth::Shape::step, synth::Shape::can}) {
    synth::Options o;
    o.shape = s;
    o.size = 0.1, o.height = 0.06, o.radius = 0.04, o.n = 3000, o.mesh = true;
    SCOPED_TRACE(synth::shape_name(s));
    for (const double ratio : {1.0, 6.0}) {
      o.sampling = ratio > 1 ? synth::Sampling::uneven : synth::Sampling::uniform;
      o.uneven_ratio = ratio;
      const Cloud c = synth::generate(o);
      ASSERT_GT(c.faces.rows(), 0);
      EXPECT_NEAR(double(c.size()), 3000, 600);
      expect_closed_genus_zero(c);
      // Flat faces are exact; the can's round parts are chords (a few hundred segments round).
      EXPECT_NEAR(mesh_area(c), synth::area(o), (s == synth::Shape::can ? 2e-3 : 1e-12) * synth::area(o));
      // Triangles wound outward: each faces away from the solid's middle.
      const Eigen::Vector3d middle(0, 0, 0.03 * (s == synth::Shape::step ? 0.5 : 1.0));
      double smallest = 1, largest = 0;
      for (Eigen::Index f = 0; f < c.faces.rows(); ++f) {
        const Eigen::Vector3d p0 = c.points.row(c.faces(f, 0)), p1 = c.points.row(c.faces(f, 1)), p2 = c.points.row(c.faces(f, 2));
        const Eigen::Vector3d cross = (p1 - p0).cross(p2 - p0);
        if (s != synth::Shape::step) {
          ASSERT_GT(cross.dot((p0 + p1 + p2) / 3 - middle), 0) << f;
        }
        smallest = std::min(smallest, cross.norm()), largest = std::max(largest, cross.norm());
      }
      if (ratio == 1 && s != synth::Shape::can) {
        EXPECT_LT(largest / smallest, 1.5);
      }
      if (ratio > 1) {
        EXPECT_GT(largest / smallest, 20);
      }
    }
  }
  synth::Options o;
  o.shape = synth::Shape::sphere, o.mesh = true;
  expect_error([&] { synth::generate(o); }, Exit::usage, "only the solids box, step and can");
  o.shape = synth::Shape::box, o.view = Eigen::Vector3d(0, 0, -1);
  expect_error([&] { synth::generate(o); }, Exit::usage, "a mesh is the clean solid");
}

TEST(Synth, ARoundedBoxIsAtItsFilletRadiusFromItsInnerBoxAndAChannelHasAFloorAndTwoWalls) {
  synth::Options o;
  o.shape = synth::Shape::rounded;
  o.size = 0.12, o.height = 0.08, o.radius = 0.015, o.n = 20000;
  const double a = 0.12 - 0.03, c = 0.08 - 0.03, r = 0.015;
  // Faces, twelve quarter tubes (2πr(a+b+c) in all) and eight ball octants (4πr²).
  const double total = 2 * (a * a + 2 * a * c) + 2 * M_PI * r * (2 * a + c) + 4 * M_PI * r * r;
  EXPECT_NEAR(synth::area(o), total, 1e-14);
  for (auto sampling : {synth::Sampling::uniform, synth::Sampling::regular}) {
    o.sampling = sampling;
    const Cloud cl = synth::generate(o);
    int curved = 0;
    for (Eigen::Index i = 0; i < cl.size(); ++i) {
      const Eigen::Vector3d p = cl.points.row(i).transpose(), n = cl.normals.row(i).transpose();
      const Eigen::Vector3d lo(-a / 2, -a / 2, r), hi(a / 2, a / 2, r + c);
      const Eigen::Vector3d q = p.cwiseMax(lo).cwiseMin(hi), d = p - q;  // the inner box's nearest point
      ASSERT_NEAR(d.norm(), r, 1e-12) << i;
      ASSERT_NEAR(n.dot(d / r), 1, 1e-12) << i;  // the normal points out of the inner box
      curved += (d.array().abs() > 1e-12).count() >= 2;
    }
    const double share = (2 * M_PI * r * (2 * a + c) + 4 * M_PI * r * r) / total;
    EXPECT_NEAR(curved / double(cl.size()), share, sampling == synth::Sampling::regular ? 0.03 : 0.015);
  }
  o.radius = 0.05;  // larger than half the height
  expect_error([&] { synth::generate(o); }, Exit::usage, "--radius (the fillet's)");
  o = synth::Options{};
  o.shape = synth::Shape::channel;
  o.size = 0.3, o.width = 0.05, o.height = 0.1, o.n = 10000;
  EXPECT_NEAR(synth::area(o), 0.3 * (0.05 + 0.2), 1e-15);
  const Cloud ch = synth::generate(o);
  int floor = 0;
  for (Eigen::Index i = 0; i < ch.size(); ++i) {
    const Eigen::Vector3d p = ch.points.row(i).transpose(), n = ch.normals.row(i).transpose();
    ASSERT_LE(std::abs(p.y()), 0.15 + 1e-15);
    if (n.z() == 1) {
      ASSERT_EQ(p.z(), 0);
      ASSERT_LE(std::abs(p.x()), 0.025 + 1e-15);
      ++floor;
    } else {
      ASSERT_NEAR(std::abs(p.x()), 0.025, 1e-15) << i;
      ASSERT_EQ(n.x(), p.x() < 0 ? 1 : -1) << i;  // into the channel
      ASSERT_GE(p.z(), 0);
      ASSERT_LE(p.z(), 0.1 + 1e-15);
    }
  }
  EXPECT_NEAR(floor / 10000.0, 0.05 / 0.25, 0.015);
  o.mesh = true;
  expect_error([&] { synth::generate(o); }, Exit::usage, "only the solids box, step and can");
}
