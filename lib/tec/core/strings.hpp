#pragma once
// Locale-independent number formatting and parsing (std::to_chars / from_chars), so text
// outputs are identical everywhere and doubles survive a text round trip bit-exactly.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tec {

std::string format_double(double v);  // shortest text that parses back to the same double
// For people, not round trips: printf's %.*f and %.*g, in the C locale tec runs in.
std::string format_fixed(double v, int decimals);
std::string format_significant(double v, int digits);
std::optional<double> parse_double(std::string_view s);
std::optional<long long> parse_int(std::string_view s);
std::string to_lower(std::string s);
bool ends_with(std::string_view s, std::string_view suffix);
bool starts_with(std::string_view s, std::string_view prefix);
std::string_view trim(std::string_view s);
// Splits on any run of the given delimiter characters; no empty tokens.
std::vector<std::string_view> split_tokens(std::string_view s, std::string_view delims = " \t\r");
// & < > " as entities: text and attribute values of XML, SVG and HTML.
std::string xml_escape(std::string_view s);

}  // namespace tec
