// tec-collect: many runs' JSON summaries into a results index, a table, or a figure. The options
// are declared here; what they do is tec::commands::run_collect_command (lib/tec/commands/collect).
#include "tec/cli/tool.hpp"
#include "tec/commands/collect.hpp"

int main(int argc, char** argv) {
  tec::cli::Tool tool("tec-collect", "Collect the JSON summaries of many runs into a results index, a table or an x-y figure");
  tec::commands::CollectCommand c;
  auto& app = tool.app();
  app.add_option("inputs", c.inputs, "Summaries (--summary files) or folders searched for *.json (default: .)")->type_name("PATH");
  app.add_option("--index", c.index, "Write the results index (JSON: every run, its tool, output and summary); '-' = stdout")->type_name("FILE");
  app.add_option("--table", c.table, "Write a table of --columns: CSV, or TSV when FILE ends in .tsv; '-' = stdout")->type_name("FILE");
  app.add_option("--columns", c.columns, "Dotted keys of the table, comma separated (file = the summary's path)")->capture_default_str();
  app.add_option("--where", c.where_specs, "Keep runs whose KEY has VALUE (KEY=VALUE) or that have KEY; A|B: either; repeatable: all")->type_name("KEY[=VALUE]");
  app.add_option("--plot", c.plot, "Draw --y against --x (.png, .pdf or .svg)")->type_name("FILE");
  app.add_option("--x", c.x_key, "--plot: the x key (e.g. points)");
  app.add_option("--y", c.y_keys, "--plot: a y key, KEY or KEY=LABEL (e.g. timings.eigs_s=eigenbasis); repeatable, one family of lines each");
  app.add_flag("--first-y", c.first_y, "--plot: a run counts only for the first --y key it has");
  app.add_option("--series", c.series, "--plot: one line per value of these keys, comma separated (e.g. k)");
  app.add_flag("--log-x", c.log_x, "--plot: logarithmic x axis");
  app.add_flag("--log-y", c.log_y, "--plot: logarithmic y axis");
  app.add_option("--xlabel", c.xlabel, "--plot: x axis label (default: the x key)");
  app.add_option("--ylabel", c.ylabel, "--plot: y axis label (default: the y keys)");
  app.add_option("--title", c.title, "--plot: title");
  app.add_option("--size", c.fig_size, "--plot: figure size W,H with a unit in|cm|mm|pt (default 3.5,2.5in)")->type_name("W,H[UNIT]");
  app.add_option("--font-size", c.font_pt, "--plot: text size (pt)")->capture_default_str();
  app.add_option("--dpi", c.dpi, "--plot: pixels per inch of a PNG")->capture_default_str();
  for (std::string* out : {&c.index, &c.table, &c.plot}) tool.watch_output(*out);
  return tool.run(argc, argv, [&] { tec::commands::run_collect_command(c, tool); });
}
