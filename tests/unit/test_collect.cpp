#include <gtest/gtest.h>

#include <fstream>

#include "tec/eval/collect.hpp"
#include "test_util.hpp"

using namespace tec;
using nlohmann::json;

namespace {

eval::Record record(const std::string& file, const json& j) {
  eval::Record r;
  r.file = file;
  r.summary = j;
  r.flat = eval::flatten(j);
  return r;
}

}  // namespace

TEST(Collect, FlattensToDottedKeysAndKeepsArrays) {
  const auto f = eval::flatten(json::parse(R"({"a": 1, "b": {"c": "x", "d": {"e": 2.5}}, "v": [1, 2], "empty": {}})"));
  EXPECT_EQ(f.at("a"), 1);
  EXPECT_EQ(f.at("b.c"), "x");
  EXPECT_EQ(f.at("b.d.e"), 2.5);
  EXPECT_EQ(f.at("v"), json::parse("[1, 2]"));
  EXPECT_TRUE(f.at("empty").is_object());  // an empty object is a value, not lost
  EXPECT_EQ(f.count("b"), 0u);
  const eval::Record r = record("runs/cup/a.json", json::parse(R"({"x": 0.1, "v": [1, 2.5], "s": "t"})"));
  EXPECT_EQ(eval::text_of(r, "x"), "0.1");  // shortest round trip, not 0.10000000000000001
  EXPECT_EQ(eval::text_of(r, "v"), "1,2.5");
  EXPECT_EQ(eval::text_of(r, "dir"), "cup");
  EXPECT_EQ(eval::text_of(r, "file"), "runs/cup/a.json");
  EXPECT_EQ(eval::text_of(r, "missing"), "");
}

TEST(Collect, WhereAllMustHoldAndAlternativesEither) {
  const std::vector<eval::Record> rs = {record("a", json::parse(R"({"tool": "tec-eigs", "k": 25})")),
                                        record("b", json::parse(R"({"tool": "tec-eigs", "k": 50})")),
                                        record("c", json::parse(R"({"tool": "tec-cover", "p": {"heat": "implicit"}})"))};
  EXPECT_EQ(eval::select(rs, {eval::parse_where("tool=tec-eigs")}).size(), 2u);
  EXPECT_EQ(eval::select(rs, {eval::parse_where("tool=tec-eigs"), eval::parse_where("k=50")}).size(), 1u);
  EXPECT_EQ(eval::select(rs, {eval::parse_where("k")}).size(), 2u);  // present
  const auto either = eval::select(rs, {eval::parse_where("k=25|p.heat=implicit")});
  ASSERT_EQ(either.size(), 2u);
  EXPECT_EQ(either[0].file, "a");
  EXPECT_EQ(either[1].file, "c");
  expect_error([] { eval::parse_where("=x"); }, Exit::usage, "--where");
  expect_error([] { eval::parse_where("a=1|"); }, Exit::usage, "--where");
}

TEST(Collect, TableQuotesWhatNeedsItAndLeavesMissingEmpty) {
  const std::vector<eval::Record> rs = {record("a", json::parse(R"({"n": 3, "s": "x,y"})")), record("b", json::parse(R"({"s": "say \"hi\""})"))};
  EXPECT_EQ(eval::table(rs, {"file", "n", "s"}), "file,n,s\na,3,\"x,y\"\nb,,\"say \"\"hi\"\"\"\n");
  EXPECT_EQ(eval::table(rs, {"file", "s"}, '\t'), "file\ts\na\tx,y\nb\t\"say \"\"hi\"\"\"\n");
}

TEST(Collect, SeriesSortByXAndTakeTheMedianOfRepeats) {
  std::vector<eval::Record> rs;
  rs.push_back(record("1", json::parse(R"({"points": 3000, "k": 25, "t": 3.0})")));
  rs.push_back(record("2", json::parse(R"({"points": 1000, "k": 25, "t": 1.0})")));
  rs.push_back(record("3", json::parse(R"({"points": 1000, "k": 25, "t": 5.0})")));
  rs.push_back(record("4", json::parse(R"({"points": 1000, "k": 25, "t": 2.0})")));
  rs.push_back(record("5", json::parse(R"({"points": 1000, "k": 50, "t": 7.0})")));
  rs.push_back(record("6", json::parse(R"({"points": 1000, "k": 50})")));  // no y: skipped
  rs.insert(rs.begin(), record("0", json::parse(R"({"points": 1000, "k": 200, "t": 9.0})")));  // read first, drawn last
  const auto s = eval::xy_series(rs, "points", {"t"}, {"k"});
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[2].label, "k=200");  // natural order, not text order (k=200 < k=25) or first seen
  EXPECT_EQ(s[0].label, "k=25");
  EXPECT_EQ(s[0].x, (std::vector<double>{1000, 3000}));
  EXPECT_EQ(s[0].y, (std::vector<double>{2.0, 3.0}));  // median of 1, 5, 2
  EXPECT_EQ(s[0].samples, (std::vector<int>{3, 1}));
  EXPECT_EQ(s[1].label, "k=50");
  EXPECT_EQ(s[1].y, (std::vector<double>{7.0}));
}

TEST(Collect, FirstYCountsARunOnceUnderItsOwnKeyWithItsLabel) {
  // An implicit run has both its per-step time after factorization and the plain per-step
  // time; a spectral run only the plain one.
  const std::vector<eval::Record> rs = {record("i", json::parse(R"({"points": 10, "after": 4.0, "per_step": 9.0})")),
                                        record("s", json::parse(R"({"points": 10, "per_step": 1.0, "modes": 25})"))};
  const auto both = eval::xy_series(rs, "points", {"after=implicit", "per_step=spectral"}, {"modes"});
  ASSERT_EQ(both.size(), 3u);  // implicit, spectral (of i), spectral modes=25
  const auto first = eval::xy_series(rs, "points", {"after=implicit", "per_step=spectral"}, {"modes"}, true);
  ASSERT_EQ(first.size(), 2u);
  EXPECT_EQ(first[0].label, "implicit");
  EXPECT_EQ(first[0].y, (std::vector<double>{4.0}));
  EXPECT_EQ(first[1].label, "spectral modes=25");
  EXPECT_EQ(first[1].y, (std::vector<double>{1.0}));
}

TEST(Collect, ReadsFoldersInPathOrderAndNamesABadFile) {
  TempDir d;
  std::filesystem::create_directories(d / "b");
  std::ofstream(d / "b/2.json") << R"({"tool": "x", "n": 2})";
  std::ofstream(d / "a.json") << R"({"tool": "x", "n": 1})";
  std::ofstream(d / "b/notes.txt") << "not a summary";
  const auto rs = eval::read_summaries({d.path()});
  ASSERT_EQ(rs.size(), 2u);
  EXPECT_EQ(rs[0].flat.at("n"), 1);
  EXPECT_EQ(rs[1].flat.at("n"), 2);
  const json index = eval::results_index(rs);
  EXPECT_EQ(index["count"], 2);
  EXPECT_EQ(index["tools"]["x"], 2);
  EXPECT_EQ(index["runs"][1]["summary"]["n"], 2);
  std::ofstream(d / "b/3.json") << "[1, 2]";
  expect_error([&] { eval::read_summaries({d.path()}); }, Exit::data, "3.json", "not a JSON object");
  std::ofstream(d / "b/3.json") << "{";
  expect_error([&] { eval::read_summaries({d / "b/3.json"}); }, Exit::data, "3.json", "not valid JSON");
  expect_error([&] { eval::read_summaries({d / "nope"}); }, Exit::no_input, "nope", "no such file");
}
