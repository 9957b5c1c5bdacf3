// tec-collect as a user meets it: summaries of real runs into an index, a table and a figure.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../unit/test_util.hpp"
#include "run.hpp"
#include "tec/io/bytes.hpp"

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
