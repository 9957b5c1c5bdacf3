#include "tec/commands/view.hpp"

#include <memory>
#include <nlohmann/json.hpp>

#include "tec/commands/context.hpp"
#include "tec/core/strings.hpp"
#include "tec/core/error.hpp"
#include "tec/io/atomic.hpp"
#include "tec/io/h5.hpp"

namespace tec::commands {
using namespace view;

void run_view_command(ViewCommand& c, const ViewerAssets& assets, RunContext& ctx) {
  const std::string name = display_input(c.input);
  const h5::File f = h5::File::open(c.input);
  ctx.mark("read");
  std::unique_ptr<h5::File> log;
  if (!c.track.empty()) log = std::make_unique<h5::File>(h5::File::open(c.track));
  const nlohmann::json data = page_data(f, name, c.o, log.get());
  const std::string title = c.o.title.empty() ? name.substr(name.find_last_of('/') + 1) : c.o.title;
  const std::string html = page(data, assets.script, assets.notices, title);
  io::AtomicOutput out(c.output);
  out.write(html);
  out.commit();
  ctx.mark("write");
  auto& s = ctx.summary();
  s["output"] = c.output;
  s["bytes"] = html.size();
  s["points"] = data["points_total"];
  s["points_shown"] = data["points_shown"];
  s["steps"] = data.contains("trajectory") ? data["trajectory"]["steps"] : nlohmann::json(0);
  nlohmann::json names = nlohmann::json::array();
  for (const auto& x : data["fields"]) names.push_back(x["name"]);
  s["fields"] = names;
  if (data.contains("contact")) s["contact_samples"] = data["contact"]["samples"];
  ctx.done(display_output(c.output) + ": a viewer of " + data["points_shown"].dump() + " points" +
           (data.contains("trajectory") ? " and " + data["trajectory"]["steps"].dump() + " steps" : std::string()));
}

}  // namespace tec::commands
