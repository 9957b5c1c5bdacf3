// tec-track replay as a user meets it: a CSV log, a coverage run's lines, errors by row and column.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../unit/test_util.hpp"
#include "run.hpp"
#include "tec/core/strings.hpp"
#include "tec/io/bytes.hpp"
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
  // The run's lines asked for, and no run given (by default the log's own lines serve).
  EXPECT_EQ(run_tool("tec-track", {"replay", "--log", write("ok.csv", good), "--line-by", "time", "-o", d / "o.h5"}).status, 64);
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
  // Issue 33: "accepted" false names each criterion that failed, with its figure and threshold;
  // the closing line gives the first.
  EXPECT_EQ(j["accepted"].get<bool>(), j["failed_criteria"].empty());
  std::size_t failing = 0;
  for (const auto& [share, says] : {std::pair<const char*, const char*>{"force_within_15_percent", "force within 15 % of the desired on "},
                                    {"axis_within_3_degrees", "tool axis within 3 degrees of the contact normal on "},
                                    {"contact_within_agent_radius", "contact within the agent radius of the agent on "}}) {
    if (j[share].get<double>() >= 0.95) continue;
    const std::string want = says + tec::format_significant(100 * j[share].get<double>(), 3) + " % of the samples following (needs 95 %)";
    EXPECT_EQ(j["failed_criteria"][failing++], want) << j.dump(1);
  }
  EXPECT_EQ(j["failed_criteria"].size(), failing) << j.dump(1);  // the counts are zero here (checked above for contact)
  EXPECT_NE(sim.done.find(j["accepted"].get<bool>() ? "samples, accepted, " : "samples, not accepted: " +
                          (j["failed_criteria"].empty() ? std::string() : j["failed_criteria"][0].get<std::string>())),
            std::string::npos) << sim.done;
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
  EXPECT_GT(e["achieved"]["epsilon_p"].get<double>(), 0);
  EXPECT_LT(e["achieved"]["epsilon_p"].get<double>(), 1);
  // The shares agree with the simulator's own (same samples, same normals).
  for (const char* k : {"force_within_15_percent", "axis_within_3_degrees"})
    EXPECT_NEAR(e[k].get<double>(), j[k].get<double>(), 2e-3) << k;
  for (const char* plot : {"f.png", "a.svg", "dist.png"}) EXPECT_TRUE(std::filesystem::exists(d / plot)) << plot;
  const RunResult lone = run_tool("tec-eval", {d / "c.h5", "--track-axis-plot", d / "x.png"});
  EXPECT_EQ(lone.status, 64);
  EXPECT_NE(lone.err.find("need --track"), std::string::npos) << lone.err;
  EXPECT_EQ(run_tool("tec-eval", {d / "c.h5", "--track", d / "c.h5"}).status, 65);  // not a simulated log
}

