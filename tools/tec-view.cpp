// tec-view: one self-contained HTML page of a tec file, to open offline in a browser. The options
// are declared here; what they do is tec::commands::run_view_command (lib/tec/commands/view).
#include "tec/cli/tool.hpp"
#include "tec/commands/view.hpp"
#include "viewer_bundle.hpp"

int main(int argc, char** argv) {
  tec::cli::Tool tool("tec-view", "Write one self-contained HTML page of a tec file: the cloud, its fields, a coverage run replayed");
  tec::commands::ViewCommand c;
  tec::view::Options& o = c.o;
  auto& app = tool.app();
  app.add_option("input", c.input, "HDF5 from any tec tool: a cloud, a target, a coverage run ('-' = stdin)")->required()->type_name("FILE");
  tool.add_output(c.output, "The HTML page ('-' = stdout)");
  app.add_option("--field", o.field, "The field shown first: target, coverage, potential, source, remaining, rgb, fields/NAME");
  app.add_option("--max-points", o.max_points, "Show at most this many points (every k-th above; 0: all)")->capture_default_str();
  app.add_option("--title", o.title, "Title of the page (default: the file's name)");
  app.add_option("--track", c.track, "A tec-track simulate log of the run: the sponge's true contact points too")->type_name("LOG.h5");
  app.add_option("--agent", o.agent, "Which agent's path a run with several shows")->check(CLI::NonNegativeNumber)->capture_default_str();
  const tec::commands::ViewerAssets assets{
      std::string(reinterpret_cast<const char*>(tec::view::kViewerJs), tec::view::kViewerJsSize),
      std::string(reinterpret_cast<const char*>(tec::view::kNotices), tec::view::kNoticesSize)};
  return tool.run(argc, argv, [&] { tec::commands::run_view_command(c, assets, tool); });
}
