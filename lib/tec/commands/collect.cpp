#include "tec/commands/collect.hpp"

#include <nlohmann/json.hpp>

#include "tec/commands/context.hpp"
#include "tec/core/error.hpp"
#include "tec/core/strings.hpp"
#include "tec/eval/collect.hpp"
#include "tec/io/output_set.hpp"
#include "tec/plot/figures.hpp"
#include "tec/core/limits.hpp"

namespace tec::commands {
using namespace eval;
using namespace plot;

namespace {

std::vector<std::string> comma_list(const std::string& s) {
  std::vector<std::string> out;
  for (auto t : split_tokens(s, ",")) out.emplace_back(t);
  return out;
}

}  // namespace

void run_collect_command(CollectCommand& c, RunContext& ctx) {
  if (c.inputs.empty()) c.inputs.push_back(".");
  if (c.index.empty() && c.table.empty() && c.plot.empty() && !ctx.summary_on_stdout())
    fail(Exit::usage, "", "nothing to do: give --index, --table, --plot or --json");
  if (!c.plot.empty() && (c.x_key.empty() || c.y_keys.empty())) fail(Exit::usage, "", "--plot needs --x and --y");
  // Every output goes to its temporary; all are renamed at the end, once nothing can fail.
  io::OutputSet outputs;
  std::vector<Where> where;
  for (const std::string& w : c.where_specs) where.push_back(parse_where(w));
  const std::vector<Record> records = select(read_summaries(c.inputs), where);
  ctx.mark("read");
  auto& s = ctx.summary();
  s["runs"] = records.size();
  if (!c.index.empty()) {
    outputs.write(c.index, limits::json_text(results_index(records), 2) + "\n");
    s["index"] = c.index;
  }
  if (!c.table.empty()) {
    const bool tsv = c.table.size() > 4 && c.table.substr(c.table.size() - 4) == ".tsv";
    outputs.write(c.table, table(records, comma_list(c.columns), tsv ? '\t' : ','));
    s["table"] = c.table;
  }
  if (!c.plot.empty()) {
    const auto xy = xy_series(records, c.x_key, c.y_keys, comma_list(c.series), c.first_y);
    std::vector<XYLine> lines;
    nlohmann::json drawn = nlohmann::json::array();
    for (const auto& l : xy) {
      lines.push_back({l.label, l.x, l.y});
      drawn.push_back({{"label", l.label}, {"x", l.x}, {"y", l.y}, {"samples", l.samples}});
    }
    std::string yl = c.ylabel;
    if (yl.empty())
      for (std::size_t i = 0; i < c.y_keys.size(); ++i) yl += (i ? ", " : "") + c.y_keys[i];
    const FigureStyle fig = FigureStyle::parse(c.fig_size, c.font_pt, c.dpi);
    const FigureLayout layout =
        plot_xy(outputs.open(c.plot), lines, {c.xlabel.empty() ? c.x_key : c.xlabel, yl, c.title, c.log_x, c.log_y}, fig);
    s["plot"] = {{"file", c.plot}, {"series", drawn}, {"figure", fig.to_json()}, {"layout", layout.to_json()}};
  }
  outputs.commit();
  std::string wrote;
  for (const std::string* f : {&c.index, &c.table, &c.plot})
    if (!f->empty()) wrote += (wrote.empty() ? "" : ", ") + display_output(*f);
  ctx.done(std::to_string(records.size()) + (records.size() == 1 ? " run" : " runs") + (wrote.empty() ? "" : " → " + wrote));
}

}  // namespace tec::commands
