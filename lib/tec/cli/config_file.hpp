#pragma once
// Config files (--config, --print-config): the subset of TOML the tools read and write.
// tec reads them itself rather than through CLI11's reader, which (2.1.2) cuts a value at the
// first '#' even inside quotes, keeps backslashes as typed and splits unquoted text at ','
// and at spaces: no quoting made "a # b" or a tab read back as written. Here basic strings
// ("...") take TOML's escapes, literal strings ('...') none, and what --print-config writes
// reads back as the same values.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace tec::cli {

// One key = value line: the section's and the dotted key's names, the values as text (a
// bare word or number exactly as typed, a string unescaped; several for an [array] or a
// bare a,b,c as CLI11 reads it).
struct ConfigEntry {
  std::vector<std::string> parents;
  std::string key;
  std::vector<std::string> values;
  int line = 0;
};

// The entries of a config file's text, in order; a malformed or oversized file fails
// (Exit::data) naming `path` and the line. The bounds are limits::kMaxConfig*.
std::vector<ConfigEntry> parse_config(const std::string& text, const std::string& path);

// CLI11's config reader replaced by the entries parse_config read (and checked) once, so
// what CLI11 applies is what was checked, even if the file changed since.
class ConfigReader : public CLI::ConfigBase {
 public:
  explicit ConfigReader(std::vector<ConfigEntry> entries) : entries_(std::move(entries)) {}
  std::vector<CLI::ConfigItem> from_config(std::istream& ignored) const override;

 private:
  std::vector<ConfigEntry> entries_;
};

// A value as parse_config reads it back: a number or true/false as it is, other text as a
// TOML basic string with escapes, an array as [a, b]; JSON values (resolved options) alike.
std::string toml_text(const std::string& value);
std::string toml_value(const nlohmann::json& value);

}  // namespace tec::cli
