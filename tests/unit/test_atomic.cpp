#include <gtest/gtest.h>

#include "tec/io/atomic.hpp"
#include "tec/io/bytes.hpp"
#include "test_util.hpp"

#include <sys/stat.h>

#include <thread>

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

TEST(Atomic, DevicesAreWrittenInPlaceNotReplaced) {
  // Renaming a temporary over /dev/null would replace the device node (as root).
  struct stat before {};
  ASSERT_EQ(::stat("/dev/null", &before), 0);
  io::write_file_atomic("/dev/null", "discarded");
  struct stat after {};
  ASSERT_EQ(::stat("/dev/null", &after), 0);
  EXPECT_TRUE(S_ISCHR(after.st_mode));
  EXPECT_EQ(after.st_rdev, before.st_rdev);
  TempDir d;
  ASSERT_EQ(::mkfifo((d / "fifo").c_str(), 0600), 0);
  std::string got;
  std::thread reader([&] { got = io::read_all(d / "fifo"); });
  io::write_file_atomic(d / "fifo", "through a pipe");
  reader.join();
  EXPECT_EQ(got, "through a pipe");
  EXPECT_EQ(d.files(), std::vector<std::string>{"fifo"});
}

TEST(Atomic, MissingOrUnwritableFolder) {
  TempDir d;
  expect_error([&] { io::AtomicOutput out(d / "no/such/dir/a.txt"); }, Exit::cant_create, "does not exist");
  expect_error([&] { io::AtomicOutput out(d.path().string()); }, Exit::cant_create, "is a directory");
  expect_error([&] { io::AtomicOutput out(unwritable_folder(d) + "/a.txt"); }, Exit::cant_create,
               "cannot create output: Permission denied");
}
