// tec-track replay as a user meets it: a CSV log, a coverage run's lines, errors by row and column.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../unit/test_util.hpp"
#include "run.hpp"
#include "tec/io/h5.hpp"

using nlohmann::json;

namespace {

// A log of n samples at 1 kHz, the arm still at q, pressing with 2 N along the flange's z.
std::string csv_log(int n, int joints = 7) {
  std::ostringstream o;
  o << "t";
  for (int i = 1; i <= joints; ++i) o << ",q" << i;
  for (int i = 1; i <= joints; ++i) o << ",dq" << i;
  o << ",tx,ty,tz,fx,fy,fz,px,py,pz,nx,ny,nz\n";
  const double q[] = {0.3, -0.5, 0.2, -2.0, 0.1, 1.7, 0.4};
  for (int s = 0; s < n; ++s) {
    o << 0.001 * s;
    for (int i = 0; i < joints; ++i) o << "," << q[i];
    for (int i = 0; i < joints; ++i) o << ",0";
    o << ",0,0,0,0,0,2,0.5,0,0.3,0,0,1\n";
  }
  return o.str();
}

}  // namespace

TEST(CliTrack, ReplaysALogAgainstItsOwnLinesAndACoverageRun) {
  TempDir d;
  std::ofstream(d / "log.csv") << csv_log(50);
  const RunResult r = run_tool("tec-track", {"replay", "--log", d / "log.csv", "--line-by", "log", "--tool", "0,0,0.1",
                                             "-o", d / "out.h5", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["samples"], 50);
  EXPECT_EQ(j["joints"], 7);
  EXPECT_NEAR(j["force_error_n"]["max"].get<double>(), 3, 1e-9);
  EXPECT_GT(j["distance_error_m"]["max"].get<double>(), 0);
  const tec::h5::File f = tec::h5::File::open(d / "out.h5");
  for (const char* path : {"/track/t", "/track/q", "/track/tau", "/track/w_line", "/track/w_damping", "/track/w_force",
                           "/track/line_angle", "/track/line_distance", "/track/force_error", "/track/saturated"})
    EXPECT_TRUE(f.has(path)) << path;
  EXPECT_EQ(f.info("/track/tau").shape, (std::vector<std::uint64_t>{50, 7}));
  // The lines of a coverage run, by index.
  ASSERT_EQ(run_tool("tec-synth", {"-o", d / "s.ply", "-n", "800", "--target", "x"}).status, 0);
  ASSERT_EQ(run_tool("tec-laplace", {d / "s.ply", "-o", d / "l.h5", "--eigs", "20"}).status, 0);
  ASSERT_EQ(run_tool("tec-target", {d / "l.h5", "-o", d / "t.h5", "--red-full"}).status, 0);
  ASSERT_EQ(run_tool("tec-cover", {d / "t.h5", "--start", "0,0,0.05", "--steps", "60", "-o", d / "c.h5"}).status, 0);
  const RunResult rc = run_tool("tec-track", {"replay", "--log", d / "log.csv", "--cover", d / "c.h5", "--line-by", "index",
                                              "-o", d / "out2.h5", "--json"});
  ASSERT_EQ(rc.status, 0) << rc.err;
  const tec::h5::RowMatrixXd tp = tec::h5::File::open(d / "out2.h5").read_matrix("/track/target_point");
  std::vector<std::uint64_t> shape;
  const std::vector<double> proj = tec::h5::File::open(d / "c.h5").read_flat("/cover/projected", shape);
  for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(tp(7, k), proj[std::size_t(7 * 3 + k)]);
}

TEST(CliTrack, ClearErrorsNamingTheRowAndColumn) {
  TempDir d;
  std::string good = csv_log(5);
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(d / name) << text;
    return d / name;
  };
  const auto err = [&](const std::string& log) {
    const RunResult r = run_tool("tec-track", {"replay", "--log", log, "--line-by", "log", "-o", d / "o.h5"});
    EXPECT_EQ(r.status, 65) << r.err;
    return r.err;
  };
  std::string back = good;
  back.replace(back.find("\n0.002,"), 7, "\n0.0005,");
  EXPECT_NE(err(write("back.csv", back)).find("sample 2: time 5e-04 does not follow 0.001"), std::string::npos);
  std::string nan = good;
  nan.replace(nan.find(",0,0,0,0,0,2,"), 13, ",0,0,0,nan,0,2,");
  EXPECT_NE(err(write("nan.csv", nan)).find("row 2, column fx: 'nan' is not a finite number"), std::string::npos);
  std::string missing = good;
  missing.replace(missing.find(",fz"), 3, ",fw");
  EXPECT_NE(err(write("missing.csv", missing)).find("no column 'fz'"), std::string::npos);
  EXPECT_NE(err(write("six.csv", csv_log(5, 6))).find("6 joint columns (q1..q6) for a robot of 7 joints"), std::string::npos);
  EXPECT_EQ(run_tool("tec-track", {"replay", "--log", write("ok.csv", good), "-o", d / "o.h5"}).status, 64);  // no lines
  EXPECT_EQ(run_tool("tec-track", {}).status, 64);  // no subcommand
  EXPECT_FALSE(std::filesystem::exists(d / "o.h5"));
}