// Issue 21: hostile logs and robot descriptions. Each is refused with one line naming the file
// (exit 65), leaves no temporary and no output, and a previous output stays as it was.
namespace {

// A /track log of T samples for 7 joints, with the target line; `edit` breaks it before it is closed.
void h5_log(const std::string& path, Eigen::Index T, const std::function<void(tec::h5::File&)>& edit = {}) {
  tec::h5::File f = tec::h5::File::create(path);
  Eigen::VectorXd t(T);
  for (Eigen::Index s = 0; s < T; ++s) t[s] = 0.001 * double(s);
  f.write_vector("/track/t", t);
  tec::h5::RowMatrixXd q(T, 7), w = tec::h5::RowMatrixXd::Zero(T, 6), lp(T, 3), ln(T, 3);
  for (Eigen::Index s = 0; s < T; ++s) {
    q.row(s) << 0.3, -0.5, 0.2, -2.0, 0.1, 1.7, 0.4;
    w(s, 5) = 2;
    lp.row(s) << 0.5, 0, 0.3;
    ln.row(s) << 0, 0, 1;
  }
  f.write_matrix("/track/q", q);
  f.write_matrix("/track/dq", tec::h5::RowMatrixXd::Zero(T, 7));
  f.write_matrix("/track/wrench_measured", w);
  f.write_matrix("/track/line_point", lp);
  f.write_matrix("/track/line_normal", ln);
  if (edit) edit(f);
  f.close();
}

// Coverage lines of one agent for `steps` steps (all that replay reads of a tec-cover run).
void cover_lines(const std::string& path, int steps) {
  tec::h5::File f = tec::h5::File::create(path);
  {
    tec::h5::Series p(f, "/cover/projected", {1, 3}), n(f, "/cover/normal", {1, 3});
    for (int k = 0; k < steps; ++k) {
      const double pt[3] = {0.5 + 0.001 * k, 0, 0.3}, nm[3] = {0, 0, 1};
      p.append(pt);
      n.append(nm);
    }
    p.flush();
    n.flush();
  }
  f.close();
}

// No file but these (no output, no "*.tmp.*").
void expect_only(const TempDir& d, std::vector<std::string> names) {
  std::sort(names.begin(), names.end());
  EXPECT_EQ(d.files(), names);
}

// Runs under `timeout`: a regression to an endless loop fails the test instead of hanging it.
// Two minutes: a 40-step simulation takes 2 s in a release build and over 20 s under the
// sanitizers (CI's sanitizer stage timed out at 20 s).
RunResult track(const std::vector<std::string>& args) {
  std::vector<std::string> a = {"120", tool_path("tec-track")};
  a.insert(a.end(), args.begin(), args.end());
  return run_tool("/usr/bin/timeout", a);
}

}  // namespace

TEST(CliTrack, RefusesAnHdf5LogWithoutSamplesLikeAHeaderOnlyCsv) {
  TempDir d;
  cover_lines(d / "run.h5", 10);
  h5_log(d / "log.h5", 0);
  std::ofstream(d / "out.h5") << "previous";
  const RunResult r = track({"replay", "--cover", d / "run.h5", "--log", d / "log.h5", "-o", d / "out.h5"});
  EXPECT_EQ(r.status, 65) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("tec-track: error: " + d / "log.h5" + ": the log has no samples"), std::string::npos) << r.err;
  EXPECT_EQ(tec::io::read_all(d / "out.h5"), "previous");
  // The CSV form, for comparison: the same exit, the same kind of line.
  std::ofstream(d / "log.csv") << csv_log(0);
  const RunResult c = track({"replay", "--cover", d / "run.h5", "--log", d / "log.csv", "-o", d / "out.h5"});
  EXPECT_EQ(c.status, 65) << c.err;
  EXPECT_NE(c.err.find(d / "log.csv" + ": the log has a header but no samples"), std::string::npos) << c.err;
  expect_only(d, {"run.h5", "log.h5", "log.csv", "out.h5"});
  EXPECT_EQ(tec::io::read_all(d / "out.h5"), "previous");
}

