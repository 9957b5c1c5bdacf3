#include "tec/info/info_tool.hpp"

#include <unistd.h>

#include <iostream>

#include "tec/cli/progress.hpp"
#include "tec/cli/tool.hpp"
#include "tec/core/error.hpp"
#include "tec/info/info.hpp"

namespace tec::info {

void run_info_command(const InfoCommand& c, cli::Tool& tool) {
  Options opt;
  opt.spacing = !c.no_spacing;
  if (!c.from.empty()) {
    opt.format = io::format_from_name(c.from);
    if (opt.format == io::Format::unknown) fail(Exit::usage, "", "unknown --from '" + c.from + "'");
  }
  nlohmann::json reports = nlohmann::json::array();
  // With text reports on the same terminal the reports themselves show the progress.
  const bool reports_shown = !tool.json() && ::isatty(STDOUT_FILENO) && tool.progress_interval() == 0;
  cli::Progress progress = tool.progress();
  if (c.files.size() > 1 && !reports_shown) progress.stage("files", c.files.size());
  for (const auto& f : c.files) {
    nlohmann::json r = inspect(f, opt);
    if (c.files.size() == 1) tool.summary().update(r);
    reports.push_back(r);
    progress.update(reports.size());
    if (!tool.json()) std::cout << to_text(r);
  }
  if (c.files.size() > 1) tool.summary()["files"] = reports;
}

}  // namespace tec::info
