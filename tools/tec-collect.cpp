// tec-collect: many runs' JSON summaries into a results index, a table, or a figure.
#include <iostream>

#include "tec/cli/tool.hpp"
#include "tec/core/error.hpp"
#include "tec/core/strings.hpp"
#include "tec/eval/collect.hpp"
#include "tec/eval/outputs.hpp"
#include "tec/eval/plot.hpp"
#include "tec/io/atomic.hpp"

int main(int argc, char** argv) {
  tec::cli::Tool tool("tec-collect", "Collect the JSON summaries of many runs into a results index, a table or an x-y figure");
  std::vector<std::string> inputs, where_specs, y_keys;
  std::string index, table, columns = "file,tool,output", plot, x_key, series, xlabel, ylabel, title;
  bool log_x = false, log_y = false, first_y = false;
  auto& app = tool.app();
  app.add_option("inputs", inputs, "Summaries (--summary files) or folders searched for *.json (default: .)")->type_name("PATH");
  app.add_option("--index", index, "Write the results index (JSON: every run, its tool, output and summary); '-' = stdout")->type_name("FILE");
  app.add_option("--table", table, "Write a table of --columns: CSV, or TSV when FILE ends in .tsv; '-' = stdout")->type_name("FILE");
  app.add_option("--columns", columns, "Dotted keys of the table, comma separated (file = the summary's path)")->capture_default_str();
  app.add_option("--where", where_specs, "Keep runs whose KEY has VALUE (KEY=VALUE) or that have KEY; A|B: either; repeatable: all")->type_name("KEY[=VALUE]");
  app.add_option("--plot", plot, "Draw --y against --x (.png, .pdf or .svg)")->type_name("FILE");
  app.add_option("--x", x_key, "--plot: the x key (e.g. points)");
  app.add_option("--y", y_keys, "--plot: a y key, KEY or KEY=LABEL (e.g. timings.eigs_s=eigenbasis); repeatable, one family of lines each");
  app.add_flag("--first-y", first_y, "--plot: a run counts only for the first --y key it has");
  app.add_option("--series", series, "--plot: one line per value of these keys, comma separated (e.g. k)");
  app.add_flag("--log-x", log_x, "--plot: logarithmic x axis");
  app.add_flag("--log-y", log_y, "--plot: logarithmic y axis");
  app.add_option("--xlabel", xlabel, "--plot: x axis label (default: the x key)");
  app.add_option("--ylabel", ylabel, "--plot: y axis label (default: the y keys)");
  app.add_option("--title", title, "--plot: title");
  std::string fig_size;
  double font_pt = 8, dpi = 300;
  app.add_option("--size", fig_size, "--plot: figure size W,H with a unit in|cm|mm|pt (default 3.5,2.5in)")->type_name("W,H[UNIT]");
  app.add_option("--font-size", font_pt, "--plot: text size (pt)")->capture_default_str();
  app.add_option("--dpi", dpi, "--plot: pixels per inch of a PNG")->capture_default_str();
  for (std::string* out : {&index, &table, &plot}) tool.watch_output(*out);
  return tool.run(argc, argv, [&] {
    if (inputs.empty()) inputs.push_back(".");
    if (index.empty() && table.empty() && plot.empty() && !tool.json())
      tec::fail(tec::Exit::usage, "", "nothing to do: give --index, --table, --plot or --json");
    if (!plot.empty() && (x_key.empty() || y_keys.empty())) tec::fail(tec::Exit::usage, "", "--plot needs --x and --y");
    // Every output goes to its temporary; all are renamed at the end, once nothing can fail.
    tec::eval::OutputSet outputs;
    std::vector<tec::eval::Where> where;
    for (const std::string& w : where_specs) where.push_back(tec::eval::parse_where(w));
    const std::vector<tec::eval::Record> records = tec::eval::select(tec::eval::read_summaries(inputs), where);
    tool.mark("read");
    auto& s = tool.summary();
    s["runs"] = records.size();
    if (!index.empty()) {
      outputs.write(index, tec::eval::results_index(records).dump(2) + "\n");
      s["index"] = index;
    }
    if (!table.empty()) {
      std::vector<std::string> cols;
      for (auto c : tec::split_tokens(columns, ",")) cols.emplace_back(c);
      const bool tsv = table.size() > 4 && table.substr(table.size() - 4) == ".tsv";
      outputs.write(table, tec::eval::table(records, cols, tsv ? '\t' : ','));
      s["table"] = table;
    }
    if (!plot.empty()) {
      std::vector<std::string> keys;
      for (auto k : tec::split_tokens(series, ",")) keys.emplace_back(k);
      const auto xy = tec::eval::xy_series(records, x_key, y_keys, keys, first_y);
      std::vector<tec::eval::XYLine> lines;
      nlohmann::json drawn = nlohmann::json::array();
      for (const auto& l : xy) {
        lines.push_back({l.label, l.x, l.y});
        drawn.push_back({{"label", l.label}, {"x", l.x}, {"y", l.y}, {"samples", l.samples}});
      }
      std::string yl = ylabel;
      if (yl.empty())
        for (std::size_t i = 0; i < y_keys.size(); ++i) yl += (i ? ", " : "") + y_keys[i];
      const tec::eval::FigureStyle fig = tec::eval::FigureStyle::parse(fig_size, font_pt, dpi);
      const tec::eval::FigureLayout layout =
          tec::eval::plot_xy(outputs.open(plot), lines, {xlabel.empty() ? x_key : xlabel, yl, title, log_x, log_y}, fig);
      s["plot"] = {{"file", plot}, {"series", drawn}, {"figure", fig.to_json()}, {"layout", layout.to_json()}};
    }
    outputs.commit();
  });
}
