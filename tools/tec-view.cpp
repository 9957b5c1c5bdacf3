// tec-view: one self-contained HTML page of a tec file, to open offline in a browser.
#include <memory>

#include "tec/cli/tool.hpp"
#include "tec/core/error.hpp"
#include "tec/io/atomic.hpp"
#include "tec/io/bytes.hpp"
#include "tec/io/h5.hpp"
#include "tec/view/view.hpp"
#include "viewer_bundle.hpp"

int main(int argc, char** argv) {
  tec::cli::Tool tool("tec-view", "Write one self-contained HTML page of a tec file: the cloud, its fields, a coverage run replayed");
  std::string input, output;
  tec::view::Options o;
  auto& app = tool.app();
  app.add_option("input", input, "HDF5 from any tec tool: a cloud, a target, a coverage run ('-' = stdin)")->required()->type_name("FILE");
  tool.add_output(output, "The HTML page ('-' = stdout)");
  app.add_option("--field", o.field, "The field shown first: target, coverage, potential, source, remaining, rgb, fields/NAME");
  app.add_option("--max-points", o.max_points, "Show at most this many points (every k-th above; 0: all)")->capture_default_str();
  app.add_option("--title", o.title, "Title of the page (default: the file's name)");
  std::string track;
  app.add_option("--track", track, "A tec-track simulate log of the run: the sponge's true contact points too")->type_name("LOG.h5");
  app.add_option("--agent", o.agent, "Which agent's path a run with several shows")->check(CLI::NonNegativeNumber)->capture_default_str();
  return tool.run(argc, argv, [&] {
    const std::string name = tec::display_input(input);
    const tec::h5::File f = tec::h5::File::open(input);
    tool.mark("read");
    std::unique_ptr<tec::h5::File> log;
    if (!track.empty()) log = std::make_unique<tec::h5::File>(tec::h5::File::open(track));
    const nlohmann::json data = tec::view::page_data(f, name, o, log.get());
    const std::string title = o.title.empty() ? name.substr(name.find_last_of('/') + 1) : o.title;
    const std::string html = tec::view::page(data, std::string(reinterpret_cast<const char*>(tec::view::kViewerJs), tec::view::kViewerJsSize),
                                             std::string(reinterpret_cast<const char*>(tec::view::kNotices), tec::view::kNoticesSize), title);
    tec::io::AtomicOutput out(output);
    out.write(html);
    out.commit();
    tool.mark("write");
    auto& s = tool.summary();
    s["output"] = output;
    s["bytes"] = html.size();
    s["points"] = data["points_total"];
    s["points_shown"] = data["points_shown"];
    s["steps"] = data.contains("trajectory") ? data["trajectory"]["steps"] : nlohmann::json(0);
    nlohmann::json names = nlohmann::json::array();
    for (const auto& x : data["fields"]) names.push_back(x["name"]);
    s["fields"] = names;
    if (data.contains("contact")) s["contact_samples"] = data["contact"]["samples"];
  });
}
