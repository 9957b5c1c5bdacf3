#include <gtest/gtest.h>

#include "tec/io/atomic.hpp"
#include "tec/io/bytes.hpp"
#include "test_util.hpp"

using namespace tec;

TEST(Atomic, CommitRenamesAndLeavesNoTemporary) {
  TempDir d;
  {
    io::AtomicOutput out(d / "a.txt");
    out.write("hello ");
    EXPECT_EQ(d.files(), std::vector<std::string>{"a.txt.tmp." + std::to_string(::getpid())});
    out.write("world");
    out.commit();
  }
  EXPECT_EQ(d.files(), std::vector<std::string>{"a.txt"});
  EXPECT_EQ(io::read_all(d / "a.txt"), "hello world");
}

TEST(Atomic, FailureLeavesExistingFileUntouched) {
  TempDir d;
  io::write_file_atomic(d / "a.txt", "old");
  try {
    io::AtomicOutput out(d / "a.txt");
    out.write("new, half written");
    throw std::runtime_error("simulated failure");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(d.files(), std::vector<std::string>{"a.txt"});
  EXPECT_EQ(io::read_all(d / "a.txt"), "old");
}

TEST(Atomic, MissingOrUnwritableFolder) {
  TempDir d;
  expect_error([&] { io::AtomicOutput out(d / "no/such/dir/a.txt"); }, Exit::cant_create, "does not exist");
  expect_error([&] { io::AtomicOutput out(d.path().string()); }, Exit::cant_create, "is a directory");
  expect_error([&] { io::AtomicOutput out(unwritable_folder(d) + "/a.txt"); }, Exit::cant_create,
               "cannot create output: Permission denied");
}
