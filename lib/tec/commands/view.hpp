#pragma once
// tec-view as a library function: tools/tec-view.cpp declares the options into a ViewCommand
// and calls run_view_command with the viewer's script and notices (embedded in the tool at
// build time), which reads, writes the page and fills the JSON summary.
#include <string>

#include "tec/view/view.hpp"

namespace tec::commands {

class RunContext;

struct ViewCommand {
  std::string input, output;
  std::string track;  // a tec-track simulate log (empty: none)
  view::Options o;
};

struct ViewerAssets {
  std::string script;   // the viewer's JavaScript
  std::string notices;  // its licence notices
};

void run_view_command(ViewCommand& c, const ViewerAssets& assets, RunContext& ctx);

}  // namespace tec::commands
