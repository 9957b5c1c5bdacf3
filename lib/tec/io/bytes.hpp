#pragma once
// Whole-input reads: parsers work on memory, so "-" (stdin, a pipe) and files behave alike
// and a header's counts can be checked against the bytes that really exist.
#include <string>

namespace tec::io {

// Reads all of `path` ("-" = stdin). Missing or unreadable: Exit::no_input; read error: Exit::io.
std::string read_all(const std::string& path);

}  // namespace tec::io
