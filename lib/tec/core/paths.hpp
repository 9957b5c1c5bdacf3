#pragma once
// Where the tools find the data tec ships (share/tec: the robot model, the experiments), so an
// installed tree works wherever it is put: $TEC_SHARE, else next to the running executable as
// installed (bin/../share/tec), else the source tree (a tool run from the build tree).
#include <string>
#include <vector>

namespace tec {

// The folder of the running executable (/proc/self/exe); empty if it cannot be read.
std::string executable_dir();
// Folders to look in, in order: $env_var when set and non-empty, the executable's folder
// joined with `from_executable` (as installed), then `fallback` (the source or build tree).
std::vector<std::string> search_dirs(const char* env_var, const char* from_executable, const char* fallback);
// The candidate share/tec folders, in the order they are tried.
std::vector<std::string> data_dirs();
// The first candidate holding `relative` (robots/panda.urdf); when none does, the installed
// location, so that the error names where it should be.
std::string data_file(const std::string& relative);

}  // namespace tec