TEST(CliTrack, RefusesLogDatasetsOfMismatchedLengths) {
  TempDir d;
  cover_lines(d / "run.h5", 10);
  // One sample is a log: it replays.
  h5_log(d / "one.h5", 1);
  const RunResult one = track({"replay", "--cover", d / "run.h5", "--log", d / "one.h5", "-o", d / "one-out.h5", "--json"});
  ASSERT_EQ(one.status, 0) << one.err;
  EXPECT_EQ(json::parse(one.out)["samples"], 1);
  const std::pair<const char*, std::function<void(tec::h5::File&)>> cases[] = {
      {"/track/dq", [](tec::h5::File& f) { f.write_matrix("/track/dq", tec::h5::RowMatrixXd::Zero(4, 7)); }},
      {"/track/wrench_measured", [](tec::h5::File& f) { f.write_matrix("/track/wrench_measured", tec::h5::RowMatrixXd::Zero(0, 6)); }},
      {"/track/q", [](tec::h5::File& f) { f.write_matrix("/track/q", tec::h5::RowMatrixXd::Zero(6, 7)); }},
      {"/track/tau_applied", [](tec::h5::File& f) { f.write_matrix("/track/tau_applied", tec::h5::RowMatrixXd::Zero(5, 3)); }},
      {"/track/line_normal", [](tec::h5::File& f) { f.write_matrix("/track/line_normal", tec::h5::RowMatrixXd::Zero(1, 3)); }},
      {"/track/line_normal", [](tec::h5::File& f) { f.remove("/track/line_normal"); }},
  };
  std::ofstream(d / "out.h5") << "previous";
  for (const auto& [dataset, edit] : cases) {
    h5_log(d / "bad.h5", 5, edit);
    for (const char* by : {"index", "log"}) {
      const RunResult r = track({"replay", "--cover", d / "run.h5", "--line-by", by, "--log", d / "bad.h5", "-o", d / "out.h5"});
      EXPECT_EQ(r.status, 65) << dataset << ": " << r.err;
      EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
      EXPECT_NE(r.err.find(d / "bad.h5"), std::string::npos) << r.err;
      EXPECT_NE(r.err.find(dataset), std::string::npos) << r.err;
    }
  }
  // A coverage run without steps is refused too (the step index would be clamped into nothing).
  cover_lines(d / "empty-run.h5", 0);
  const RunResult e = track({"replay", "--cover", d / "empty-run.h5", "--log", d / "one.h5", "-o", d / "out.h5"});
  EXPECT_EQ(e.status, 65) << e.err;
  EXPECT_NE(e.err.find(d / "empty-run.h5" + ": /cover/projected has no steps"), std::string::npos) << e.err;
  expect_only(d, {"run.h5", "empty-run.h5", "one.h5", "one-out.h5", "bad.h5", "out.h5"});
  EXPECT_EQ(tec::io::read_all(d / "out.h5"), "previous");
}

TEST(CliTrack, RefusesAUrdfNestedTooDeep) {
  TempDir d;
  std::ofstream(d / "log.csv") << csv_log(5);
  std::string deep = "<?xml version=\"1.0\"?>\n<robot name=\"deep\">";
  // One element per line, as an editor or generator writes it (a single 1.3 MB line is
  // refused earlier, by the longest-line bound).
  for (int i = 0; i < 100000; ++i) deep += "<link>\n";
  for (int i = 0; i < 100000; ++i) deep += "</link>\n";
  deep += "</robot>\n";
  std::ofstream(d / "deep.urdf") << deep;
  std::ofstream(d / "out.h5") << "previous";
  const RunResult r = track({"replay", "--robot", d / "deep.urdf", "--log", d / "log.csv", "--line-by", "log", "-o", d / "out.h5"});
  EXPECT_EQ(r.status, 65) << r.err;
  EXPECT_EQ(r.err, "tec-track: error: " + d / "deep.urdf" + ": XML nested deeper than 256 levels\n");
  expect_only(d, {"log.csv", "deep.urdf", "out.h5"});
  EXPECT_EQ(tec::io::read_all(d / "out.h5"), "previous");
}

