// tec-track reach as a user meets it: a part in front of each shipped arm, its fields and
// summary, a pose that puts everything out of reach, a URDF with no collision geometry, errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <nlohmann/json.hpp>

#include "../unit/test_util.hpp"
#include "run.hpp"
#include "tec/io/bytes.hpp"
#include "tec/io/cloud_io.hpp"
#include "tec/io/h5.hpp"

using nlohmann::json;

namespace {

// A 30 cm plate of 900 points with a disk target (tec-synth, tec-target: /target/p).
std::string plate(const TempDir& d) {
  EXPECT_EQ(run_tool("tec-synth", {"-o", d / "p.ply", "--shape", "square", "--size", "0.3", "-n", "900", "-q"}).status, 0);
  EXPECT_EQ(run_tool("tec-target", {d / "p.ply", "--disk", "0.1,0,0,0.04", "--distance", "graph", "-o", d / "t.h5", "-q"}).status, 0);
  return d / "t.h5";
}

}  // namespace

TEST(CliReach, APlateInFrontOfEachArmIsInReachWithItsFieldsAndSummary) {
  TempDir d;
  const std::string t = plate(d);
  for (const std::string arm : {"panda", "ur5e"}) {
    SCOPED_TRACE(arm);
    const RunResult r = run_tool("tec-track", {"reach", t, "--arm", arm, "-o", d / (arm + ".h5"), "--json"});
    ASSERT_EQ(r.status, 0) << r.err;
    const json s = json::parse(r.out);
    EXPECT_EQ(s["points"], 900);
    EXPECT_GT(s["reachable_share"].get<double>(), 0.99);  // in front of the arm, at 0.5 m
    EXPECT_GT(s["target_mass_reachable"].get<double>(), 0.99);
    const tec::Cloud c = tec::io::read_cloud(d / (arm + ".h5"));
    ASSERT_NE(c.field("reachable"), nullptr);
    ASSERT_NE(c.field("reach_tilt"), nullptr);
    EXPECT_EQ(c.field("reachable")->values.sum(), s["reachable"].get<double>());
    // Tilts within the tolerance, margins at least the margin, where reachable.
    for (Eigen::Index i = 0; i < c.size(); ++i) {
      if (!(c.field("reachable")->values[i] > 0)) continue;
      ASSERT_LE(c.field("reach_tilt")->values[i], 30 * M_PI / 180 + 0.004);
      ASSERT_GE(c.field("reach_margin")->values[i], 0.05 - 1e-12);
    }
    EXPECT_NE(r.done.find(arm + ".h5: 900 of 900 points in reach (100 %), 100 % of the target's mass"), std::string::npos) << r.done;
  }
}

// Everything out of reach is a result (0 %), with the reason counted, not an error; the same
// inputs and seed give the same bytes.
TEST(CliReach, APoseOutOfReachIsAResultAndRunsRepeatByteForByte) {
  TempDir d;
  const std::string t = plate(d);
  const RunResult far = run_tool("tec-track", {"reach", t, "--object-pose", "3,0,0", "-o", d / "far.ply", "--json", "-q"});
  ASSERT_EQ(far.status, 0) << far.err;
  const json s = json::parse(far.out);
  EXPECT_EQ(s["reachable"], 0);
  EXPECT_EQ(s["unreachable"]["no_ik"], 900);
  EXPECT_EQ(s["target_mass_reachable"], 0.0);
  for (const std::string dir : {"a", "b"}) {  // the same command line in two folders (a file's history names its output)
    std::filesystem::create_directory(d / dir);
    ASSERT_EQ(run_tool("tec-track", {"reach", t, "-o", "r.ply", "-q"}, "", d / dir).status, 0);
  }
  EXPECT_TRUE(tec::io::read_text(d / "a/r.ply", "") == tec::io::read_text(d / "b/r.ply", ""));
}

