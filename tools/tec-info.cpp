// tec-info: what a file holds.
#include <unistd.h>

#include <iostream>

#include "tec/cli/progress.hpp"
#include "tec/cli/tool.hpp"
#include "tec/core/error.hpp"
#include "tec/info/info.hpp"

int main(int argc, char** argv) {
  tec::cli::Tool tool("tec-info", "Show what tec, PLY, PCD, XYZ/CSV, mesh and HDF5 files hold");
  std::vector<std::string> files;
  bool no_spacing = false;
  std::string from;
  tool.app().add_option("files", files, "Files to inspect ('-' = stdin)")->required()->type_name("FILE...");
  tool.app().add_flag("--no-spacing", no_spacing, "Skip the mean point spacing (a k-d tree pass)");
  tool.app().add_option("--from", from, "Input format, overriding detection (for stdin): ply | h5 | pcd | xyz | csv | obj | stl | off | gltf | glb");
  return tool.run(argc, argv, [&] {
    tec::info::Options opt;
    opt.spacing = !no_spacing;
    if (!from.empty()) {
      opt.format = tec::io::format_from_name(from);
      if (opt.format == tec::io::Format::unknown) tec::fail(tec::Exit::usage, "", "unknown --from '" + from + "'");
    }
    nlohmann::json reports = nlohmann::json::array();
    // With text reports on the same terminal the reports themselves show the progress.
    const bool reports_shown = !tool.json() && ::isatty(STDOUT_FILENO) && tool.progress_interval() == 0;
    tec::cli::Progress progress = tool.progress();
    if (files.size() > 1 && !reports_shown) progress.stage("files", files.size());
    for (const auto& f : files) {
      nlohmann::json r = tec::info::inspect(f, opt);
      if (!tool.summary().contains("files") && files.size() == 1) tool.summary().update(r);
      reports.push_back(r);
      progress.update(reports.size());
      if (!tool.json()) std::cout << tec::info::to_text(r);
    }
    if (files.size() > 1) tool.summary()["files"] = reports;
  });
}