TEST(CliTrack, RefusesAUrdfWhoseJointsFormACycle) {
  TempDir d;
  std::ofstream(d / "log.csv") << csv_log(5);
  std::string urdf = tec::io::read_all(std::string(TEC_TESTDATA) + "/../share/tec/robots/panda.urdf");
  // panda_joint2 hangs panda_link2 under panda_link7: link2 … link7 are their own ancestors.
  const std::size_t j2 = urdf.find("name=\"panda_joint2\"");
  ASSERT_NE(j2, std::string::npos);
  const std::size_t parent = urdf.find("<parent link=\"panda_link1\"", j2);
  ASSERT_NE(parent, std::string::npos);
  urdf.replace(parent, std::string("<parent link=\"panda_link1\"").size(), "<parent link=\"panda_link7\"");
  std::ofstream(d / "cycle.urdf") << urdf;
  std::ofstream(d / "out.h5") << "previous";
  // The default chain runs through the cycle; a chain beside it (link0 to link1) is refused as well.
  for (const char* tip : {"panda_link8", "panda_link1"}) {
    const RunResult r = track({"replay", "--robot", d / "cycle.urdf", "--tip", tip, "--log", d / "log.csv", "--line-by", "log",
                               "-o", d / "out.h5"});
    EXPECT_EQ(r.status, 65) << tip << ": " << r.err;  // 124: timed out
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("tec-track: error: " + d / "cycle.urdf" + ": the joints form a cycle"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("'panda_joint2'"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("link 'panda_link"), std::string::npos) << r.err;
  }
  expect_only(d, {"log.csv", "cycle.urdf", "out.h5"});
  EXPECT_EQ(tec::io::read_all(d / "out.h5"), "previous");
}

// Issue 22, replay defect 1: a log stamped in nanoseconds (ROS) used to replay with exit 0 while
// the PID's integral saturated. The median period is checked; --time-unit converts.
TEST(CliTrack, NanosecondStampsAreRefusedUnlessTheUnitIsGiven) {
  TempDir d;
  const std::string seconds = csv_log(40);
  std::ofstream(d / "s.csv") << seconds;
  // The same log with t in ns since an epoch, as a ROS header stamp gives it.
  std::istringstream in(seconds);
  std::ostringstream ns;
  std::string line;
  std::getline(in, line);
  ns << line << "\n";
  for (int s = 0; std::getline(in, line); ++s) ns << (1734000000000000000LL + 1000000LL * s) << line.substr(line.find(',')) << "\n";
  std::ofstream(d / "ns.csv") << ns.str();
  const RunResult bad = track({"replay", "--log", d / "ns.csv", "--line-by", "log", "-o", d / "o.h5"});
  EXPECT_EQ(bad.status, 65) << bad.err;
  EXPECT_EQ(bad.err, "tec-track: error: " + d / "ns.csv" +
                         ": the median sample period is 999936 s, outside 1e-5 … 1 s: the times look like ns (--time-unit ns)\n");
  EXPECT_FALSE(std::filesystem::exists(d / "o.h5"));
  const RunResult a = track({"replay", "--log", d / "s.csv", "--line-by", "log", "-o", d / "a.h5", "--json"});
  const RunResult b = track({"replay", "--log", d / "ns.csv", "--line-by", "log", "--time-unit", "ns", "-o", d / "b.h5", "--json"});
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  const tec::h5::File fa = tec::h5::File::open(d / "a.h5"), fb = tec::h5::File::open(d / "b.h5");
  const Eigen::MatrixXd ta = fa.read_matrix("/track/tau"), tb = fb.read_matrix("/track/tau");
  EXPECT_LT((ta - tb).cwiseAbs().maxCoeff(), 1e-9);  // the epoch's digits subtracted exactly
  EXPECT_NEAR(json::parse(b.out)["duration_s"].get<double>(), 0.039, 1e-12);
  EXPECT_EQ(fb.read_vector("/track/t")[0], 0);  // seconds since the first sample
  EXPECT_EQ(json::parse(b.out)["settings"]["time_unit"], "ns");
  // Seconds at a period of 2 s are as implausible for a torque loop.
  std::ofstream(d / "slow.csv") << [&] {
    std::istringstream i2(seconds);
    std::ostringstream o;
    std::getline(i2, line);
    o << line << "\n";
    for (int s = 0; std::getline(i2, line); ++s) o << 2 * s << line.substr(line.find(',')) << "\n";
    return o.str();
  }();
  const RunResult slow = track({"replay", "--log", d / "slow.csv", "--line-by", "log", "-o", d / "o.h5"});
  EXPECT_EQ(slow.status, 65);
  EXPECT_NE(slow.err.find("the median sample period is 2 s, outside 1e-5 … 1 s: the times look like ms (--time-unit ms)"),
            std::string::npos)
      << slow.err;
}

// Issue 22, replay defect 2: a simulated log records where the object sat; replaying it against
// the coverage run (whose lines are in the cloud's frame) must put the lines there too.
TEST(CliTrack, ReplayPutsTheCoverageRunWhereTheLogSaysTheObjectWas) {
  TempDir d;
  ASSERT_EQ(cylinder_run(d.path().string(), 8), d / "c.h5");
  ASSERT_EQ(track({"simulate", "--cover", d / "c.h5", "-o", d / "log.h5"}).status, 0);
  const RunResult own = track({"replay", "--log", d / "log.h5", "--cover", d / "c.h5", "--line-by", "follow", "-o", d / "r.h5", "--json"});
  ASSERT_EQ(own.status, 0) << own.err;
  const json j = json::parse(own.out);
  EXPECT_EQ(j["settings"]["object_pose_from"], "log");
  EXPECT_LT(j["distance_error_m"]["rms"].get<double>(), 0.02) << j.dump();
  EXPECT_LT(j["saturation_share"].get<double>(), 0.05) << j.dump();
  // The run's cloud at the base origin instead: lines far from the arm (the old behaviour).
  const RunResult origin = track({"replay", "--log", d / "log.h5", "--cover", d / "c.h5", "--line-by", "follow", "--object-pose",
                                  "0,0,0", "-o", d / "r0.h5", "--json"});
  ASSERT_EQ(origin.status, 0) << origin.err;
  const json k = json::parse(origin.out);
  EXPECT_EQ(k["settings"]["object_pose_from"], "option");
  EXPECT_GT(k["distance_error_m"]["rms"].get<double>(), 0.1) << k.dump();
  // The pose given explicitly as the log's own gives the same torques.
  const tec::h5::File f = tec::h5::File::open(d / "r.h5");
  const std::string pose = j["settings"]["object_pose"];
  const RunResult given = track({"replay", "--log", d / "log.h5", "--cover", d / "c.h5", "--line-by", "follow", "--object-pose",
                                 pose, "-o", d / "r1.h5"});
  ASSERT_EQ(given.status, 0) << given.err;
  const tec::h5::File g = tec::h5::File::open(d / "r1.h5");
  EXPECT_LT((f.read_matrix("/track/tau") - g.read_matrix("/track/tau")).cwiseAbs().maxCoeff(), 1e-6);
  // A pose that is not a rigid motion is refused, naming the log.
  h5_log(d / "bad.h5", 5, [](tec::h5::File& h) { h.set_attr("/track", "object_pose", std::vector<double>(16, 2.0)); });
  const RunResult bad = track({"replay", "--log", d / "bad.h5", "--cover", d / "c.h5", "-o", d / "rb.h5"});
  EXPECT_EQ(bad.status, 65);
  EXPECT_EQ(bad.err, "tec-track: error: " + d / "bad.h5" +
                         ": /track attribute object_pose is not a rigid 4 × 4 matrix (16 numbers, column-major)\n");
}

// Issue 33: simulate → replay agree by default. A simulated log replays against its own lines
// (the torques it applied, to rounding); without its lines, the coverage run followed from when
// the log says following began, the lines' directions fitted as simulate fits them (the same
// torques); without that record, from its first contact plus --settle (close: the sensor sees
// the contact a few samples late). A log with no object pose, replayed against the run, warns
// three times, on stderr and in the summary.
TEST(CliTrack, SimulateThenReplayAgreeByDefault) {
  TempDir d;
  ASSERT_EQ(cylinder_run(d.path().string(), 30), d / "c.h5");
  ASSERT_EQ(track({"simulate", "--cover", d / "c.h5", "--steps", "30", "-o", d / "sim.h5"}).status, 0);
  const auto replay = [&](const std::string& log, std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"replay", "--log", log, "--cover", d / "c.h5", "-o", d / "r.h5", "--json"};
    args.insert(args.end(), extra.begin(), extra.end());
    const RunResult r = track(args);
    EXPECT_EQ(r.status, 0) << r.err;
    return std::make_pair(r.status == 0 ? json::parse(r.out) : json::object(), r.err);
  };
  const json own = replay(d / "sim.h5").first;
  EXPECT_EQ(own["alignment"]["line_by"], "log");
  EXPECT_LT(own["rms_difference_to_applied_nm"].get<double>(), 1e-9);
  EXPECT_EQ(own["warnings"].size(), 0u) << own["warnings"].dump();
  EXPECT_EQ(own["settings"]["tool"], "0,0,0.1");  // the offset simulate recorded, the same default as replay's
  // The same log without its lines, then without the record of when following began.
  const auto strip = [&](const std::string& from, const std::string& to, const std::vector<std::string>& datasets, const char* attr) {
    std::filesystem::copy_file(from, to);
    tec::h5::File f = tec::h5::File::open(to, true);
    for (const std::string& ds : datasets) f.remove(ds);
    if (attr) f.remove_attr("/track", attr);
  };
  strip(d / "sim.h5", d / "nolines.h5", {"/track/line_point", "/track/line_normal"}, nullptr);
  const json follow = replay(d / "nolines.h5").first;
  EXPECT_EQ(follow["alignment"]["line_by"], "follow");
  EXPECT_EQ(follow["alignment"]["following_from"], "the log (/track attribute following_from_s)");
  EXPECT_LT(follow["rms_difference_to_applied_nm"].get<double>(), 1e-9);
  strip(d / "nolines.h5", d / "norecord.h5", {}, "following_from_s");
  const json detected = replay(d / "norecord.h5").first;
  EXPECT_NE(detected["alignment"]["following_from"].get<std::string>().find("the first contact"), std::string::npos);
  EXPECT_LT(detected["rms_difference_to_applied_nm"].get<double>(), 0.05);
  // tec 0.1's default, the run from the log's first sample, misses the approach and settling.
  EXPECT_GT(replay(d / "norecord.h5", {"--line-by", "time"}).first["rms_difference_to_applied_nm"].get<double>(), 1.0);
  // No object pose: the run's cloud at the base origin, far from the arm.
  strip(d / "norecord.h5", d / "nopose.h5", {}, "object_pose");
  const auto [lost, err] = replay(d / "nopose.h5");
  ASSERT_EQ(lost["warnings"].size(), 3u) << lost.dump();
  EXPECT_NE(lost["warnings"][0].get<std::string>().find("from the target lines"), std::string::npos);
  EXPECT_NE(lost["warnings"][1].get<std::string>().find("torques are at their limits"), std::string::npos);
  EXPECT_NE(lost["warnings"][2].get<std::string>().find("no --object-pose and none in the log"), std::string::npos);
  EXPECT_NE(err.find("tec-track: warning: " + d / "nopose.h5" + ": no --object-pose"), std::string::npos) << err;
}

