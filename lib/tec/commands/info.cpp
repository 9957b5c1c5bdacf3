#include "tec/commands/info.hpp"

#include <unistd.h>

#include <iostream>

#include "tec/commands/progress.hpp"
#include "tec/commands/context.hpp"
#include "tec/core/strings.hpp"
#include "tec/core/error.hpp"
#include "tec/info/info.hpp"

namespace tec::commands {
using namespace info;

void run_info_command(const InfoCommand& c, RunContext& ctx) {
  Options opt;
  opt.spacing = !c.no_spacing;
  opt.tool_radius = c.tool_radius;
  if (!c.from.empty()) {
    opt.format = io::format_from_name(c.from);
    if (opt.format == io::Format::unknown) fail(Exit::usage, "", "unknown --from '" + c.from + "'");
  }
  nlohmann::json reports = nlohmann::json::array();
  // With text reports on the same terminal the reports themselves show the progress.
  const bool reports_shown = !ctx.summary_on_stdout() && ::isatty(STDOUT_FILENO) && ctx.progress_interval() == 0;
  Progress progress = ctx.progress();
  if (c.files.size() > 1 && !reports_shown) progress.stage("files", c.files.size());
  for (const auto& f : c.files) {
    nlohmann::json r = inspect(f, opt);
    if (c.files.size() == 1) ctx.summary().update(r);
    reports.push_back(r);
    progress.update(reports.size());
    if (!ctx.summary_on_stdout()) std::cout << to_text(r);
  }
  if (c.files.size() > 1) ctx.summary()["files"] = reports;
  ctx.done(c.files.size() == 1 ? display_input(c.files[0]) + ": " + (reports[0].contains("points") ? reports[0]["points"].dump() + " points" : "inspected")
                               : std::to_string(c.files.size()) + " files inspected");
}

}  // namespace tec::commands
