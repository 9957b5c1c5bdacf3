// tec-target as a user meets it: the paper's clouds, the pipeline, the closed loop, errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../unit/test_util.hpp"
#include "run.hpp"
#include "tec/io/atomic.hpp"
#include "tec/io/bytes.hpp"
#include "tec/io/cloud_io.hpp"
#include "tec/io/h5.hpp"

using nlohmann::json;

namespace {

json run_json(const std::string& tool, const std::vector<std::string>& args) {
  const RunResult r = run_tool(tool, args);
  EXPECT_EQ(r.status, 0) << r.err;
  return r.status == 0 ? json::parse(r.out) : json::object();
}

}  // namespace

TEST(CliTarget, PaperCloudsRedFullBeforeAndAfterTheVoxelFilter) {
  // The counts the issue gives: raw 193 and 1,456; after Open3D's 3 mm voxel filter the
  // authors keep 162 and 1,216 (a voxel counts when every point in it was red).
  const std::string data = TEC_SHARED_DATA;
  if (!std::ifstream(data + "/cup_X.ply")) GTEST_SKIP() << "../shared/data absent";
  TempDir d;
  const std::pair<const char*, std::pair<int, int>> cases[] = {{"cup_X", {193, 162}}, {"plate_shapes", {1456, 1216}}};
  for (const auto& [name, counts] : cases) {
    const std::string in = data + "/" + name + ".ply";
    EXPECT_EQ(run_json("tec-target", {in, "-o", d / "raw.h5", "--red-full", "--json"})["selected"], counts.first) << name;
    ASSERT_EQ(run_tool("tec-laplace", {in, "--voxel", "0.003", "-k", "40", "-o", d / "v.h5"}).status, 0);
    const json j = run_json("tec-target", {d / "v.h5", "-o", d / "t.h5", "--red-full", "--json"});
    EXPECT_EQ(j["selected"], counts.second) << name;
    const Eigen::VectorXd p = tec::h5::File::open(d / "t.h5").read_vector("/target/p");
    EXPECT_NEAR(p.sum(), 1.0, 1e-12);
    EXPECT_NEAR(p.maxCoeff(), 1.0 / counts.second, 1e-15);
  }
}

TEST(CliTarget, PipelineKeepsEverythingSmoothsAndIsDeterministic) {
  TempDir d;
  ASSERT_EQ(run_tool("tec-synth", {"-o", d / "s.ply", "-n", "1500", "--target", "x"}).status, 0);
  const RunResult lap = run_tool("tec-laplace", {d / "s.ply", "-o", "-", "--eigs", "30"});
  ASSERT_EQ(lap.status, 0) << lap.err;
  const RunResult a = run_tool("tec-target", {"-", "-o", "-", "--red-full", "--smooth", "50"}, lap.out);
  ASSERT_EQ(a.status, 0) << a.err;
  const RunResult b = run_tool("tec-target", {"-", "-o", "-", "--red-full", "--smooth", "50"}, lap.out);
  EXPECT_TRUE(a.out == b.out);  // byte-identical
  tec::io::write_file_atomic(d / "t.h5", a.out);
  const tec::h5::File f = tec::h5::File::open(d / "t.h5");
  for (const char* path : {"/points", "/colors", "/laplacian/C", "/eigs/vectors", "/target/p", "/target/raw"})
    EXPECT_TRUE(f.has(path)) << path;
  const Eigen::VectorXd p = f.read_vector("/target/p");
  const Eigen::VectorXd painted = f.read_vector("/fields/target");
  EXPECT_NEAR(p.sum(), 1, 1e-12);
  // Diffusion spreads the X: more points carry target, the painted ones still far more than
  // their share of the surface.
  EXPECT_GT((p.array() > 1e-6).count(), (painted.array() > 0).count());
  EXPECT_GT(p.dot(painted), 2 * painted.sum() / double(p.size()));
  EXPECT_EQ(tec::io::read_history(f).size(), 3u);  // synth, laplace, target
  // The viewing PLY: scalar_target and red where the target is largest.
  ASSERT_EQ(run_tool("tec-target", {d / "t.h5", "-o", d / "u.h5", "--field", "target", "--ply", d / "v.ply"}).status, 0);
  const tec::Cloud v = tec::io::read_cloud(d / "v.ply");
  ASSERT_NE(v.field("target"), nullptr);
  Eigen::Index top = 0;
  v.field("target")->values.maxCoeff(&top);
  EXPECT_EQ(int(v.colors(top, 0)), 255);
  EXPECT_EQ(int(v.colors(top, 1)), 0);
}