// Issue 33: the coverage the arm achieved, from its log: the tool point by forward kinematics,
// in contact while it presses. On a simulated run it is the plan's at the step the arm reached
// (not the run's last step); where the log loses contact it falls short of the plan, there; a
// log without the simulator's true contact (as tec-bag writes one) gives it too.
TEST(CliTrack, TheCoverageTheArmAchievedIsThePlansAndFallsWhereContactWasLost) {
  TempDir d;
  ASSERT_EQ(cylinder_run(d.path().string(), 60), d / "c.h5");
  ASSERT_EQ(track({"simulate", "--cover", d / "c.h5", "--steps", "40", "-o", d / "sim.h5"}).status, 0);
  const auto achieved = [&](const std::string& log) {
    const RunResult r = run_tool("tec-eval", {d / "c.h5", "--track", log, "--dose", "time", "--json"});
    EXPECT_EQ(r.status, 0) << r.err;
    return r.status == 0 ? json::parse(r.out)["track"]["achieved"] : json::object();
  };
  const json good = achieved(d / "sim.h5");
  EXPECT_GE(good["plan_step"].get<long>(), 37);  // the 40 steps simulated, not the run's 60
  EXPECT_LE(good["plan_step"].get<long>(), 39);
  EXPECT_NEAR(good["epsilon_p"].get<double>(), good["plan_epsilon_p"].get<double>(), 0.02) << good.dump();
  EXPECT_LT(good["total_variation_to_plan"].get<double>(), 0.15) << good.dump();
  // Contact lost for steps 15 to 25 of the following (the sensor reads nothing there).
  std::filesystem::copy_file(d / "sim.h5", d / "lost.h5");
  double follow = 0;
  {
    tec::h5::File f = tec::h5::File::open(d / "lost.h5", true);
    follow = f.attr("/track", "following_from_s").get<double>();
    const Eigen::VectorXd t = f.read_vector("/track/t");
    tec::h5::RowMatrixXd w = f.read_matrix("/track/wrench_measured");
    for (Eigen::Index s = 0; s < t.size(); ++s)
      if (t[s] >= follow + 15 && t[s] < follow + 25) w.row(s).setZero();
    f.remove("/track/wrench_measured");
    f.write_matrix("/track/wrench_measured", w);
    f.remove("/track/contact_force");  // as a recorded log: no true contact, only what the sensor read
  }
  const json lost = achieved(d / "lost.h5");
  EXPECT_NEAR(lost["time_in_contact_s"].get<double>(), good["time_in_contact_s"].get<double>() - 10, 0.1);
  EXPECT_GT(lost["total_variation_to_plan"].get<double>(), good["total_variation_to_plan"].get<double>()) << lost.dump();
  // Where the arm fell shortest of the plan lies on the stretch it missed (within r_a of the
  // agent's positions there; the path comes back near it, so the arm has some there), and by
  // more than the arm with contact fell short anywhere.
  std::vector<std::uint64_t> shape;
  const std::vector<double> x = tec::h5::File::open(d / "c.h5").read_flat("/cover/projected", shape);
  const auto off_missed = [&](const json& at) {
    double nearest = 1;
    for (std::size_t k = 15; k < 25; ++k)
      nearest = std::min(nearest, std::hypot(std::hypot(x[3 * k] - at[0].get<double>(), x[3 * k + 1] - at[1].get<double>()),
                                             x[3 * k + 2] - at[2].get<double>()));
    return nearest;
  };
  EXPECT_LT(off_missed(lost["shortest"]["at"]), 0.0075) << lost.dump();
  EXPECT_LT(lost["shortest"]["arm"].get<double>(), 0.65 * lost["shortest"]["plan"].get<double>()) << lost.dump();
  const auto shortfall = [](const json& a) { return a["shortest"]["plan"].get<double>() - a["shortest"]["arm"].get<double>(); };
  EXPECT_GT(shortfall(lost), shortfall(good)) << good.dump();
}

