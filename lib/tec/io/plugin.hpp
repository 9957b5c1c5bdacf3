#pragma once
// Modules the tools load on first use, so that a tool which never meets a PCD file or a mesh
// does not load PCL (about a hundred libraries, 60 ms of every start) or assimp (a few ms):
// tec-pcd.so and tec-mesh.so, found in TEC_PLUGIN_DIR, beside the installed tools
// (<libdir>/tec) or in the build tree. Errors cross the module boundary as data.
#include <exception>
#include <string>
#include <vector>

#include "tec/core/error.hpp"

#define TEC_PLUGIN_EXPORT __attribute__((visibility("default")))

namespace tec::io {

// The folders searched, in order (what an error names when a module is missing).
std::vector<std::string> plugin_dirs();

// The addresses of `symbols` in the first module named `file` in plugin_dirs() that has them
// all; empty if none does, with `why` saying what the last candidate lacked.
std::vector<void*> load_plugin(const std::string& file, const std::vector<const char*>& symbols, std::string& why);

// A module that could not be loaded: Exit::internal naming `file`, what `needs` it, the
// folders searched and, when given, `why` the last candidate failed.
[[noreturn]] void fail_without_plugin(const std::string& file, const std::string& needs, const std::string& why);

// A module call's result raised again on the tool's side: nothing for 0, else its code and
// message. In a contained first read only running out of memory is raised (std::bad_alloc,
// which the containment counts against its allowance): the parent meets any other error when
// it reads.
void raise_plugin_error(int code, const std::string& message);
void raise_plugin_out_of_memory(int code, const std::string& message);

// Inside a module: runs f, turning a tec::Error or another exception into its exit code and
// message (0: none), which the tool raises again on its side.
template <class F>
int guarded(const F& f, std::string* message) {
  try {
    f();
    return 0;
  } catch (const Error& e) {
    *message = e.message();
    return int(e.code());
  } catch (const std::exception& e) {
    *message = e.what();
    return int(Exit::internal);
  }
}

}  // namespace tec::io
