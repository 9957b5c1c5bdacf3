#include "tec/commands/diff.hpp"

#include <iostream>
#include <nlohmann/json.hpp>

#include "tec/commands/context.hpp"
#include "tec/core/error.hpp"
#include "tec/core/strings.hpp"

namespace tec::commands {
using namespace diff;

std::pair<std::string, Tolerance> parse_tolerance(const std::string& s, double default_atol) {
  const auto eq = s.rfind('=');
  if (eq == std::string::npos) fail(Exit::usage, "", "--tolerance expects PATH=RTOL[,ATOL], got '" + s + "'");
  Tolerance t;
  const auto parts = split_tokens(std::string_view(s).substr(eq + 1), ",");
  auto r = parts.empty() ? std::nullopt : parse_double(parts[0]);
  auto a = parts.size() > 1 ? parse_double(parts[1]) : std::optional<double>(default_atol);
  if (!r || !a || *r < 0 || *a < 0) fail(Exit::usage, "", "--tolerance: bad numbers in '" + s + "'");
  t.rtol = *r;
  t.atol = *a;
  return {s.substr(0, eq), t};
}

int run_diff_command(DiffCommand& c, RunContext& ctx) {
  Options& opt = c.opt;
  for (const auto& t : c.tolerances) opt.per_path.push_back(parse_tolerance(t, opt.tol.atol));
  if (c.strict) opt.ignore.clear();
  opt.ignore.insert(opt.ignore.end(), c.ignore.begin(), c.ignore.end());
  const auto diffs = compare_files(c.actual, c.expected, opt);
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t i = 0; i < diffs.size(); ++i) {
    list.push_back({{"where", diffs[i].where}, {"what", diffs[i].what}});
    if (!ctx.quiet() && int(i) < c.max_lines)
      std::cerr << ctx.name() << ": " << c.actual << ": " << diffs[i].where << ": " << diffs[i].what << "\n";
  }
  if (!ctx.quiet() && c.max_lines > 0 && int(diffs.size()) > c.max_lines)
    std::cerr << ctx.name() << ": … and " << diffs.size() - std::size_t(c.max_lines) << " more\n";
  ctx.summary()["identical"] = diffs.empty();
  ctx.summary()["differences"] = list;
  if (diffs.empty()) ctx.done(display_input(c.actual) + " matches " + display_input(c.expected));
  return diffs.empty() ? 0 : 1;
}

}  // namespace tec::commands