TEST(CliTarget, ClosedLoopFromANewCaptureAndFromARemainingField) {
  TempDir d;
  ASSERT_EQ(run_tool("tec-synth", {"-o", d / "s.ply", "-n", "3000", "--target", "x"}).status, 0);
  const json first = run_json("tec-target", {d / "s.ply", "-o", d / "t0.h5", "--red-full", "--json"});
  // The new capture: half of the marker (x < 0) wiped off.
  tec::Cloud c = tec::io::read_cloud(d / "s.ply");
  for (Eigen::Index i = 0; i < c.size(); ++i)
    if (c.points(i, 0) < 0) c.colors.row(i) << 160, 160, 160;
  tec::io::write_cloud(d / "now.ply", c);
  const json next = run_json("tec-target", {"--measured", d / "now.ply", "--reference", d / "t0.h5", "-o", d / "t1.h5",
                                            "--radius", "0.0005", "--json"});
  EXPECT_NEAR(next["mass"].get<double>() / first["mass"].get<double>(), 0.5, 0.1);
  EXPECT_EQ(next["sources"][0]["seen"], 3000);
  EXPECT_EQ(next["sources"][0]["previous_mass"], first["mass"]);
  // A simulated run's remaining dirt as the next target.
  {
    tec::h5::File f = tec::h5::File::create(d / "cover.h5");
    Eigen::VectorXd rem = Eigen::VectorXd::Zero(3000);
    rem.head(100).setConstant(0.25);
    f.write_vector("/cover/remaining", rem);
  }
  const json r = run_json("tec-target", {d / "t0.h5", "-o", d / "t2.h5", "--remaining", d / "cover.h5", "--json"});
  EXPECT_EQ(r["selected"], 100);
  EXPECT_DOUBLE_EQ(r["mass"].get<double>(), 25.0);
}

TEST(CliTarget, ClearErrorsAndNothingWritten) {
  TempDir d;
  ASSERT_EQ(run_tool("tec-synth", {"-o", d / "s.ply", "-n", "500"}).status, 0);  // no target painted
  const RunResult none = run_tool("tec-target", {d / "s.ply", "-o", d / "t.h5", "--red-full"});
  EXPECT_EQ(none.status, 65);
  EXPECT_EQ(none.err, "tec-target: error: " + (d / "s.ply") +
                          ": the target is zero everywhere, nothing to cover (--red-full selected 0 of 500 points)\n");
  std::ofstream(d / "mask.png") << "garbage";
  const RunResult img = run_tool("tec-target", {d / "s.ply", "-o", d / "t.h5", "--image", d / "mask.png", "--ortho", "0,0,-1",
                                                "--image-width", "0.1"});
  EXPECT_EQ(img.status, 65);
  EXPECT_EQ(img.err.rfind("tec-target: error: " + (d / "mask.png") + ": cannot read the image", 0), 0u) << img.err;
  // A pinhole camera that looks away from every point.
  std::ofstream pgm(d / "white.pgm", std::ios::binary);
  pgm << "P5\n4 4\n255\n" << std::string(16, char(255));
  pgm.close();
  const RunResult behind = run_tool("tec-target", {d / "s.ply", "-o", d / "t.h5", "--image", d / "white.pgm", "--pinhole",
                                                   "100,100,2,2", "--pose", "1,0,0,0,0,1,0,0,0,0,1,1"});
  EXPECT_EQ(behind.status, 65);
  EXPECT_NE(behind.err.find("sees none of the 500 points: all are behind it"), std::string::npos) << behind.err;
  std::ofstream(d / "col.txt") << "1\n2\n3\n";
  const RunResult count = run_tool("tec-target", {d / "s.ply", "-o", d / "t.h5", "--column", d / "col.txt:1"});
  EXPECT_EQ(count.status, 65);
  EXPECT_EQ(count.err, "tec-target: error: " + (d / "col.txt") + ": column 1 has 3 values for 500 points\n");
  EXPECT_EQ(run_tool("tec-target", {d / "s.ply", "-o", d / "t.h5"}).status, 64);  // no source
  EXPECT_EQ(run_tool("tec-target", {d / "s.ply", "-o", d / "t.h5", "--disk", "0,0,1"}).status, 64);
  EXPECT_EQ(run_tool("tec-target", {d / "s.ply", "-o", d / "t.h5", "--smooth", "10", "--disk", "0,0,0.05,0.01"}).status, 65);
  EXPECT_EQ(d.files(), (std::vector<std::string>{"col.txt", "mask.png", "s.ply", "white.pgm"}));
}

