#pragma once
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <string>

#include "tec/core/error.hpp"

// Runs f, expecting a tec::Error with this exit code whose message contains both parts.
inline void expect_error(const std::function<void()>& f, tec::Exit code, const std::string& part1,
                         const std::string& part2 = "") {
  try {
    f();
    ADD_FAILURE() << "no error thrown; expected one containing '" << part1 << "' and '" << part2 << "'";
  } catch (const tec::Error& e) {
    EXPECT_EQ(int(e.code()), int(code)) << e.message();
    EXPECT_NE(e.message().find(part1), std::string::npos) << e.message();
    EXPECT_NE(e.message().find(part2), std::string::npos) << e.message();
  }
}

// A fresh directory per test, removed afterwards.
class TempDir {
 public:
  TempDir() {
    const auto* t = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string leaf = "tec-test-" + std::string(t->test_suite_name()) + "-" + t->name() + "-" + std::to_string(::getpid());
    std::replace(leaf.begin(), leaf.end(), '/', '_');
    path_ = std::filesystem::temp_directory_path() / leaf;
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }
  // Names of the files left in the directory (to check no temporaries remain).
  std::vector<std::string> files() const {
    std::vector<std::string> out;
    for (const auto& e : std::filesystem::directory_iterator(path_)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }

 private:
  std::filesystem::path path_;
};

// A folder this process cannot create files in. Root ignores permission bits, so root gets
// sysfs, which refuses new files to everyone.
inline std::string unwritable_folder(const TempDir& d) {
  if (::geteuid() == 0) return "/sys";
  const std::string ro = d / "read-only";
  std::filesystem::create_directory(ro);
  std::filesystem::permissions(ro, std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
  return ro;
}