TEST(CliTrack, SimulatesAndItsLogReplaysToTheSameTorques) {
  TempDir d;
  ASSERT_EQ(cylinder_run(d.path().string(), 8), d / "c.h5");
  const RunResult sim = run_tool("tec-track", {"simulate", "--cover", d / "c.h5", "-o", d / "log.h5", "--json"});
  ASSERT_EQ(sim.status, 0) << sim.err;
  const json j = json::parse(sim.out);
  EXPECT_GE(j["force_within_15_percent"].get<double>(), 0.95);
  EXPECT_EQ(j["loss_of_contact_samples"], 0);
  const tec::h5::File f = tec::h5::File::open(d / "log.h5");
  for (const char* path : {"/track/t", "/track/q", "/track/dq", "/track/wrench_measured", "/track/tau_applied",
                           "/track/contact_point", "/track/contact_force", "/track/in_contact", "/track/contact_normal", "/track/axis_angle"})
    EXPECT_TRUE(f.has(path)) << path;
  const RunResult rep = run_tool("tec-track", {"replay", "--log", d / "log.h5", "--line-by", "log", "-o", d / "r.h5", "--json"});
  ASSERT_EQ(rep.status, 0) << rep.err;
  EXPECT_LT(json::parse(rep.out)["rms_difference_to_applied_nm"].get<double>(), 1e-9);
  // tec-eval on the simulated log: no contact lost, and the sponge's actual coverage.
  const RunResult ev = run_tool("tec-eval", {d / "c.h5", "--track", d / "log.h5", "--track-plot", d / "f.png", "--track-axis-plot",
                                             d / "a.svg", "--track-distance-plot", d / "dist.png", "--json"});
  ASSERT_EQ(ev.status, 0) << ev.err;
  const json e = json::parse(ev.out)["track"];
  EXPECT_EQ(e["loss_of_contact_episodes"], 0);
  EXPECT_GT(e["time_in_contact_s"].get<double>(), 8);
  EXPECT_GT(e["actual_coverage"]["epsilon_p"].get<double>(), 0);
  EXPECT_LT(e["actual_coverage"]["epsilon_p"].get<double>(), 1);
  // The shares agree with the simulator's own (same samples, same normals).
  for (const char* k : {"force_within_15_percent", "axis_within_3_degrees"})
    EXPECT_NEAR(e[k].get<double>(), j[k].get<double>(), 2e-3) << k;
  for (const char* plot : {"f.png", "a.svg", "dist.png"}) EXPECT_TRUE(std::filesystem::exists(d / plot)) << plot;
  const RunResult lone = run_tool("tec-eval", {d / "c.h5", "--track-axis-plot", d / "x.png"});
  EXPECT_EQ(lone.status, 64);
  EXPECT_NE(lone.err.find("need --track"), std::string::npos) << lone.err;
  EXPECT_EQ(run_tool("tec-eval", {d / "c.h5", "--track", d / "c.h5"}).status, 65);  // not a simulated log
}
