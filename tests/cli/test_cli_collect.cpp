// tec-collect as a user meets it: summaries of real runs into an index, a table and a figure.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../unit/test_util.hpp"
#include "run.hpp"
#include "tec/io/bytes.hpp"
#include "tec/io/h5.hpp"

using nlohmann::json;

TEST(CliCollect, TimingsOfRealRunsIntoAnIndexATableAndAFigure) {
  TempDir d;
  for (const char* n : {"400", "900"}) {
    ASSERT_EQ(run_tool("tec-synth", {"-o", d / (std::string("s") + n + ".ply"), "-n", n}).status, 0);
    ASSERT_EQ(run_tool("tec-laplace", {d / (std::string("s") + n + ".ply"), "-o", d / (std::string("l") + n + ".h5")}).status, 0);
    for (const char* k : {"10", "20"}) {
      std::filesystem::create_directories(d / "runs/sphere");
      const std::string stem = d / (std::string("runs/sphere/e") + n + "-" + k);
      const RunResult r = run_tool("tec-eigs", {d / (std::string("l") + n + ".h5"), "-k", k, "-o", stem + ".h5", "--summary", stem + ".json"});
      ASSERT_EQ(r.status, 0) << r.err;
    }
  }
  const RunResult c = run_tool("tec-collect", {d / "runs", "--index", d / "index.json", "--table", d / "t.tsv", "--columns",
                                               "dir,points,k,timings.eigs_s", "--plot", d / "f.svg", "--x", "points", "--y",
                                               "timings.eigs_s=eigenbasis", "--series", "k", "--log-x", "--log-y", "--json"});
  ASSERT_EQ(c.status, 0) << c.err;
  const json s = json::parse(c.out);
  EXPECT_EQ(s["runs"], 4);
  ASSERT_EQ(s["plot"]["series"].size(), 2u);
  EXPECT_EQ(s["plot"]["series"][0]["label"], "k=10");
  EXPECT_EQ(s["plot"]["series"][0]["x"], json::parse("[400, 900]"));
  const json index = json::parse(tec::io::read_all(d / "index.json"));
  EXPECT_EQ(index["count"], 4);
  EXPECT_EQ(index["tools"]["tec-eigs"], 4);
  EXPECT_EQ(index["runs"][0]["summary"]["k"], 10);
  const std::string t = tec::io::read_all(d / "t.tsv");
  EXPECT_EQ(t.substr(0, t.find('\n')), "dir\tpoints\tk\ttimings.eigs_s");
  EXPECT_NE(t.find("\nsphere\t400\t10\t"), std::string::npos) << t;
  EXPECT_NE(tec::io::read_all(d / "f.svg").find("<svg"), std::string::npos);
  // Errors: nothing asked, a log axis over a zero, a broken summary — and no output left.
  EXPECT_EQ(run_tool("tec-collect", {d / "runs"}).status, 64);
  std::ofstream(d / "runs/zero.json") << R"({"points": 100, "timings": {"eigs_s": 0}})";
  const RunResult zero = run_tool("tec-collect", {d / "runs", "--plot", d / "z.png", "--x", "points", "--y", "timings.eigs_s", "--log-y"});
  EXPECT_EQ(zero.status, 65);
  EXPECT_NE(zero.err.find("positive"), std::string::npos) << zero.err;
  EXPECT_FALSE(std::filesystem::exists(d / "z.png"));
  std::ofstream(d / "runs/bad.json") << "{\"points\": ";
  const RunResult bad = run_tool("tec-collect", {d / "runs", "--index", d / "i2.json"});
  EXPECT_EQ(bad.status, 65);
  EXPECT_NE(bad.err.find("bad.json"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(d / "i2.json"));
}

// Issue 21: hostile summaries and a failing run's outputs.
TEST(CliCollect, RefusesJsonNestedTooDeepAndTecDiffToo) {
  TempDir d;
  std::string object, array;
  for (int i = 0; i < 100000; ++i) object += "{\"a\":";
  object += "1";
  object += std::string(100000, '}');
  array = std::string(200000, '[') + std::string(200000, ']');
  std::ofstream(d / "deep.json") << object;
  std::ofstream(d / "a.json") << array;
  std::ofstream(d / "b.json") << array;
  std::ofstream(d / "i.json") << "previous";
  const RunResult c = run_tool("tec-collect", {d / "deep.json", "--index", d / "i.json"});
  EXPECT_EQ(c.status, 65) << c.err;
  EXPECT_EQ(c.err, "tec-collect: error: " + d / "deep.json" + ": JSON nested deeper than 256 levels\n");
  EXPECT_EQ(tec::io::read_all(d / "i.json"), "previous");
  const RunResult df = run_tool("tec-diff", {d / "a.json", d / "b.json"});
  EXPECT_EQ(df.status, 65) << df.err;
  EXPECT_EQ(df.err, "tec-diff: error: " + d / "a.json" + ": JSON nested deeper than 256 levels\n");
  // 256 levels is still a summary (and the same two files are identical).
  const std::string ok = std::string(255, '[') + std::string(255, ']');
  std::ofstream(d / "ok.json") << "{\"k\": " + ok + "}";
  EXPECT_EQ(run_tool("tec-diff", {d / "ok.json", d / "ok.json"}).status, 0);
  EXPECT_EQ(run_tool("tec-collect", {d / "ok.json", "--json"}).status, 0);
  for (const std::string& f : d.files()) EXPECT_EQ(f.find(".tmp."), std::string::npos) << f;
}

TEST(CliCollect, AFailingRunLeavesEveryOutputAsItWas) {
  TempDir d;
  std::filesystem::create_directories(d / "runs");
  std::ofstream(d / "runs/a.json") << R"({"tool": "tec-eigs", "points": 100, "k": 10, "timings": {"eigs_s": 0.5}})";
  std::ofstream(d / "runs/b.json") << R"({"tool": "tec-eigs", "points": 200, "k": 10, "timings": {"eigs_s": 0}})";
  for (const char* o : {"i.json", "t.csv", "f.png"}) std::ofstream(d / o) << "previous " << o;
  const auto failing = [&](const std::vector<std::string>& extra, int status, const std::string& message) {
    std::vector<std::string> args = {d / "runs", "--index", d / "i.json", "--table", d / "t.csv"};
    args.insert(args.end(), extra.begin(), extra.end());
    const RunResult r = run_tool("tec-collect", args);
    EXPECT_EQ(r.status, status) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    for (const char* o : {"i.json", "t.csv", "f.png"}) EXPECT_EQ(tec::io::read_all(d / o), std::string("previous ") + o) << o;
    for (const std::string& f : d.files()) EXPECT_EQ(f.find(".tmp."), std::string::npos) << f;
  };
  // The figure fails after the index and the table are ready: a zero on a log axis, no --x, a bad format.
  failing({"--plot", d / "f.png", "--x", "points", "--y", "timings.eigs_s", "--log-y"}, 65, "positive");
  failing({"--plot", d / "f.png", "--y", "timings.eigs_s"}, 64, "--plot needs --x and --y");
  failing({"--plot", d / "f.gif", "--x", "points", "--y", "timings.eigs_s"}, 64, "figures are .png, .pdf or .svg");
  // One broken summary among several.
  std::ofstream(d / "runs/c.json") << "{\"points\": ";
  failing({}, 65, d / "runs/c.json");
  std::filesystem::remove(d / "runs/c.json");
  const RunResult ok = run_tool("tec-collect", {d / "runs", "--index", d / "i.json", "--table", d / "t.csv", "--plot", d / "f.png",
                                                "--x", "points", "--y", "timings.eigs_s"});
  ASSERT_EQ(ok.status, 0) << ok.err;
  for (const char* o : {"i.json", "t.csv", "f.png"}) EXPECT_NE(tec::io::read_all(d / o), std::string("previous ") + o) << o;
}

// Issue 21, item 6: HDF5 hard links can make a group its own descendant; tec-diff and tec-info
// walk the groups recursively and followed such a loop until the stack ran out.
TEST(CliCollect, TecDiffAndTecInfoWalkAGroupLoopOnce) {
  TempDir d;
  {
    tec::h5::File f = tec::h5::File::create(d / "loop.h5");
    f.write_vector("/g/x", Eigen::VectorXd::LinSpaced(4, 0, 1));
    f.flush();
    ASSERT_GE(H5Lcreate_hard(f.id(), "/g", f.id(), "/g/again", H5P_DEFAULT, H5P_DEFAULT), 0);
    ASSERT_GE(H5Lcreate_hard(f.id(), "/", f.id(), "/g/root", H5P_DEFAULT, H5P_DEFAULT), 0);
    f.close();
  }
  const RunResult df = run_tool("/usr/bin/timeout", {"20", tool_path("tec-diff"), d / "loop.h5", d / "loop.h5"});
  EXPECT_EQ(df.status, 0) << df.err;
  const RunResult info = run_tool("/usr/bin/timeout", {"20", tool_path("tec-info"), d / "loop.h5", "--json"});
  ASSERT_EQ(info.status, 0) << info.err;
  EXPECT_NE(info.out.find("/g/x"), std::string::npos) << info.out;
}