// Issue 34: the arm follows a transit. A run that starts on a piece without target flies to the
// other (5 cm gap, 4 cm tool); simulated, the arm lets go (the force falls to zero, the torque
// never changing faster than its rate limit), flies, lands and presses again without a spike
// above twice the desired force, and the log replays to the same torques.
TEST(CliTrack, TheArmLiftsFliesAndLandsWithoutASpike) {
  TempDir d;
  ASSERT_EQ(run_tool("tec-synth", {"-o", d / "p.ply", "-s", "square", "--size", "0.2", "-n", "4000", "--cut", "0.05", "-q"}).status, 0);
  ASSERT_EQ(run_tool("tec-laplace", {d / "p.ply", "--eigs", "60", "-o", d / "l.h5", "-q"}).status, 0);
  ASSERT_EQ(run_tool("tec-target", {d / "l.h5", "--disk=0.06,0,0,0.03", "-o", d / "t.h5", "-q"}).status, 0);
  const RunResult cover = run_tool("tec-cover", {d / "t.h5", "--start=-0.06,0,0", "--radius", "0.02", "--v-max", "0.002", "--a-max",
                                                 "0.002", "--dt", "0.1", "--steps", "150", "-o", d / "c.h5", "--json", "-q"});
  ASSERT_EQ(cover.status, 0) << cover.err;
  ASSERT_EQ(json::parse(cover.out)["transits"]["count"], 1);
  const RunResult sim = track({"simulate", "--cover", d / "c.h5", "--steps", "120", "-o", d / "sim.h5", "--json", "-q"});
  ASSERT_EQ(sim.status, 0) << sim.err;
  const json s = json::parse(sim.out);
  EXPECT_TRUE(s["accepted"].get<bool>()) << s["failed_criteria"].dump();
  const json& tr = s["transits"];
  EXPECT_EQ(tr["landings"], 1);
  EXPECT_LE(tr["worst_recontact_force_ratio"].get<double>(), 2.0);
  EXPECT_GT(tr["worst_recontact_force_ratio"].get<double>(), 0.5);  // it did press again
  EXPECT_LE(tr["max_torque_rate"].get<double>(), tr["torque_rate_limit"].get<double>() * (1 + 1e-9));
  EXPECT_EQ(s["samples_torque_rate_limited"], 0);
  // Out of contact in the middle of the flight, in contact before and after it.
  const tec::h5::File f = tec::h5::File::open(d / "sim.h5");
  const std::vector<std::uint8_t> free = f.read_u8("/track/line_free"), contact = f.read_u8("/track/in_contact");
  ASSERT_EQ(free.size(), contact.size());
  std::size_t first = 0, last = 0;
  for (std::size_t i = 0; i < free.size(); ++i)
    if (free[i]) last = i, first = first ? first : i;
  ASSERT_GT(last, first);
  EXPECT_TRUE(contact[first - 1]);
  EXPECT_FALSE(contact[(first + last) / 2]);
  EXPECT_TRUE(contact.back());
  const RunResult rep = track({"replay", "--log", d / "sim.h5", "--cover", d / "c.h5", "-o", d / "r.h5", "--json", "-q"});
  ASSERT_EQ(rep.status, 0) << rep.err;
  EXPECT_LT(json::parse(rep.out)["rms_difference_to_applied_nm"].get<double>(), 1e-9);
}

