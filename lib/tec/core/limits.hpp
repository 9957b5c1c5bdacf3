#pragma once
// Bounds on untrusted input, in one place so tec-formats(5) can list them: every reader checks
// its input against these before a recursive or header-sized step can exhaust the stack,
// the memory or the time.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include <nlohmann/json_fwd.hpp>

namespace tec::limits {

// JSON (summaries, configs, robot specs) and XML (URDF): deeper nesting is refused.
constexpr int kMaxNesting = 256;
// Text formats (XYZ, CSV, logs, configs, PLY/PCD headers): a longer line is refused.
constexpr std::size_t kMaxLine = 1 << 20;
// PLY and PCD headers.
constexpr std::size_t kMaxHeader = 1 << 20;
// A stream (stdin, a FIFO, a device) read to its end: 64 GiB, which stops /dev/zero in
// about a minute rather than never; regular files are read to their stat()ed size.
constexpr std::uint64_t kMaxStream = std::uint64_t(64) << 30;
// Text inputs that are small by nature (configs, URDF, JSON summaries, robot specs).
constexpr std::uint64_t kMaxSmallText = std::uint64_t(256) << 20;
// A --config file: CLI11's parser costs memory quadratic in a section header's depth (an
// 8,000-deep [a.a…] took 2 GB) and grows with every section, so the text is bounded before it
// reaches CLI11. A tool has at most one level of subcommands; a config lists a few dozen keys.
constexpr std::uint64_t kMaxConfigBytes = std::uint64_t(1) << 20;
constexpr std::size_t kMaxConfigLine = std::size_t(64) << 10;
constexpr int kMaxConfigDepth = 4;         // [a.b.c.d]
constexpr int kMaxConfigSections = 256;    // [section] headers in one file
constexpr std::size_t kMaxConfigName = 256;  // characters of a section or key name

// Deepest nesting of {}/[] outside strings; stops counting past `limit`.
int json_depth(std::string_view text, int limit = kMaxNesting + 1);
// Deepest element nesting of an XML text (comments, CDATA, processing instructions and
// declarations skipped; self-closing tags do not nest).
int xml_depth(std::string_view text, int limit = kMaxNesting + 1);

// Parses JSON after the depth check; errors name `file` (Exit::data), with nlohmann's position.
nlohmann::json parse_json(std::string_view text, const std::string& file);
// JSON text of `j` (`indent` as nlohmann's dump) in which bytes that are not UTF-8 (a file
// name, an option value, a bag's frame_id) become U+FFFD instead of an exception: a summary
// is always written.
std::string json_text(const nlohmann::json& j, int indent = -1);
// Refuses (Exit::data, naming `file`) XML nested deeper than kMaxNesting.
void check_xml_depth(std::string_view text, const std::string& file);

}  // namespace tec::limits