TEST(CliTarget, ColourRulesAndADatasetGiveTheSameTargetAsThePaintedField) {
  // tec-synth paints its X pure red on grey: an RGB tolerance, an HSV range and the painted
  // field itself as a dataset all select exactly the painted points.
  TempDir d;
  ASSERT_EQ(run_tool("tec-synth", {"-o", d / "s.ply", "-n", "1500", "--target", "x"}).status, 0);
  ASSERT_EQ(run_tool("tec-laplace", {d / "s.ply", "-o", d / "l.h5"}).status, 0);
  const Eigen::VectorXd painted = tec::h5::File::open(d / "l.h5").read_vector("/fields/target");
  ASSERT_GT((painted.array() > 0).count(), 10);
  const auto raw_of = [&](const std::vector<std::string>& source) {
    std::vector<std::string> args{d / "l.h5", "-o", d / "t.h5"};
    args.insert(args.end(), source.begin(), source.end());
    const RunResult r = run_tool("tec-target", args);
    EXPECT_EQ(r.status, 0) << r.err;
    return r.status == 0 ? Eigen::VectorXd(tec::h5::File::open(d / "t.h5").read_vector("/target/raw")) : Eigen::VectorXd();
  };
  const Eigen::VectorXd rgb = raw_of({"--color", "255,0,0", "--tolerance", "20"});
  const Eigen::VectorXd hsv = raw_of({"--hsv", "350:10,0.8:1,0.8:1"});
  const Eigen::VectorXd set = raw_of({"--dataset", std::string(d / "l.h5") + ":/fields/target"});
  for (const Eigen::VectorXd* v : {&rgb, &hsv, &set}) {
    ASSERT_EQ(v->size(), painted.size());
    for (Eigen::Index i = 0; i < painted.size(); ++i) ASSERT_EQ((*v)[i] > 0, painted[i] > 0) << i;
  }
  EXPECT_LT((set - painted).cwiseAbs().maxCoeff(), 1e-12);  // the values themselves, not a mask
  // A soft colour rule weighs by distance: the painted points still carry the most.
  const Eigen::VectorXd soft = raw_of({"--color", "255,0,0", "--soft", "40"});
  ASSERT_EQ(soft.size(), painted.size());
  EXPECT_GT(soft.minCoeff(), -1e-15);
  double least_painted = INFINITY, most_other = 0;
  for (Eigen::Index i = 0; i < painted.size(); ++i) {
    if (painted[i] > 0) least_painted = std::min(least_painted, soft[i]);
    else most_other = std::max(most_other, soft[i]);
  }
  EXPECT_GT(least_painted, most_other);
  // Errors name the source and leave nothing.
  std::filesystem::remove(d / "t.h5");
  const RunResult missing = run_tool("tec-target", {d / "l.h5", "-o", d / "t.h5", "--dataset", std::string(d / "l.h5") + ":/fields/nope"});
  EXPECT_EQ(missing.status, 65);
  EXPECT_NE(missing.err.find("/fields/nope"), std::string::npos) << missing.err;
  const RunResult bad = run_tool("tec-target", {d / "l.h5", "-o", d / "t.h5", "--hsv", "350:10,0.8"});
  EXPECT_EQ(bad.status, 64) << bad.err;
  EXPECT_NE(bad.err.find("--hsv"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(d / "t.h5"));
}

// --disk, --gaussian, --combine, --weights and --threshold as a user combines them, on a flat
// square, where distances along the surface are the plane's (up to the graph's detours: the
// graph distance, whose bounds are known, is asked for).
TEST(CliTarget, DisksAndGaussiansCombineByMaxOrWeightedSumAndThreshold) {
  TempDir d;
  ASSERT_EQ(run_tool("tec-synth", {"-o", d / "s.ply", "--shape", "square", "-n", "2500", "--sampling", "regular"}).status, 0);
  const auto raw = [&](const std::vector<std::string>& extra) {
    std::vector<std::string> args = {d / "s.ply", "-o", d / "t.h5", "-q", "--distance", "graph"};
    args.insert(args.end(), extra.begin(), extra.end());
    const RunResult r = run_tool("tec-target", args);
    EXPECT_EQ(r.status, 0) << r.err;
    const tec::h5::File f = tec::h5::File::open(d / "t.h5");
    return std::make_pair(f.read_vector("/target/raw"), f.read_vector("/target/p"));
  };
  const tec::Cloud c = tec::io::read_cloud(d / "s.ply");
  const auto dist = [&](Eigen::Index i, double x, double y) { return std::hypot(c.points(i, 0) - x, c.points(i, 1) - y); };
  const std::vector<std::string> two = {"--disk", "-0.01,0,0,0.02", "--disk", "0.01,0,0,0.02"};
  std::vector<std::string> sum = two, max = two, weighted = two, cut = two;
  max.insert(max.end(), {"--combine", "max"});
  weighted.insert(weighted.end(), {"--weights", "1,0.5"});
  cut.insert(cut.end(), {"--weights", "1,0.5", "--threshold", "1.2"});
  const Eigen::VectorXd s = raw(sum).first, m = raw(max).first, w = raw(weighted).first;
  const auto [t, tp] = raw(cut);
  int overlap = 0;
  for (Eigen::Index i = 0; i < c.size(); ++i) {
    // The disks are geodesic (along the neighbour graph from the centre's nearest point, within
    // ~15 % of the straight line here): a point is surely in within 0.85 R, surely out beyond 1.15 R.
    const double da = dist(i, -0.01, 0), db = dist(i, 0.01, 0);
    const auto unsure = [](double x) { return x > 0.85 * 0.02 && x < 1.15 * 0.02; };
    if (unsure(da) || unsure(db)) continue;
    const bool a = da <= 0.02, b = db <= 0.02;
    overlap += a && b;
    EXPECT_DOUBLE_EQ(s[i], double(a) + double(b)) << i;
    EXPECT_DOUBLE_EQ(m[i], double(a || b)) << i;
    EXPECT_DOUBLE_EQ(w[i], double(a) + 0.5 * double(b)) << i;
    EXPECT_DOUBLE_EQ(t[i], a && b ? 1.5 : 0.0) << i;  // below 1.2: dropped
  }
  EXPECT_GT(overlap, 10);  // the 4 mm grid puts 16 points surely in both
  EXPECT_NEAR(tp.sum(), 1, 1e-12);
  // A Gaussian of graph distance: 1 at its centre's point, exp(−d²/2σ²) with d along the
  // neighbour graph, never shorter than the straight line (and on a regular grid at most 10 %
  // longer).
  const auto [g, gp] = raw({"--gaussian", "0.003,-0.002,0,0.01"});
  Eigen::Index centre = 0;
  for (Eigen::Index i = 0; i < c.size(); ++i)
    if (dist(i, 0.003, -0.002) < dist(centre, 0.003, -0.002)) centre = i;
  EXPECT_DOUBLE_EQ(g[centre], 1.0);
  for (Eigen::Index i = 0; i < c.size(); ++i) {
    const double e = dist(i, c.points(centre, 0), c.points(centre, 1));
    if (e > 0.02) continue;
    EXPECT_LE(g[i], std::exp(-e * e / 2e-4) + 1e-12) << i;
    EXPECT_GE(g[i], std::exp(-1.21 * e * e / 2e-4) - 1e-12) << i;
  }
}

// Issue 33: a disk's radius and centre checked against the cloud both ways.
TEST(CliTarget, ADiskInTheWrongUnitOrOffTheSurfaceIsCalledOut) {
  TempDir d;
  ASSERT_EQ(run_tool("tec-synth", {"-o", d / "s.ply", "--shape", "square", "-n", "2500", "--sampling", "regular"}).status, 0);
  const std::string in = d / "s.ply";  // 10 cm square, points 2 mm apart, in z = 0
  const RunResult mm = run_tool("tec-target", {in, "--disk", "0,0,0,20", "-o", d / "t.h5"});
  EXPECT_EQ(mm.status, 64);
  EXPECT_NE(mm.err.find("error: " + in + ": --disk radius 20 m is more than the whole cloud"), std::string::npos) << mm.err;
  EXPECT_NE(mm.err.find("20 mm is --disk radius 0.02"), std::string::npos) << mm.err;
  const RunResult frame = run_tool("tec-target", {in, "--disk", "0,0,40,0.02", "-o", d / "t.h5"});
  EXPECT_EQ(frame.status, 64);
  EXPECT_NE(frame.err.find("--disk centre lies 40 m from the nearest point of the cloud, farther than the cloud is across"),
            std::string::npos) << frame.err;
  EXPECT_EQ(d.files(), (std::vector<std::string>{"s.ply"}));
  const RunResult above = run_tool("tec-target", {in, "--disk", "0,0,0.03,0.02", "-o", d / "t.h5", "--json"});
  ASSERT_EQ(above.status, 0) << above.err;
  EXPECT_EQ(above.err.rfind("tec-target: warning: " + in + ": --disk centre lies 0.03", 0), 0u) << above.err;
  EXPECT_NE(above.err.find(" mm) from the nearest point of the cloud: measured from there\n"), std::string::npos) << above.err;
  EXPECT_EQ(json::parse(above.out)["warnings"].size(), 1u);
  EXPECT_EQ(run_tool("tec-target", {in, "--disk", "0,0,0.002,0.02", "-o", d / "u.h5"}).err, "");  // a spacing above: fine
}

// Issue 34: disks by the heat method's distance follow the surface more closely than by the
// neighbour graph's shortest paths (which zig-zag, so measure long): on a sphere the heat disk
// disagrees with the analytic geodesic disk on fewer points.
TEST(CliTarget, HeatDistanceDisksMatchTheGeodesicDiskBetterThanGraphDistance) {
  TempDir d;
  ASSERT_EQ(run_tool("tec-synth", {"-o", d / "s.ply", "-n", "10000", "-q"}).status, 0);
  std::map<std::string, long> mismatch;
  for (const std::string how : {"graph", "heat"}) {
    const RunResult r = run_tool("tec-target", {d / "s.ply", "--disk", "0,0,0.05,0.03", "--distance", how, "-o", d / (how + ".h5"), "-q"});
    ASSERT_EQ(r.status, 0) << r.err;
    const tec::h5::File f = tec::h5::File::open(d / (how + ".h5"));
    const Eigen::MatrixXd P = f.read_matrix("/points");
    const Eigen::VectorXd p = f.read_vector("/target/p");
    Eigen::Index top = 0;
    P.col(2).maxCoeff(&top);
    const Eigen::Vector3d s = P.row(top).transpose();
    long wrong = 0;
    for (Eigen::Index i = 0; i < P.rows(); ++i) {
      const Eigen::Vector3d q = P.row(i).transpose();
      const double g = 0.05 * std::acos(std::clamp(q.dot(s) / (q.norm() * s.norm()), -1.0, 1.0));
      wrong += (g <= 0.03) != (p[i] > 0);
    }
    mismatch[how] = wrong;
  }
  EXPECT_LT(mismatch["heat"], mismatch["graph"]);
  EXPECT_LT(mismatch["heat"], 40);  // of some 800 inside
  const RunResult bad = run_tool("tec-target", {d / "s.ply", "--disk", "0,0,0.05,0.03", "--distance", "air", "-o", d / "x.h5"});
  EXPECT_EQ(bad.status, 64);
  EXPECT_NE(bad.err.find("--distance must be graph or heat, not 'air'"), std::string::npos) << bad.err;
}
