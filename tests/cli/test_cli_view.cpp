// tec-view as a user meets it: a run's page, deterministic, on stdout, decimated, errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "../unit/test_util.hpp"
#include "run.hpp"
#include "tec/io/bytes.hpp"

using nlohmann::json;

TEST(CliView, APageOfARunThatLoadsNothingAndRepeatsByteForByte) {
  if (!std::filesystem::exists(tool_path("tec-view"))) GTEST_SKIP() << "tec-view not built (needs npm)";
  TempDir d;
  ASSERT_EQ(run_tool("tec-synth", {"-o", d / "s.ply", "-n", "1500", "--shape", "hemisphere", "--target", "x"}).status, 0);
  ASSERT_EQ(run_tool("tec-laplace", {d / "s.ply", "-o", d / "l.h5", "--eigs", "40"}).status, 0);
  ASSERT_EQ(run_tool("tec-target", {d / "l.h5", "-o", d / "t.h5", "--red-full"}).status, 0);
  ASSERT_EQ(run_tool("tec-cover", {d / "t.h5", "--start", "0.02,0,-0.045", "--steps", "50", "-o", d / "c.h5"}).status, 0);
  const RunResult v = run_tool("tec-view", {d / "c.h5", "-o", d / "a.html", "--json"});
  ASSERT_EQ(v.status, 0) << v.err;
  const json s = json::parse(v.out);
  EXPECT_EQ(s["points"], 1500);
  EXPECT_EQ(s["steps"], 50);
  EXPECT_EQ(s["fields"][0], "target");
  const std::string html = tec::io::read_all(d / "a.html");
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("id=\"tec-data\""), std::string::npos);
  EXPECT_NE(html.find("MIT License"), std::string::npos);  // three.js's licence travels with it
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  EXPECT_EQ(html.find("href=\"http"), std::string::npos);
  // Same run, same bytes; '-' writes to stdout.
  const RunResult out = run_tool("tec-view", {d / "c.h5", "-o", "-"});
  ASSERT_EQ(out.status, 0) << out.err;
  EXPECT_TRUE(out.out == html);
  // Above --max-points, every k-th point, and the page says so.
  const RunResult small = run_tool("tec-view", {d / "c.h5", "-o", d / "b.html", "--max-points", "500", "--json"});
  ASSERT_EQ(small.status, 0) << small.err;
  EXPECT_EQ(json::parse(small.out)["points_shown"], 500);
  EXPECT_NE(tec::io::read_all(d / "b.html").find("showing 500 of 1500 points"), std::string::npos);
  // A cloud alone (PLY is not HDF5: converted first) and errors that leave nothing.
  const RunResult ply = run_tool("tec-view", {d / "s.ply", "-o", d / "x.html"});
  EXPECT_EQ(ply.status, 65);
  EXPECT_NE(ply.err.find("s.ply"), std::string::npos) << ply.err;
  const RunResult field = run_tool("tec-view", {d / "c.h5", "-o", d / "x.html", "--field", "nope"});
  EXPECT_EQ(field.status, 64);
  EXPECT_NE(field.err.find("--field 'nope'"), std::string::npos) << field.err;
  const RunResult agent = run_tool("tec-view", {d / "c.h5", "-o", d / "x.html", "--agent", "3"});
  EXPECT_EQ(agent.status, 64);
  EXPECT_FALSE(std::filesystem::exists(d / "x.html"));
  const RunResult lap = run_tool("tec-view", {d / "l.h5", "-o", d / "l.html", "--json"});
  ASSERT_EQ(lap.status, 0) << lap.err;
  EXPECT_EQ(json::parse(lap.out)["steps"], 0);  // a cloud with its Laplacian: no timeline
  const json lap_fields = json::parse(lap.out)["fields"];
  EXPECT_NE(std::find(lap_fields.begin(), lap_fields.end(), "boundary"), lap_fields.end()) << lap_fields;
}

TEST(CliView, TheSpongesContactFromASimulatedLog) {
  if (!std::filesystem::exists(tool_path("tec-view"))) GTEST_SKIP() << "tec-view not built (needs npm)";
  TempDir d;
  ASSERT_EQ(cylinder_run(d.path().string(), 4), d / "c.h5");
  ASSERT_EQ(run_tool("tec-track", {"simulate", "--cover", d / "c.h5", "-o", d / "log.h5"}).status, 0);
  const RunResult v = run_tool("tec-view", {d / "c.h5", "--track", d / "log.h5", "-o", d / "p.html", "--json"});
  ASSERT_EQ(v.status, 0) << v.err;
  EXPECT_GT(json::parse(v.out)["contact_samples"].get<long>(), 1000);  // seconds in contact at 1 kHz
  const RunResult bad = run_tool("tec-view", {d / "c.h5", "--track", d / "c.h5", "-o", d / "q.html"});
  EXPECT_EQ(bad.status, 65);
  EXPECT_NE(bad.err.find("not a tec-track simulate log"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(d / "q.html"));
}