// A URDF without collision geometry still sweeps, with a warning that says what is not checked;
// a cloud without normals gets them estimated, with a warning; bad options exit 64 and leave
// nothing.
TEST(CliReach, MissingCollisionGeometryAndNormalsAreWarnedAndBadOptionsRefused) {
  TempDir d;
  const std::string t = plate(d);
  std::string urdf = tec::io::read_text(std::string(TEC_SHARE) + "/robots/panda.urdf", "");
  for (std::size_t a; (a = urdf.find("<collision>")) != std::string::npos;) urdf.erase(a, urdf.find("</collision>", a) + 12 - a);
  std::ofstream(d / "bare.urdf") << urdf;
  const RunResult bare = run_tool("tec-track", {"reach", t, "--robot", d / "bare.urdf", "-o", d / "r.ply"});
  ASSERT_EQ(bare.status, 0) << bare.err;
  EXPECT_NE(bare.err.find("no collision geometry: the arm's links are not checked against the cloud or the table"), std::string::npos)
      << bare.err;
  {
    std::ofstream xyz(d / "xyz.xyz");  // a 30 cm plate, points only
    for (int i = 0; i < 20; ++i)
      for (int j = 0; j < 20; ++j) xyz << 0.015 * i - 0.15 << " " << 0.015 * j - 0.15 << " 0\n";
  }
  const RunResult xyz = run_tool("tec-track", {"reach", d / "xyz.xyz", "-o", d / "x.ply", "--json"});
  ASSERT_EQ(xyz.status, 0) << xyz.err;
  EXPECT_NE(xyz.err.find("has no normals: estimated"), std::string::npos) << xyz.err;
  EXPECT_GT(json::parse(xyz.out)["reachable_share"].get<double>(), 0.99);  // normals up: the plate faces the arm
  const RunResult arm = run_tool("tec-track", {"reach", t, "--arm", "kuka", "-o", d / "k.ply"});
  EXPECT_EQ(arm.status, 64);
  EXPECT_NE(arm.err.find("--arm must be panda or ur5e, not 'kuka'"), std::string::npos) << arm.err;
  const RunResult tilt = run_tool("tec-track", {"reach", t, "--tilt", "95", "-o", d / "k.ply"});
  EXPECT_EQ(tilt.status, 64);
  EXPECT_NE(tilt.err.find("--tilt must be in [0, 90) degrees"), std::string::npos) << tilt.err;
  EXPECT_FALSE(std::filesystem::exists(d / "k.ply"));
}

