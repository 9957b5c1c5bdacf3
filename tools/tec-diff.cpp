// tec-diff: compare an output with its golden file, within tolerances.
#include <iostream>

#include "tec/cli/tool.hpp"
#include "tec/diff/diff.hpp"
#include "tec/core/error.hpp"
#include "tec/core/strings.hpp"

namespace {

// "PATH=RTOL[,ATOL]"; ATOL defaults to the global --atol.
std::pair<std::string, tec::diff::Tolerance> parse_tolerance(const std::string& s, double default_atol) {
  const auto eq = s.rfind('=');
  if (eq == std::string::npos) tec::fail(tec::Exit::usage, "", "--tolerance expects PATH=RTOL[,ATOL], got '" + s + "'");
  tec::diff::Tolerance t;
  const auto parts = tec::split_tokens(std::string_view(s).substr(eq + 1), ",");
  auto r = parts.empty() ? std::nullopt : tec::parse_double(parts[0]);
  auto a = parts.size() > 1 ? tec::parse_double(parts[1]) : std::optional<double>(default_atol);
  if (!r || !a || *r < 0 || *a < 0) tec::fail(tec::Exit::usage, "", "--tolerance: bad numbers in '" + s + "'");
  t.rtol = *r;
  t.atol = *a;
  return {s.substr(0, eq), t};
}

}  // namespace

int main(int argc, char** argv) {
  tec::cli::Tool tool("tec-diff", "Compare a file with its expected (golden) version, within tolerances");
  std::string actual, expected;
  tec::diff::Options opt;
  std::vector<std::string> tolerances, ignore;
  bool no_default_ignore = false;
  int max_lines = 20;
  auto& app = tool.app();
  app.add_option("actual", actual, "File produced by the run")->required()->type_name("FILE");
  app.add_option("expected", expected, "Golden file")->required()->type_name("FILE");
  app.add_option("--rtol", opt.tol.rtol, "Relative tolerance")->capture_default_str();
  app.add_option("--atol", opt.tol.atol, "Absolute tolerance")->capture_default_str();
  app.add_option("--tolerance", tolerances, "Per-object tolerance PATH=RTOL[,ATOL] (longest prefix wins; ATOL defaults to --atol); repeatable")
      ->type_name("PATH=R,A");
  app.add_option("--ignore", ignore, "Also skip attributes / JSON keys / PLY comments of this name; repeatable");
  app.add_flag("--strict", no_default_ignore,
               "Compare history, tec_version, parameters, timings, peak_memory_bytes, threads, version and comments too");
 app.add_option("--max-lines", max_lines, "Differences printed on stderr at most (all are in the JSON summary)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  int status = 0;
  const int rc = tool.run(argc, argv, [&] {
    for (const auto& t : tolerances) opt.per_path.push_back(parse_tolerance(t, opt.tol.atol));
    if (no_default_ignore) opt.ignore.clear();
    opt.ignore.insert(opt.ignore.end(), ignore.begin(), ignore.end());
    const auto diffs = tec::diff::compare_files(actual, expected, opt);
    nlohmann::json list = nlohmann::json::array();
    for (std::size_t i = 0; i < diffs.size(); ++i) {
      list.push_back({{"where", diffs[i].where}, {"what", diffs[i].what}});
      if (!tool.quiet() && int(i) < max_lines) std::cerr << tool.name() << ": " << actual << ": " << diffs[i].where << ": " << diffs[i].what << "\n";
    }
    if (!tool.quiet() && max_lines > 0 && int(diffs.size()) > max_lines) std::cerr << tool.name() << ": … and " << diffs.size() - max_lines << " more\n";
    tool.summary()["identical"] = diffs.empty();
    tool.summary()["differences"] = list;
    status = diffs.empty() ? 0 : 1;
  });
  return rc != 0 ? rc : status;
}
