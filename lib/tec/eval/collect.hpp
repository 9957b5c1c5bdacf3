#pragma once
// Collecting many runs: the JSON summaries the tools write with --summary, read from files or
// folders, flattened to dotted keys ("timings.eigs_s", "parameters.alpha"), turned into a
// results index, a table, or x–y series for a figure (the timing study's time against n_P).
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace tec::eval {

struct Record {
  std::string file;                          // the summary's path
  nlohmann::json summary;                    // as written
  std::map<std::string, nlohmann::json> flat;  // dotted key -> scalar (arrays of scalars kept whole)
};

// Every *.json under each path (a folder is searched recursively), in path order; a path
// that is a file is read whatever its name. A file that is not a JSON object is an error
// naming it (Exit::data); a path that does not exist, Exit::no_input.
std::vector<Record> read_summaries(const std::vector<std::string>& paths);

// Nested objects to dotted keys; arrays are kept as values.
std::map<std::string, nlohmann::json> flatten(const nlohmann::json& j);

// The value of a flattened key as text for tables and labels: strings as they are, numbers
// shortest round-trip, arrays joined by ','; "" when absent. Two keys are the summary file's:
// "file" (its path) and "dir" (the name of its folder: one family per folder).
std::string text_of(const Record& r, const std::string& key);

// KEY=VALUE (the value compared as text_of gives it) or KEY (present); alternatives joined
// by '|' (KEY=A|OTHER=B: either holds). Several Where must all hold.
struct Where {
  struct Term {
    std::string key, value;
    bool any = false;
  };
  std::vector<Term> alternatives;
};
Where parse_where(const std::string& spec);
std::vector<Record> select(std::vector<Record> records, const std::vector<Where>& where);

// The index of a set of runs: {"count", "tools": {tool: count}, "runs": [{"file", "tool",
// "output", "summary"}]}.
nlohmann::json results_index(const std::vector<Record>& records);

// CSV (or TSV with tab) with a header row; fields with the separator, quotes or newlines quoted.
std::string table(const std::vector<Record>& records, const std::vector<std::string>& columns, char sep = ',');

// Series for an x–y figure: one per y key and per distinct value of the series keys (in
// natural order of their labels: k=25 before k=100); the points sorted by x; several records at one x give their median (repeated timings). A y key
// may carry a label, KEY=LABEL. With `first_y`, a record counts only for the first y key it
// has (runs of two kinds, each timed under its own key).
struct XYSeries {
  std::string label;
  std::vector<double> x, y;
  std::vector<int> samples;  // how many records each point's median took
};
std::vector<XYSeries> xy_series(const std::vector<Record>& records, const std::string& x_key,
                                const std::vector<std::string>& y_keys, const std::vector<std::string>& series_keys,
                                bool first_y = false);

}  // namespace tec::eval
