#include "tec/core/limits.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "tec/core/error.hpp"

namespace tec::limits {

int json_depth(std::string_view text, int limit) {
  int depth = 0, deepest = 0;
  bool in_string = false, escaped = false;
  for (const char c : text) {
    if (in_string) {
      if (escaped) escaped = false;
      else if (c == '\\') escaped = true;
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '"') in_string = true;
    else if (c == '{' || c == '[') {
      deepest = std::max(deepest, ++depth);
      if (deepest >= limit) return deepest;
    } else if (c == '}' || c == ']') depth = std::max(0, depth - 1);
  }
  return deepest;
}

int xml_depth(std::string_view text, int limit) {
  int depth = 0, deepest = 0;
  std::size_t i = 0;
  const auto skip_past = [&](std::string_view end) {
    const std::size_t e = text.find(end, i);
    i = e == std::string_view::npos ? text.size() : e + end.size();
  };
  while (i < text.size()) {
    const std::size_t lt = text.find('<', i);
    if (lt == std::string_view::npos) break;
    i = lt + 1;
    const std::string_view rest = text.substr(lt);
    if (rest.substr(0, 4) == "<!--") skip_past("-->");
    else if (rest.substr(0, 9) == "<![CDATA[") skip_past("]]>");
    else if (rest.substr(0, 2) == "<?") skip_past("?>");
    else if (rest.substr(0, 2) == "<!") skip_past(">");
    else if (rest.substr(0, 2) == "</") {
      depth = std::max(0, depth - 1);
      skip_past(">");
    } else {
      // An opening tag: find its end outside quoted attribute values.
      char quote = 0;
      std::size_t j = i;
      for (; j < text.size(); ++j) {
        const char c = text[j];
        if (quote) {
          if (c == quote) quote = 0;
        } else if (c == '"' || c == '\'') quote = c;
        else if (c == '>') break;
      }
      const bool self_closing = j < text.size() && j > i && text[j - 1] == '/';
      i = j < text.size() ? j + 1 : j;
      if (!self_closing) {
        deepest = std::max(deepest, ++depth);
        if (deepest >= limit) return deepest;
      }
    }
  }
  return deepest;
}

nlohmann::json parse_json(std::string_view text, const std::string& file) {
  if (json_depth(text) > kMaxNesting)
    fail(Exit::data, file, "JSON nested deeper than " + std::to_string(kMaxNesting) + " levels");
  try {
    return nlohmann::json::parse(text.begin(), text.end());
  } catch (const nlohmann::json::exception& e) {
    // A syntax error, or a number beyond a double (1e400: out_of_range 406). nlohmann's text
    // is "[json.exception.parse_error.101] parse error at line 1, …": the part after "] ".
    std::string what = e.what();
    const auto close = what.find("] ");
    if (close != std::string::npos) what = what.substr(close + 2);
    fail(Exit::data, file, "not valid JSON: " + what);
  }
}

std::string json_text(const nlohmann::json& j, int indent) {
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

void check_xml_depth(std::string_view text, const std::string& file) {
  if (xml_depth(text) > kMaxNesting)
    fail(Exit::data, file, "XML nested deeper than " + std::to_string(kMaxNesting) + " levels");
}

}  // namespace tec::limits
