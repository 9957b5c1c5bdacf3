#pragma once
// Whole-input reads: parsers work on memory, so "-" (stdin, a pipe) and files behave alike
// and a header's counts can be checked against the bytes that really exist.
#include <string>

namespace tec::io {

// Reads all of `path` ("-" = stdin). Missing or unreadable: Exit::no_input; read error: Exit::io.
std::string read_all(const std::string& path);
// The first n bytes (fewer if the file is shorter), for format detection without reading all.
std::string read_head(const std::string& path, std::size_t n);

}  // namespace tec::io
