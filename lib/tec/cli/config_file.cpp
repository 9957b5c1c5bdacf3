#include "tec/cli/config_file.hpp"

#include <algorithm>
#include <iterator>
#include <map>
#include <utility>

#include "tec/core/error.hpp"
#include "tec/core/limits.hpp"
#include "tec/core/strings.hpp"

namespace tec::cli {
namespace {

// TOML's short escapes, read and written alike: the letter after the backslash, and the
// character it stands for. (\e, TOML 1.1's, is read only: it is written as \u001B.)
constexpr std::pair<char, char> kEscapes[] = {{'b', '\b'}, {'t', '\t'}, {'n', '\n'}, {'f', '\f'},
                                              {'r', '\r'}, {'"', '"'},   {'\\', '\\'}};

bool is_name_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.';
}

std::vector<std::string> split_dots(const std::string& name) {
  std::vector<std::string> parts;
  std::size_t from = 0;
  for (std::size_t dot; (dot = name.find('.', from)) != std::string::npos; from = dot + 1) parts.push_back(name.substr(from, dot - from));
  parts.push_back(name.substr(from));
  return parts;
}

void append_utf8(std::string& out, unsigned long cp) {
  if (cp < 0x80) {
    out += char(cp);
  } else if (cp < 0x800) {
    out += char(0xC0 | (cp >> 6));
    out += char(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += char(0xE0 | (cp >> 12));
    out += char(0x80 | ((cp >> 6) & 0x3F));
    out += char(0x80 | (cp & 0x3F));
  } else {
    out += char(0xF0 | (cp >> 18));
    out += char(0x80 | ((cp >> 12) & 0x3F));
    out += char(0x80 | ((cp >> 6) & 0x3F));
    out += char(0x80 | (cp & 0x3F));
  }
}

// A cursor over the whole text: an [array] may span lines, and errors name the line.
class Reader {
 public:
  Reader(const std::string& text, const std::string& path) : text_(text), path_(path) {}

  std::vector<ConfigEntry> entries() {
    check_line_lengths();
    while (!done()) {
      skip_blank();
      if (done()) break;
      const char c = peek();
      if (c == '\n') {
        next_line();
      } else if (c == '#' || c == ';') {
        skip_to_line_end();
      } else if (c == '[') {
        header();
      } else {
        key_value();
      }
    }
    return std::move(entries_);
  }

 private:
  [[noreturn]] void bad(const std::string& what, int line = 0) const {
    fail(Exit::data, path_, "line " + std::to_string(line ? line : line_) + ": " + what);
  }
  bool done() const { return pos_ >= text_.size(); }
  char peek() const { return text_[pos_]; }
  void next_line() {
    ++pos_;
    ++line_;
  }
  void skip_blank() {
    while (!done() && (peek() == ' ' || peek() == '\t' || peek() == '\r')) ++pos_;
  }
  void skip_to_line_end() {
    while (!done() && peek() != '\n') ++pos_;
  }
  // Blank and a comment to the end of the line: true if nothing else is left on it.
  bool at_line_end() {
    skip_blank();
    if (!done() && peek() == '#') skip_to_line_end();
    return done() || peek() == '\n';
  }
  // Blank lines and comments inside an [array].
  void skip_space_and_comments() {
    for (;;) {
      skip_blank();
      if (done()) return;
      if (peek() == '#') skip_to_line_end();
      else if (peek() == '\n') next_line();
      else return;
    }
  }

  void check_line_lengths() const {
    int line = 1;
    for (std::size_t from = 0; from <= text_.size(); ++line) {
      const std::size_t nl = std::min(text_.find('\n', from), text_.size());
      if (nl - from > limits::kMaxConfigLine)
        bad("a line longer than " + std::to_string(limits::kMaxConfigLine >> 10) + " KiB", line);
      from = nl + 1;
    }
  }

  std::string name(const char* what) {
    const std::size_t from = pos_;
    while (!done() && is_name_char(peek())) ++pos_;
    const std::string n = text_.substr(from, pos_ - from);
    if (n.size() > limits::kMaxConfigName)
      bad(std::string("a ") + what + " longer than " + std::to_string(limits::kMaxConfigName) + " characters");
    if (std::count(n.begin(), n.end(), '.') >= limits::kMaxConfigDepth)
      bad(std::string("a ") + std::string(what).substr(0, std::string(what).find(' ')) + " nested deeper than " +
          std::to_string(limits::kMaxConfigDepth) + " levels");
    return n;
  }

  void header() {
    ++pos_;
    const bool twice = !done() && peek() == '[';  // TOML's [[table]]: read as [table], as CLI11 does
    if (twice) ++pos_;
    skip_blank();
    const std::string n = name("section name");
    skip_blank();
    bool closed = !done() && peek() == ']';
    if (closed) ++pos_;
    if (closed && twice) {
      closed = !done() && peek() == ']';
      if (closed) ++pos_;
    }
    if (!closed || n.empty() || n.front() == '.' || n.back() == '.' || n.find("..") != std::string::npos || !at_line_end())
      bad("a section header is [name]");
    if (++sections_ > limits::kMaxConfigSections) bad("more than " + std::to_string(limits::kMaxConfigSections) + " sections");
    section_ = CLI::detail::to_lower(n) == "default" ? std::vector<std::string>{} : split_dots(n);
  }

  void key_value() {
    const int at = line_;
    const std::size_t from = pos_;
    const std::string k = name("key");
    skip_blank();
    if (done() || peek() != '=') {
      std::size_t end = from;
      while (end < text_.size() && text_[end] != '\n' && end - from < 60) ++end;
      bad("expected key = value, not '" + std::string(trim(std::string_view(text_).substr(from, end - from))) + "'");
    }
    if (k.empty() || k.front() == '.' || k.back() == '.' || k.find("..") != std::string::npos)
      bad("'" + std::string(trim(std::string_view(text_).substr(from, pos_ - from))) + "' is not an option name");
    ++pos_;
    skip_blank();
    if (at_line_end()) bad(k + " has no value");
    ConfigEntry e;
    std::vector<std::string> names = split_dots(k);
    e.key = names.back();
    names.pop_back();
    e.parents = section_;
    e.parents.insert(e.parents.end(), names.begin(), names.end());
    e.line = at;
    e.values = value(k);
    if (!at_line_end()) bad(k + ": text after the value (quote text with spaces; several values go in [a, b])");
    std::string full;
    for (const auto& p : e.parents) full += p + ".";
    full += e.key;
    if (const auto [it, fresh] = first_line_.emplace(full, at); !fresh)
      bad(k + " is given twice (first on line " + std::to_string(it->second) + ")");
    entries_.push_back(std::move(e));
  }

  std::vector<std::string> value(const std::string& key) {
    const char c = peek();
    if (c == '"' || c == '\'') return {quoted(key)};
    if (c == '[') return array(key);
    // A bare number, word or true/false as typed; a,b,c is a list, as CLI11 reads it.
    const std::size_t from = pos_;
    while (!done() && peek() != '\n' && peek() != '#') ++pos_;
    const std::string bare(trim(std::string_view(text_).substr(from, pos_ - from)));
    if (bare.find_first_of(" \t") != std::string::npos)
      bad(key + " = " + bare.substr(0, 60) + ": one value per key (quote text with spaces; several values go in [a, b])");
    std::vector<std::string> values;
    std::size_t start = 0;
    for (std::size_t comma; (comma = bare.find(',', start)) != std::string::npos; start = comma + 1)
      values.push_back(bare.substr(start, comma - start));
    values.push_back(bare.substr(start));
    return values;
  }

  std::vector<std::string> array(const std::string& key) {
    const int opened = line_;
    ++pos_;
    std::vector<std::string> values;
    for (;;) {
      skip_space_and_comments();
      if (done()) bad("an [array] that is never closed", opened);
      if (peek() == ']') break;
      const char c = peek();
      if (c == '[') bad(key + ": an array inside an array");
      if (c == '"' || c == '\'') {
        values.push_back(quoted(key));
      } else {
        const std::size_t from = pos_;
        while (!done() && peek() != ',' && peek() != ']' && peek() != '\n' && peek() != '#') ++pos_;
        const std::string bare(trim(std::string_view(text_).substr(from, pos_ - from)));
        if (bare.empty() || bare.find_first_of(" \t") != std::string::npos)
          bad(key + ": array elements are numbers, words or quoted strings, separated by commas");
        values.push_back(bare);
      }
      skip_space_and_comments();
      if (done()) bad("an [array] that is never closed", opened);
      if (peek() == ',') ++pos_;
      else if (peek() != ']') bad(key + ": array elements are separated by commas");
    }
    ++pos_;
    return values;
  }

  // "basic" with TOML's escapes, or 'literal' as it is; on one line.
  std::string quoted(const std::string& key) {
    const char q = text_[pos_++];
    if (text_.compare(pos_, 2, std::string(2, q)) == 0) bad(key + ": multi-line strings are not read");
    std::string out;
    for (;;) {
      if (done() || peek() == '\n') bad(key + ": unterminated string");
      const char c = text_[pos_++];
      if (c == q) return out;
      if (c != '\\' || q == '\'') {
        out += c;
        continue;
      }
      if (done()) bad(key + ": unterminated string");
      const char e = text_[pos_++];
      const auto* escape = std::find_if(std::begin(kEscapes), std::end(kEscapes), [&](const auto& x) { return x.first == e; });
      if (escape != std::end(kEscapes)) out += escape->second;
      else if (e == 'e') out += '\x1b';
      else if (e == 'u' || e == 'U') out += code_point(key, e == 'u' ? 4 : 8);
      else bad(key + ": unknown escape \\" + std::string(1, e) + " in a string (write \\\\ for a backslash)");
    }
  }

  std::string code_point(const std::string& key, int digits) {
    const std::size_t escape = pos_ - 2;  // the backslash
    unsigned long cp = 0;
    for (int i = 0; i < digits; ++i, ++pos_) {
      const char h = done() ? '\0' : peek();
      const int v = h >= '0' && h <= '9' ? h - '0' : h >= 'a' && h <= 'f' ? h - 'a' + 10 : h >= 'A' && h <= 'F' ? h - 'A' + 10 : -1;
      if (v < 0) bad(key + ": \\u takes 4 hexadecimal digits, \\U 8");
      cp = cp * 16 + unsigned(v);
    }
    if (cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) bad(key + ": " + text_.substr(escape, std::size_t(digits) + 2) + " is not a Unicode character");
    std::string out;
    append_utf8(out, cp);
    return out;
  }

  const std::string& text_;
  const std::string& path_;
  std::size_t pos_ = 0;
  int line_ = 1;
  int sections_ = 0;
  std::vector<std::string> section_;
  std::map<std::string, int> first_line_;
  std::vector<ConfigEntry> entries_;
};

}  // namespace

std::vector<ConfigEntry> parse_config(const std::string& text, const std::string& path) { return Reader(text, path).entries(); }

std::vector<CLI::ConfigItem> ConfigReader::from_config(std::istream&) const {
  std::vector<CLI::ConfigItem> read;
  for (const ConfigEntry& e : entries_) {
    read.emplace_back();
    read.back().parents = e.parents;
    read.back().name = e.key;
    read.back().inputs = e.values;
  }
  return read;
}

std::string toml_text(const std::string& value) {
  const bool number = !value.empty() && value.find_first_not_of("0123456789+-.eE") == std::string::npos && parse_double(value);
  if (number || value == "true" || value == "false") return value;
  std::string out = "\"";
  for (const char c : value) {
    const auto* escape = std::find_if(std::begin(kEscapes), std::end(kEscapes), [&](const auto& x) { return x.second == c; });
    if (escape != std::end(kEscapes)) {
      out += '\\';
      out += escape->first;
    } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      static const char* hex = "0123456789ABCDEF";
      out += "\\u00";
      out += hex[(static_cast<unsigned char>(c) >> 4) & 0xF];
      out += hex[static_cast<unsigned char>(c) & 0xF];
    } else {
      out += c;  // bytes that are not UTF-8 too: read back as they are
    }
  }
  return out + "\"";
}

std::string toml_value(const nlohmann::json& value) {
  if (value.is_string()) return toml_text(value.get<std::string>());
  if (value.is_array()) {
    std::string out = "[";
    for (const auto& v : value) out += (out.size() > 1 ? ", " : "") + toml_value(v);
    return out + "]";
  }
  return value.dump();  // numbers (shortest text that reads back the same double) and booleans
}

}  // namespace tec::cli
