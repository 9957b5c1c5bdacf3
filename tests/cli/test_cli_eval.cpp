// tec-eval over real tec-cover outputs: the replay, groups from the files, tables, errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <nlohmann/json.hpp>

#include "../unit/test_util.hpp"
#include "run.hpp"
#include "tec/io/bytes.hpp"
#include "tec/io/h5.hpp"

using nlohmann::json;

namespace {

void prepare(const TempDir& d, const std::string& shape, const std::string& name) {
  ASSERT_EQ(run_tool("tec-synth", {"-o", d / (name + ".ply"), "-n", "1500", "--shape", shape, "--target", "x"}).status, 0);
  ASSERT_EQ(run_tool("tec-laplace", {d / (name + ".ply"), "-o", d / (name + "_l.h5"), "--eigs", "40"}).status, 0);
  ASSERT_EQ(run_tool("tec-target", {d / (name + "_l.h5"), "-o", d / (name + ".h5"), "--red-full"}).status, 0);
}

}  // namespace

TEST(CliEval, ReplaysTheStoredMetricAndGroupsByWhatTheFilesSay) {
  TempDir d;
  prepare(d, "sphere", "s");
  // Misleading names: the α is read from the files, not from the names.
  const std::pair<const char*, const char*> runs[] = {{"alpha5_a.h5", "20"}, {"alpha5_b.h5", "20"}, {"alpha20_a.h5", "5"}};
  for (const auto& [file, alpha] : runs)
    ASSERT_EQ(run_tool("tec-cover", {d / "s.h5", "--start", std::string(file).find("_b") != std::string::npos ? "0,0.05,0" : "0,0,0.05",
                                     "--alpha", alpha, "--steps", "150", "--dirt-removal", "0.2", "--pause", "60", "-o", d / file})
                  .status,
              0);
  const RunResult r = run_tool("tec-eval", {d / "alpha5_a.h5", d / "alpha5_b.h5", d / "alpha20_a.h5", "--metric", "dirt",
                                            "--group-by", "alpha", "--at", "10,100", "--csv", d / "t.csv", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  for (const auto& run : j["runs"]) EXPECT_LT(run["max_stored_difference"].get<double>(), 1e-12) << run["file"];
  ASSERT_EQ(j["groups"].size(), 2u);
  EXPECT_EQ(j["groups"][0]["label"], "alpha=20");
  EXPECT_EQ(j["groups"][0]["n"], 2);
  EXPECT_EQ(j["groups"][1]["label"], "alpha=5");
  EXPECT_TRUE(j["groups"][0]["at"].contains("100"));
  // The CSV: a header and one row per step per group.
  const std::string csv = tec::io::read_all(d / "t.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "alpha,step,n,mean,std,median,q1,q3,min,max");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 2 * 150);
  // Dirt only decreases.
  EXPECT_LT(j["runs"][0]["dirt_final"].get<double>(), 1.0);
}

TEST(CliEval, TableOfGroupsWithTheTimeToAGoal) {
  TempDir d;
  prepare(d, "sphere", "s");
  std::filesystem::create_directories(d / "sphere");
  for (const char* ctl : {"diffusion", "random"})
    ASSERT_EQ(run_tool("tec-cover", {d / "s.h5", "--start", "0,0,0.05", "--controller", ctl, "--steps", "300", "-o", d / ("sphere/" + std::string(ctl) + ".h5")}).status, 0);
  const std::vector<std::string> runs = {d / "sphere/diffusion.h5", d / "sphere/random.h5"};
  std::vector<std::string> args = runs;
  for (const char* a : {"--group-by", "dir,controller", "--goal", "0.7", "--json", "--table"}) args.push_back(a);
  args.push_back(d / "t.md");
  const RunResult r = run_tool("tec-eval", args);
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["goal"]["metric"], "epsilon_p");
  const std::string md = tec::io::read_all(d / "t.md");
  std::istringstream lines(md);
  std::string head, rule, first, second;
  std::getline(lines, head), std::getline(lines, rule), std::getline(lines, first), std::getline(lines, second);
  EXPECT_EQ(head.substr(0, 56), "| dir | controller | runs | epsilon_p final | time to ep");
  EXPECT_EQ(first.substr(0, 26), "| sphere | diffusion | 1 |");
  EXPECT_EQ(second.substr(0, 23), "| sphere | random | 1 |");
  // The table's time to goal is the run's, as the summary reports it (-1 / null: never).
  const double t = j["runs"][0]["time_to_goal_s"].get<double>();
  ASSERT_GT(t, 0);
  char buf[32];
  std::snprintf(buf, sizeof buf, "| %.3g | 1/1 |", t);
  EXPECT_NE(first.find(buf), std::string::npos) << first;
  EXPECT_EQ(j["groups"][0]["scalars"]["time_to_goal_s"]["median"].get<double>(), t);
  EXPECT_EQ(j["groups"][0]["goal_reached"], 1);
  // The goal on epsilon (eq. 57) instead, whatever --metric is; both at once is a usage error.
  const RunResult e = run_tool("tec-eval", {runs[0], "--epsilon-goal", "1e-9", "--json"});
  ASSERT_EQ(e.status, 0) << e.err;
  EXPECT_EQ(json::parse(e.out)["runs"][0]["time_to_goal_s"], -1);
  EXPECT_EQ(run_tool("tec-eval", {runs[0], "--goal", "0.5", "--epsilon-goal", "0.5"}).status, 64);
  // '-': Markdown on stdout, the column named by the goal's series.
  const RunResult md_out = run_tool("tec-eval", {runs[0], "--epsilon-goal", "0.05", "--table", "-", "-q"});
  ASSERT_EQ(md_out.status, 0) << md_out.err;
  EXPECT_NE(md_out.out.find("| runs | epsilon_p final | time to epsilon ≤ 0.05 (s) | reached |"), std::string::npos) << md_out.out;
  EXPECT_EQ(run_tool("tec-eval", {runs[0], "--table", d / "md"}).status, 64);  // no extension
  const RunResult bad = run_tool("tec-eval", {runs[0], "--table", d / "t.xls"});
  EXPECT_EQ(bad.status, 64);
  EXPECT_NE(bad.err.find("want a .md, .csv or .tsv file"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(d / "t.xls"));
}

TEST(CliEval, FiguresAndTheirFiles) {
  TempDir d;
  prepare(d, "sphere", "s");
  ASSERT_EQ(run_tool("tec-cover", {d / "s.h5", "--start", "0,0,0.05", "--steps", "100", "-o", d / "c.h5"}).status, 0);
  const RunResult r = run_tool("tec-eval", {d / "c.h5", "--plot", d / "m.svg", "--render", d / "r.png", "--color-by", "c",
                                            "--box", d / "b.png", "--box-by", "alpha", "--metric", "spectral", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"m.svg", "r.png", "b.png"}) EXPECT_TRUE(std::filesystem::exists(d / f)) << f;
  EXPECT_EQ(tec::io::read_all(d / "r.png").substr(1, 3), "PNG");
  if (std::filesystem::exists("/usr/bin/python3")) {  // well-formed XML, by an independent parser
    EXPECT_EQ(std::system(("/usr/bin/python3 -c 'import sys, xml.dom.minidom; xml.dom.minidom.parse(sys.argv[1])' " + (d / "m.svg")).c_str()), 0);
  }
  const json j = json::parse(r.out);
  EXPECT_GT(j["runs"][0]["spectral_final"].get<double>(), 0);
  EXPECT_EQ(j["render"]["colormap"], "viridis");
  EXPECT_EQ(j["render"]["splat"], 1.2);  // the default, as used
  // --splat reaches the renderer: smaller disks, other pixels, and the summary says so.
  const RunResult small = run_tool("tec-eval", {d / "c.h5", "--render", d / "r2.png", "--color-by", "c", "--splat", "0.2", "--json"});
  ASSERT_EQ(small.status, 0) << small.err;
  EXPECT_EQ(json::parse(small.out)["render"]["splat"], 0.2);
  EXPECT_NE(tec::io::read_all(d / "r2.png"), tec::io::read_all(d / "r.png"));
}

TEST(CliEval, ClearErrors) {
  TempDir d;
  prepare(d, "sphere", "s");
  prepare(d, "hemisphere", "h");
  ASSERT_EQ(run_tool("tec-cover", {d / "s.h5", "--start", "0,0,0.05", "--steps", "20", "-o", d / "a.h5"}).status, 0);
  ASSERT_EQ(run_tool("tec-cover", {d / "h.h5", "--start", "0,0,-0.05", "--steps", "20", "-o", d / "b.h5"}).status, 0);
  const RunResult mixed = run_tool("tec-eval", {d / "a.h5", d / "b.h5"});
  EXPECT_EQ(mixed.status, 65);
  EXPECT_NE(mixed.err.find("is on another cloud than"), std::string::npos) << mixed.err;
  EXPECT_EQ(run_tool("tec-eval", {d / "a.h5", d / "b.h5", "--group-by", "object", "--json"}).status, 0);
  const RunResult dirt = run_tool("tec-eval", {d / "a.h5", "--metric", "dirt"});
  EXPECT_EQ(dirt.status, 65);
  EXPECT_EQ(dirt.err, "tec-eval: error: " + (d / "a.h5") + ": has no dirt series (run tec-cover with --dirt-removal)\n");
  EXPECT_EQ(run_tool("tec-eval", {}).status, 64);  // an empty set
  EXPECT_EQ(run_tool("tec-eval", {d / "a.h5", "--metric", "beauty"}).status, 64);
  const RunResult notrun = run_tool("tec-eval", {d / "s.h5"});
  EXPECT_EQ(notrun.status, 65);
  EXPECT_NE(notrun.err.find("not a coverage run"), std::string::npos);
  EXPECT_EQ(run_tool("tec-eval", {d / "a.h5", "--plot", d / "m.gif"}).status, 64);
  EXPECT_FALSE(std::filesystem::exists(d / "m.gif"));
  // A range said as the limits were typed, not as CLI11 prints doubles ("0.050000").
  const RunResult splat = run_tool("tec-eval", {d / "a.h5", "--render", d / "r.png", "--splat", "9"});
  EXPECT_EQ(splat.status, 64);
  EXPECT_NE(splat.err.find("--splat: must be a number from 0.05 to 5, not '9'"), std::string::npos) << splat.err;
  EXPECT_FALSE(std::filesystem::exists(d / "r.png"));
}

// Issue 21: the outputs of one invocation are one set. A run that fails — a bad option found
// late, a bad input among several, a broken --track log — leaves every existing output with
// its bytes and no temporary behind.
TEST(CliEval, AFailingRunLeavesEveryOutputAsItWas) {
  TempDir d;
  prepare(d, "sphere", "s");
  ASSERT_EQ(run_tool("tec-cover", {d / "s.h5", "--start", "0,0,0.05", "--steps", "40", "-o", d / "c.h5"}).status, 0);
  // A simulated log whose /track/in_contact is empty: read without a length check, it crashed.
  {
    tec::h5::File f = tec::h5::File::create(d / "log.h5");
    f.write_vector("/track/t", Eigen::VectorXd::LinSpaced(5, 0, 0.004));
    for (const char* m : {"/track/contact_force", "/track/contact_point", "/track/line_point", "/track/line_normal"})
      f.write_matrix(m, tec::h5::RowMatrixXd::Ones(5, 3));
    f.write_vector("/track/in_contact", Eigen::VectorXd(0));
    const Eigen::Matrix4d I = Eigen::Matrix4d::Identity();
    f.set_attr("/track", "object_pose", std::vector<double>(I.data(), I.data() + 16));
    f.close();
  }
  std::ofstream(d / "notarun.h5") << "not HDF5";
  const std::vector<std::string> outputs = {"t.md", "t.csv", "p.png", "r.png", "b.svg", "f.png"};
  for (const std::string& o : outputs) std::ofstream(d / o) << "previous " << o;
  const std::vector<std::string> all = {"--table", d / "t.md", "--csv", d / "t.csv", "--plot", d / "p.png", "--render", d / "r.png"};
  const auto failing = [&](std::vector<std::string> args, int status, const std::string& message) {
    args.insert(args.end(), all.begin(), all.end());
    const RunResult r = run_tool("tec-eval", args);
    EXPECT_EQ(r.status, status) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    for (const std::string& o : outputs) EXPECT_EQ(tec::io::read_all(d / o), "previous " + o) << o << " after " << r.err;
    for (const std::string& f : d.files()) EXPECT_EQ(f.find(".tmp."), std::string::npos) << f;
  };
  failing({d / "c.h5", "--at", "100000"}, 64, "--at 100000");                                 // found after the figures
  failing({d / "c.h5", "--box", d / "b.jpg", "--box-by", "alpha"}, 64, "figures are .png, .pdf or .svg");  // the fourth figure
  failing({d / "c.h5", "--box", d / "b.svg", "--box-by", "alpha", "--run", "3"}, 64, "--run 3");
  failing({d / "c.h5", d / "notarun.h5"}, 65, d / "notarun.h5");                              // one bad input of two
  failing({d / "c.h5", "--track", d / "log.h5", "--track-plot", d / "f.png"}, 65, d / "log.h5" + ": /track/in_contact has 0 samples");
  failing({d / "c.h5", "--box", d / "p.png", "--box-by", "alpha"}, 64, d / "p.png" + ": given for two outputs");  // as --plot
  // The same outputs, when the run succeeds: all replaced.
  std::vector<std::string> ok = {d / "c.h5", "--box", d / "b.svg", "--box-by", "alpha"};
  ok.insert(ok.end(), all.begin(), all.end());
  const RunResult r = run_tool("tec-eval", ok);
  ASSERT_EQ(r.status, 0) << r.err;
  for (const std::string o : {"t.md", "t.csv", "p.png", "r.png", "b.svg"}) EXPECT_NE(tec::io::read_all(d / o), "previous " + o) << o;
  for (const std::string& f : d.files()) EXPECT_EQ(f.find(".tmp."), std::string::npos) << f;
}

// Issue 33: a render draws every agent of its run (a run is a file; --run picks one), over the
// steps asked for, from a view that shows the target and the path (a band seen side-on, not
// end-on as the least-spread rule did), with a title from the run's parameters.
TEST(CliEval, RendersEveryAgentFromAViewThatShowsTheRun) {
  TempDir d;
  ASSERT_EQ(run_tool("tec-synth", {"-o", d / "b.ply", "-n", "3000", "--shape", "cylinder", "--radius", "0.03", "--height", "0.2"}).status, 0);
  ASSERT_EQ(run_tool("tec-laplace", {d / "b.ply", "-o", d / "b_l.h5", "--eigs", "40", "-q"}).status, 0);
  ASSERT_EQ(run_tool("tec-target", {d / "b_l.h5", "-o", d / "b.h5", "--disk", "0.03,0,0.1,0.03", "-q"}).status, 0);
  ASSERT_EQ(run_tool("tec-cover", {d / "b.h5", "--start", "0,0.03,0.1", "--start", "0,-0.03,0.1", "--steps", "120", "-o", d / "c.h5", "-q"}).status, 0);
  const RunResult r = run_tool("tec-eval", {d / "c.h5", "--render", d / "r.png", "--render-steps", "10:80", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out)["render"];
  EXPECT_EQ(j["agents"], 2);
  EXPECT_EQ(j["steps"], json::array({10, 80}));
  EXPECT_GE(j["visible_target_share"].get<double>(), 0.9) << j.dump();
  EXPECT_GE(j["visible_path_share"].get<double>(), 0.9) << j.dump();
  EXPECT_LT(std::abs(j["view"][2].get<double>()), 0.5) << j.dump();  // side-on, not along the band's axis (z)
  EXPECT_EQ(j["up"], json::array({0.0, 0.0, 1.0}));
  EXPECT_EQ(j["title"].get<std::string>().rfind("multiscale, r", 0), 0u) << j["title"];
  EXPECT_NE(j["title"].get<std::string>().find("120 steps, 2 agents"), std::string::npos) << j["title"];
  // One file is one run; --run counts files.
  const RunResult bad = run_tool("tec-eval", {d / "c.h5", "--render", d / "x.png", "--run", "3"});
  EXPECT_EQ(bad.status, 64);
  EXPECT_NE(bad.err.find("there is 1 run (one file; its agents are drawn together)"), std::string::npos) << bad.err;
  EXPECT_EQ(run_tool("tec-eval", {d / "c.h5", "--render", d / "x.png", "--render-steps", "90:20"}).status, 64);
}
