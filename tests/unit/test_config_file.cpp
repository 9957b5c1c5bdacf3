// The config reader and writer (cli/config_file): TOML's strings and escapes, arrays over
// lines, what is refused and how it is named, and that what toml_text writes reads back as
// the same bytes, whatever they are.
#include <gtest/gtest.h>

#include <random>

#include "tec/cli/config_file.hpp"
#include "test_util.hpp"

using tec::Exit;
using tec::cli::ConfigEntry;
using tec::cli::parse_config;

namespace {

std::vector<std::string> values_of(const std::string& text) {
  const std::vector<ConfigEntry> e = parse_config(text, "c.toml");
  EXPECT_EQ(e.size(), 1u) << text;
  return e.empty() ? std::vector<std::string>{} : e.front().values;
}

void expect_refused(const std::string& text, const std::string& what) {
  expect_error([&] { parse_config(text, "c.toml"); }, Exit::data, "c.toml: " + what);
}

}  // namespace

TEST(ConfigFile, StringsTakeTomlsEscapesAndKeepWhatCli11Cut) {
  // CLI11 2.1.2 read each of these differently from what was written.
  EXPECT_EQ(values_of("topic = \"a # b\"  # a comment\n"), std::vector<std::string>{"a # b"});
  EXPECT_EQ(values_of(R"(topic = "back\\slash \"q\" tab\t nl\n")"), std::vector<std::string>{"back\\slash \"q\" tab\t nl\n"});
  EXPECT_EQ(values_of("topic = 'C:\\raw\\path # not a comment'\n"), std::vector<std::string>{"C:\\raw\\path # not a comment"});
  EXPECT_EQ(values_of("topic = \"a,b c\"\n"), std::vector<std::string>{"a,b c"});
  EXPECT_EQ(values_of(R"(s = "\u00e9\U0001F600")"), std::vector<std::string>{"\xc3\xa9\xf0\x9f\x98\x80"});
  EXPECT_EQ(values_of("s = \"\"\n"), std::vector<std::string>{""});
  EXPECT_EQ(values_of("s = \"  padded  \"\n"), std::vector<std::string>{"  padded  "});
}

TEST(ConfigFile, BareValuesArraysAndSectionsAreReadAsTyped) {
  EXPECT_EQ(values_of("points = 007\n"), std::vector<std::string>{"007"});  // the text, not 7
  EXPECT_EQ(values_of("x = 1e-3 # small\n"), std::vector<std::string>{"1e-3"});
  EXPECT_EQ(values_of("start = 0.1,0.2,0.3\n"), (std::vector<std::string>{"0.1", "0.2", "0.3"}));
  EXPECT_EQ(values_of("k = [1, \"two, 2\", 'three' , # comment\n\n  4,\n]\n"), (std::vector<std::string>{"1", "two, 2", "three", "4"}));
  const std::vector<ConfigEntry> e = parse_config("# head\n; ini comment\na=1\n[simulate]\nforce = 5\n[default]\nb.c = x\n", "c.toml");
  ASSERT_EQ(e.size(), 3u);
  EXPECT_TRUE(e[0].parents.empty());
  EXPECT_EQ(e[0].line, 3);
  EXPECT_EQ(e[1].parents, std::vector<std::string>{"simulate"});
  EXPECT_EQ(e[1].key, "force");
  EXPECT_EQ(e[1].line, 5);
  EXPECT_EQ(e[2].parents, std::vector<std::string>{"b"});  // [default] is the top level, as in CLI11
  EXPECT_EQ(e[2].key, "c");
}

TEST(ConfigFile, MalformedLinesAreNamedWithTheirLine) {
  expect_refused("a = 1\npoints = 50 60\n", "line 2: points = 50 60: one value per key");
  expect_refused("points\n", "line 1: expected key = value, not 'points'");
  expect_refused("s = \"open\n", "line 1: s: unterminated string");
  expect_refused("s = \"bad \\q\"\n", "line 1: s: unknown escape \\q");
  expect_refused("s = \"\\u12\"\n", "line 1: s: \\u takes 4 hexadecimal digits");
  expect_refused("s = \"\\uD800\"\n", "line 1: s: \\uD800 is not a Unicode character");
  expect_refused("s = \"\"\"multi\nline\"\"\"\n", "line 1: s: multi-line strings are not read");
  expect_refused("s = \"a\" \"b\"\n", "line 1: s: text after the value");
  expect_refused("k = [1, [2]]\n", "line 1: k: an array inside an array");
  expect_refused("\nk = [1,\n2\n", "line 2: an [array] that is never closed");
  expect_refused("k = [1 2]\n", "line 1: k: array elements are numbers, words or quoted strings");
  expect_refused("a = 1\n\nb = 2\na = 3\n", "line 4: a is given twice (first on line 1)");
  expect_refused("[sub]\nx = 1\n[sub]\nx = 2\n", "line 4: x is given twice (first on line 2)");
  expect_refused("[a..b]\n", "line 1: a section header is [name]");
  expect_refused("k =\n", "line 1: k has no value");
}

// Whatever bytes a value holds (quotes, backslashes, '#', control characters, bytes that are
// not UTF-8, text that looks like a number), what --print-config writes reads back as them.
TEST(ConfigFile, WhatTomlTextWritesReadsBackAsTheSameBytes) {
  for (const std::string s : {"a # b", "\\", "\"", "'", "\t", "007", "1e3", "true", "-", "", " x ", "caf\xe9", "a,b", "[x]", "\x01\x7f"})
    EXPECT_EQ(values_of("k=" + tec::cli::toml_text(s) + "\n"), std::vector<std::string>{s}) << tec::cli::toml_text(s);
  std::mt19937 rng(5);
  for (int trial = 0; trial < 2000; ++trial) {
    std::string s(rng() % 12, '\0');
    for (char& c : s) c = char(rng() % 256);
    const std::string line = "k=" + tec::cli::toml_text(s) + "\n";
    ASSERT_EQ(values_of(line), std::vector<std::string>{s}) << line;
  }
  EXPECT_EQ(tec::cli::toml_value(nlohmann::json::array({1, "a b", 0.25, true})), "[1, \"a b\", 0.25, true]");
}
