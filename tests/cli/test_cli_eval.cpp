// tec-eval over real tec-cover outputs: the replay, groups from the files, tables, errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <nlohmann/json.hpp>

#include "../unit/test_util.hpp"
#include "run.hpp"
#include "tec/io/bytes.hpp"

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
}
