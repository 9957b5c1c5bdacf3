#include "tec/core/error.hpp"

namespace tec {

std::string Error::message() const {
  if (file_.empty()) return what();
  return file_ + ": " + what();
}

void fail(Exit code, const std::string& file, const std::string& what) { throw Error(code, file, what); }

std::string display_input(const std::string& path) { return path == "-" ? "<stdin>" : path; }
std::string display_output(const std::string& path) { return path == "-" ? "<stdout>" : path; }

}  // namespace tec