// tec-target --reach keeps the target where the arm reaches and says what that leaves out: the
// share of the mass and the ε a run would end at if it covered all it can reach; tec-cover's
// summary carries both. A reach map of another cloud is refused.
TEST(CliReach, ATargetMaskedByReachSaysWhatItLeavesOutAndCoverCarriesIt) {
  TempDir d;
  ASSERT_EQ(run_tool("tec-synth", {"-o", d / "s.ply", "--shape", "square", "--size", "0.6", "-n", "1600", "-q"}).status, 0);
  ASSERT_EQ(run_tool("tec-laplace", {d / "s.ply", "--eigs", "30", "-o", d / "l.h5", "-q"}).status, 0);
  // 1 m away its near half is in reach, its far half not; a disk on each half.
  // One restart per point: the mask is read from the map this run writes, whatever it holds,
  // and the far half's points (each tries every restart) cost 100 times more under ASan.
  ASSERT_EQ(run_tool("tec-track", {"reach", d / "l.h5", "--object-pose", "0.85,0,0.1", "--restarts", "1", "-o", d / "r.h5", "-q"}).status, 0);
  const RunResult t = run_tool("tec-target", {d / "l.h5", "--disk", "-0.2,0,0,0.08", "--disk", "0.2,0,0,0.08", "--distance", "graph",
                                              "--reach", d / "r.h5", "-o", d / "t.h5", "--json"});
  ASSERT_EQ(t.status, 0) << t.err;
  const json s = json::parse(t.out);
  const tec::Cloud r = tec::io::read_cloud(d / "r.h5");
  const RunResult whole = run_tool("tec-target", {d / "l.h5", "--disk", "-0.2,0,0,0.08", "--disk", "0.2,0,0,0.08", "--distance", "graph",
                                                  "-o", d / "w.h5", "-q"});
  ASSERT_EQ(whole.status, 0);
  const Eigen::VectorXd raw = tec::h5::File::open(d / "w.h5").read_vector("/target/raw");
  const Eigen::VectorXd p = tec::h5::File::open(d / "t.h5").read_vector("/target/p");
  double out = 0, out2 = 0;
  for (Eigen::Index i = 0; i < raw.size(); ++i) {
    if (r.field("reachable")->values[i] > 0) continue;
    out += raw[i], out2 += raw[i] * raw[i];
    ASSERT_EQ(p[i], 0.0) << i;  // nothing out of reach in the target
  }
  EXPECT_GT(out / raw.sum(), 0.3);  // one disk of two, about
  EXPECT_LT(out / raw.sum(), 0.7);
  EXPECT_NEAR(s["reach"]["target_mass_left_out"].get<double>(), out / raw.sum(), 1e-12);
  EXPECT_NEAR(s["reach"]["epsilon_achievable"].get<double>(), std::sqrt(out2) / raw.sum(), 1e-12);
  EXPECT_NE(t.done.find("% of its mass out of reach left out)"), std::string::npos) << t.done;
  const RunResult c = run_tool("tec-cover", {d / "t.h5", "--start", "-0.2,0,0", "--steps", "50", "-o", d / "c.h5", "--json", "-q"});
  ASSERT_EQ(c.status, 0) << c.err;
  EXPECT_EQ(json::parse(c.out)["reach"],
            json({{"target_mass_left_out", s["reach"]["target_mass_left_out"]}, {"epsilon_achievable", s["reach"]["epsilon_achievable"]}}));
  ASSERT_EQ(run_tool("tec-synth", {"-o", d / "o.ply", "-n", "500", "-q"}).status, 0);
  ASSERT_EQ(run_tool("tec-track", {"reach", d / "o.ply", "--restarts", "1", "-o", d / "o.h5", "-q"}).status, 0);
  const RunResult other = run_tool("tec-target", {d / "l.h5", "--disk", "0,0,0,0.1", "--reach", d / "o.h5", "-o", d / "x.h5"});
  EXPECT_EQ(other.status, 65);
  EXPECT_NE(other.err.find("--reach: 500 points for the 1600 of"), std::string::npos) << other.err;
  EXPECT_FALSE(std::filesystem::exists(d / "x.h5"));
}