// The UR5e in the loop as the Panda is: simulated pressing on the cylinder, and its log replayed
// to the torques it applied (--arm on both commands).
TEST(CliTrack, TheUr5eSimulatesAndReplaysAsThePandaDoes) {
  TempDir d;
  ASSERT_EQ(cylinder_run(d.path().string(), 8), d / "c.h5");
  const RunResult sim = run_tool("tec-track", {"simulate", "--cover", d / "c.h5", "--arm", "ur5e", "-o", d / "log.h5", "--json"});
  ASSERT_EQ(sim.status, 0) << sim.err;
  const json j = json::parse(sim.out);
  EXPECT_TRUE(j["accepted"].get<bool>()) << j["failed_criteria"].dump();
  EXPECT_NE(j["settings"]["robot"].get<std::string>().find("ur5e.urdf"), std::string::npos);
  EXPECT_EQ(tec::h5::File::open(d / "log.h5").read_matrix("/track/q").cols(), 6);
  const RunResult rep = run_tool("tec-track", {"replay", "--log", d / "log.h5", "--arm", "ur5e", "--line-by", "log", "-o", d / "r.h5", "--json"});
  ASSERT_EQ(rep.status, 0) << rep.err;
  EXPECT_LT(json::parse(rep.out)["rms_difference_to_applied_nm"].get<double>(), 1e-9);
  const RunResult bad = run_tool("tec-track", {"replay", "--log", d / "log.h5", "--arm", "ur10", "-o", d / "x.h5"});
  EXPECT_EQ(bad.status, 64);
  EXPECT_NE(bad.err.find("--arm must be panda or ur5e, not 'ur10'"), std::string::npos) << bad.err;
}