// tec-track place: a 1.6 m strip with a disk at each end, laid across in front of the arm: no
// pose of the grid reaches both ends, the best reaches one (about half the target's mass), and
// two setups reach all of it; every point's first setup is a field. Out-of-range options are
// refused.
TEST(CliReach, PlaceFindsTheBestPoseAndTheFewestSetupsForAStripLongerThanTheReach) {
  TempDir d;
  ASSERT_EQ(run_tool("tec-synth", {"-o", d / "s.ply", "--shape", "strip", "--size", "1.6", "--width", "0.1", "-n", "3000", "-q"}).status, 0);
  ASSERT_EQ(run_tool("tec-target", {d / "s.ply", "--disk=-0.75,0,0,0.05", "--disk=0.75,0,0,0.05", "--distance", "graph", "-o", d / "t.h5", "-q"}).status, 0);
  const RunResult r = run_tool("tec-track", {"place", d / "t.h5", "--object-pose", "0.5,0,0.05,0,0,1.5707963267948966", "--x", "0.5,0.5",
                                             "--y=-0.6,0.6", "--step", "0.3", "--yaws", "2", "-o", d / "p.h5", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const json s = json::parse(r.out);
  EXPECT_EQ(s["poses_tried"], 10);
  EXPECT_NEAR(s["best"]["share_all_points"].get<double>(), 0.5, 0.1);
  ASSERT_EQ(s["setups"].size(), 2u);
  EXPECT_GT(s["setups"][1]["share_all_points"].get<double>(), 0.99);
  EXPECT_EQ(s["setups"][0]["pose"], s["best"]["pose"]);
  const tec::Cloud c = tec::io::read_cloud(d / "p.h5");
  const Eigen::VectorXd p = tec::h5::File::open(d / "t.h5").read_vector("/target/p");
  double first = 0, second = 0;
  for (Eigen::Index i = 0; i < c.size(); ++i) {
    const double k = c.field("setup")->values[i];
    ASSERT_EQ(c.field("reachable_best")->values[i], k == 1 ? 1.0 : 0.0) << i;
    (k == 1 ? first : k == 2 ? second : first) += k > 0 ? p[i] : 0.0;
  }
  EXPECT_NEAR(first, s["best"]["share_all_points"].get<double>(), 1e-9);
  EXPECT_NEAR(first + second, s["setups"][1]["share_all_points"].get<double>(), 1e-9);
  EXPECT_NE(r.done.find("the best of 10 poses reaches "), std::string::npos) << r.done;
  EXPECT_NE(r.done.find(", 2 setups 100 %"), std::string::npos) << r.done;
  const RunResult bad = run_tool("tec-track", {"place", d / "t.h5", "--x", "0.8,0.3", "-o", d / "q.h5"});
  EXPECT_EQ(bad.status, 64);
  EXPECT_NE(bad.err.find("--x 0.8,0.3: want MIN,MAX with MIN <= MAX"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(d / "q.h5"));
}

// tec-track plan from a coverage run: /plan and the CSV hold the same samples, the run's timing
// kept (600 steps of 1 s), the tool on the path; a pose out of reach exits 65 naming why and
// leaves nothing; a bad --timing is a usage error.
TEST(CliReach, APlanFollowsACoverageRunInHdf5AndCsvAndRefusesWhatItCannotReach) {
  TempDir d;
  ASSERT_EQ(run_tool("tec-synth", {"-o", d / "s.ply", "--shape", "square", "--size", "0.2", "-n", "1500", "--target", "disk", "-q"}).status, 0);
  ASSERT_EQ(run_tool("tec-laplace", {d / "s.ply", "--eigs", "40", "-o", d / "l.h5", "-q"}).status, 0);
  ASSERT_EQ(run_tool("tec-target", {d / "l.h5", "--red-full", "-o", d / "t.h5", "-q"}).status, 0);
  ASSERT_EQ(run_tool("tec-cover", {d / "t.h5", "--start", "0,0,0", "--steps", "300", "-o", d / "c.h5", "-q"}).status, 0);
  for (const std::string arm : {"panda", "ur5e"}) {
    SCOPED_TRACE(arm);
    const RunResult r = run_tool("tec-track", {"plan", "--cover", d / "c.h5", "--arm", arm, "-o", d / "p.h5", "--csv", d / "p.csv", "--json"});
    ASSERT_EQ(r.status, 0) << r.err;
    const json s = json::parse(r.out);
    EXPECT_EQ(s["samples"], 320);
    EXPECT_EQ(s["segments"]["contact"], 300);
    EXPECT_EQ(s["slowdown"], 1.0);
    EXPECT_GT(s["duration_s"].get<double>(), 299);  // the run's 299 s between its first and last step, and the approach
    EXPECT_LT(s["worst_position_m"].get<double>(), 1e-4);
    const tec::h5::File f = tec::h5::File::open(d / "p.h5");
    const Eigen::VectorXd t = f.read_vector("/plan/t");
    const auto q = f.read_matrix("/plan/q");
    ASSERT_EQ(t.size(), 320);
    std::istringstream csv(tec::io::read_text(d / "p.csv", ""));
    std::string line;
    std::getline(csv, line);
    EXPECT_EQ(line.substr(0, 12), "t,q1,q2,q3,q");
    for (Eigen::Index k = 0; std::getline(csv, line); ++k) {
      std::istringstream row(line);
      std::string cell;
      std::getline(row, cell, ',');
      ASSERT_EQ(std::stod(cell), t[k]) << k;  // shortest round-trip digits: the same double
      std::getline(row, cell, ',');
      ASSERT_EQ(std::stod(cell), q(k, 0)) << k;
    }
    EXPECT_NE(r.done.find("320 samples over "), std::string::npos) << r.done;
  }
  const RunResult far = run_tool("tec-track", {"plan", "--cover", d / "c.h5", "--object-pose", "2,0,0", "-o", d / "far.h5"});
  EXPECT_EQ(far.status, 65);
  EXPECT_NE(far.err.find("no configuration within the joint limits less the margin puts the tool above the run's first point"),
            std::string::npos) << far.err;
  EXPECT_FALSE(std::filesystem::exists(d / "far.h5"));
  const RunResult bad = run_tool("tec-track", {"plan", "--cover", d / "c.h5", "--timing", "soon", "-o", d / "x.h5"});
  EXPECT_EQ(bad.status, 64);
  EXPECT_NE(bad.err.find("--timing must be run or fastest, not 'soon'"), std::string::npos) << bad.err;
}

// tec-eval's reach map: the run's cloud coloured by tec-track reach's field on a fixed 0–1 bar;
// without the map, or with another cloud's, one line and no figure.
TEST(CliReach, EvalRendersTheReachMapOfTheRunsOwnCloud) {
  TempDir d;
  ASSERT_EQ(run_tool("tec-synth", {"-o", d / "s.ply", "--shape", "square", "--size", "0.2", "-n", "1500", "--target", "disk", "-q"}).status, 0);
  ASSERT_EQ(run_tool("tec-laplace", {d / "s.ply", "--eigs", "40", "-o", d / "l.h5", "-q"}).status, 0);
  ASSERT_EQ(run_tool("tec-target", {d / "l.h5", "--red-full", "-o", d / "t.h5", "-q"}).status, 0);
  ASSERT_EQ(run_tool("tec-cover", {d / "t.h5", "--start", "0,0,0", "--steps", "50", "-o", d / "c.h5", "-q"}).status, 0);
  ASSERT_EQ(run_tool("tec-track", {"reach", d / "t.h5", "--object-pose", "0.8,0,0.05", "--restarts", "1", "-o", d / "r.h5", "-q"}).status, 0);
  const RunResult r = run_tool("tec-eval", {d / "c.h5", "--render", d / "map.png", "--color-by", "reach", "--reach", d / "r.h5", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(d / "map.png"));
  EXPECT_EQ(json::parse(r.out)["render"]["colormap"], "viridis");
  const RunResult none = run_tool("tec-eval", {d / "c.h5", "--render", d / "x.png", "--color-by", "reach"});
  EXPECT_EQ(none.status, 64);
  EXPECT_NE(none.err.find("--color-by reach needs --reach REACH.h5"), std::string::npos) << none.err;
  ASSERT_EQ(run_tool("tec-synth", {"-o", d / "other.ply", "--shape", "square", "-n", "400", "-q"}).status, 0);
  ASSERT_EQ(run_tool("tec-track", {"reach", d / "other.ply", "--restarts", "1", "-o", d / "o.h5", "-q"}).status, 0);
  const RunResult other = run_tool("tec-eval", {d / "c.h5", "--render", d / "y.png", "--color-by", "reach", "--reach", d / "o.h5"});
  EXPECT_EQ(other.status, 65);
  EXPECT_NE(other.err.find("o.h5: holds 400 points, the run's cloud 1500"), std::string::npos) << other.err;
  EXPECT_FALSE(std::filesystem::exists(d / "x.png"));
  EXPECT_FALSE(std::filesystem::exists(d / "y.png"));
}
