// Issue 36's ROS cases (built with tec-bag): small bags that took gigabytes, time or a FIFO's
// patience, storage files named outside the bag, and a colour field read past the point.
#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <sensor_msgs/PointCloud2.h>
#include <sys/stat.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "../ros2/mcap_records.hpp"
#include "../unit/test_util.hpp"
#include "limited.hpp"
#include "run.hpp"
#include "tec/io/atomic.hpp"
#include "tec/io/bytes.hpp"

using namespace untrusted;
namespace fs = std::filesystem;

namespace {

const std::string kHostile = std::string(TEC_TESTDATA) + "/hostile/ros2/";
const std::string kRos2 = std::string(TEC_TESTDATA) + "/ros2/";

using mcap_records::Bytes;
using mcap_records::record;

// An MCAP file with one chunk that states `uncompressed` bytes for `packed`.
std::string mcap_with_chunk(std::uint64_t uncompressed, const std::string& packed) {
  const std::string magic("\x89MCAP0\r\n", 8);
  Bytes chunk;
  chunk.num(std::uint64_t(0)).num(std::uint64_t(1)).num(uncompressed).num(std::uint32_t(0)).str("zstd").num(std::uint64_t(packed.size()));
  return magic + record(0x01, Bytes().str("ros2").str("test").s) + record(0x06, chunk.s + packed) +
         record(0x0F, Bytes().num(std::uint32_t(0)).s) + magic;
}

bool have_python() { return fs::exists("/usr/bin/python3"); }

}  // namespace

// Item 2: a chunk's stated size was trusted (a 64 KiB chunk claiming 4 GiB took 4.2 GB and 8.7 s),
// and chunks of zeros or of empty messages were expanded and indexed whole (1 GiB of zeros in
// 36 KB; 84 KB of empty messages took 2.1 GB). A chunk expands to at most 256 MiB and 1100 times
// its size, its zstd frame must agree, all checked before anything is allocated.
TEST(CliUntrustedBag, McapChunksAreBoundedBeforeTheyAreExpanded) {
  TempDir d;
  struct Case {
    std::string file, what;
  };
  tec::io::write_file_atomic(d / "claims-4gib.mcap", mcap_with_chunk(std::uint64_t(4) << 30, std::string(65536, 'x')));
  tec::io::write_file_atomic(d / "claims-100mib.mcap", mcap_with_chunk(std::uint64_t(100) << 20, std::string(65536, 'x')));
  tec::io::write_file_atomic(d / "frame-lies.mcap", mcap_with_chunk(65536, std::string("\x28\xb5\x2f\xfd\x20\x10", 6) + std::string(64, 'x')));
  const std::vector<Case> cases = {
      {d / "claims-4gib.mcap", "a chunk claims 4294967296 bytes, more than the 256 MiB a chunk may expand to"},
      {d / "claims-100mib.mcap", "more than 1100 times its size"},
      {d / "frame-lies.mcap", "a zstd chunk whose frame holds 16 bytes, not the 65536 it states"},
      {kHostile + "mcap-zeros-1gib.mcap", "a chunk claims 1073741824 bytes, more than the 256 MiB"},
      {kHostile + "mcap-empty-messages.mcap", "more than 1100 times its size"},
  };
  for (const Case& c : cases)
    for (const char* command : {"list", "log"}) {
      std::vector<std::string> args{command, c.file};
      if (std::string(command) == "log") args.insert(args.end(), {"-o", d / "o.h5"});
      const RunResult r = run_limited("tec-bag", args, 384, 30);
      EXPECT_EQ(r.status, 65) << c.file << " " << command << ": " << r.err;
      expect_one_line(r, "tec-bag", c.file, c.what);
    }
  EXPECT_FALSE(fs::exists(d / "o.h5"));
}

// Item 2: a .db3 whose topics or messages table is a recursive VIEW ran for ever (12.5 GB at
// 60 s, temporary files growing); the two must be tables, and the queries read nothing else.
TEST(CliUntrustedBag, ADb3WhoseTablesAreViewsIsRefused) {
  if (!have_python()) GTEST_SKIP() << "no /usr/bin/python3 (with sqlite3) to write the database";
  TempDir d;
  for (const char* table : {"messages", "topics"}) {
    const std::string db = d / (std::string(table) + ".db3");
    fs::copy_file(kRos2 + "spec_db3/spec_db3_0.db3", db, fs::copy_options::overwrite_existing);
    const std::string sql = std::string("ALTER TABLE ") + table + " RENAME TO old; CREATE VIEW " + table +
                            " AS WITH RECURSIVE r(x) AS (SELECT 1 UNION ALL SELECT x + 1 FROM r) SELECT * FROM old, r;";
    ASSERT_EQ(run_tool("/usr/bin/python3", {"-c", "import sqlite3, sys; c = sqlite3.connect(sys.argv[1]); c.executescript(sys.argv[2]); c.commit()", db, sql}).status, 0);
    const RunResult r = run_limited("tec-bag", {"list", db}, 384, 30);
    EXPECT_EQ(r.status, 65) << table << ": " << r.err;
    expect_one_line(r, "tec-bag", db, std::string("damaged ROS 2 bag: '") + table + "' is a view, not a table");
  }
}

// Items 2 and 8: metadata.yaml as a link to /dev/zero took 1.08 GB; a FIFO as a listed storage
// file hung; metadata naming ../o.db3 read a file outside the bag. Each is one line now.
TEST(CliUntrustedBag, MetadataAndStorageFilesMustBeSmallRegularAndInsideTheBag) {
  TempDir d;
  const auto bag_with = [&](const std::string& name, const std::string& listed) {
    const std::string dir = d / name;
    fs::create_directory(dir);
    std::string meta = tec::io::read_all(kRos2 + "spec_mcap/metadata.yaml");
    const std::string original = "spec_mcap_0.mcap";
    for (std::size_t at; (at = meta.find(original)) != std::string::npos;) meta.replace(at, original.size(), listed);
    tec::io::write_file_atomic(dir + "/metadata.yaml", meta);
    return dir;
  };
  const std::string zero = d / "zero";
  fs::create_directory(zero);
  fs::create_symlink("/dev/zero", zero + "/metadata.yaml");
  RunResult r = run_limited("tec-bag", {"list", zero}, 384, 30);
  EXPECT_EQ(r.status, 65) << r.err;
  expect_one_line(r, "tec-bag", zero + "/metadata.yaml", "not a regular file");
  const std::string fifo = bag_with("fifo", "f.mcap");
  ASSERT_EQ(::mkfifo((fifo + "/f.mcap").c_str(), 0600), 0);
  r = run_limited("tec-bag", {"list", fifo}, 384, 30);
  EXPECT_EQ(r.status, 65) << r.err;
  expect_one_line(r, "tec-bag", fifo + "/f.mcap", "not a regular file (a pipe or a device)");
  fs::copy_file(kRos2 + "spec_mcap/spec_mcap_0.mcap", d / "o.mcap");
  const std::string out = bag_with("out", "../o.mcap");
  r = run_limited("tec-bag", {"list", out}, 384, 30);
  EXPECT_EQ(r.status, 65) << r.err;
  expect_one_line(r, "tec-bag", out, "metadata.yaml names '../o.mcap', which is outside the bag's folder");
  const std::string link = bag_with("link", "l.mcap");
  fs::create_symlink(d / "o.mcap", link + "/l.mcap");
  r = run_limited("tec-bag", {"list", link}, 384, 30);
  EXPECT_EQ(r.status, 65) << r.err;
  expect_one_line(r, "tec-bag", link, "metadata.yaml names 'l.mcap', which is outside the bag's folder");
  // The same bag with its file inside is read.
  fs::copy_file(d / "o.mcap", bag_with("good", "o.mcap") + "/o.mcap");
  r = run_limited("tec-bag", {"list", d / "good"}, 384, 30);
  EXPECT_EQ(r.status, 0) << r.err;
}

// Items 2 and 9: a valid bag on a pipe (<(cat b.mcap)) was "not a readable ROS bag"; a FIFO
// nobody writes to hung; `tec-bag list - < /dev/zero` filled $TMPDIR (5.4 GB in 5 s). A pipe is
// copied like stdin once its first bytes are a bag's; anything else fails at once, leaving nothing.
TEST(CliUntrustedBag, PipesAreCopiedOnlyWhenTheyHoldABag) {
  TempDir d;
  const std::string tmp = d / "tmp";
  fs::create_directory(tmp);
  const std::vector<std::string> env{"TMPDIR=" + tmp};
  const RunResult direct = run_tool("tec-bag", {"list", kRos2 + "spec_lz4.mcap"});
  ASSERT_EQ(direct.status, 0) << direct.err;
  RunResult r = run_tool("/bin/bash", {"-c", quoted(tool_path("tec-bag")) + " list <(cat " + quoted(kRos2 + "spec_lz4.mcap") + ")"}, "", "", env);
  EXPECT_EQ(r.status, 0) << r.err;
  const auto listing = [](const std::string& out) { return out.substr(out.find(" (ROS 2 bag")); };  // after the name
  EXPECT_EQ(listing(r.out), listing(direct.out));
  r = run_limited("tec-bag", {"list", "-"}, 384, 20, "< /dev/zero", env);
  EXPECT_EQ(r.status, 65) << r.err;
  expect_one_line(r, "tec-bag", "<stdin>", "not a ROS bag");
  ASSERT_EQ(::mkfifo((d / "fifo").c_str(), 0600), 0);
  r = run_limited("tec-bag", {"list", d / "fifo"}, 384, 20, "", env);
  EXPECT_EQ(r.status, 65) << r.err;
  expect_one_line(r, "tec-bag", d / "fifo", "not a ROS bag");
  EXPECT_TRUE(fs::is_empty(tmp));
}

// Item 6: a PointCloud2 whose rgb field is declared INT8 at the point's last byte was read as
// four bytes, past the point (valgrind: invalid read). A colour field of another width is refused.
TEST(CliUntrustedBag, AColourFieldNarrowerThanItsPackingIsRefused) {
  TempDir d;
  sensor_msgs::PointCloud2 c;
  c.header.frame_id = "camera";
  c.header.stamp = ros::Time(1, 0);
  c.width = 1;
  c.height = 1;
  for (const auto& [name, offset, type] : {std::tuple<const char*, std::uint32_t, std::uint8_t>{"x", 0, sensor_msgs::PointField::FLOAT32},
                                           {"y", 4, sensor_msgs::PointField::FLOAT32},
                                           {"z", 8, sensor_msgs::PointField::FLOAT32},
                                           {"rgb", 15, sensor_msgs::PointField::INT8}}) {
    sensor_msgs::PointField f;
    f.name = name;
    f.offset = offset;
    f.datatype = type;
    f.count = 1;
    c.fields.push_back(f);
  }
  c.point_step = 16;
  c.row_step = 16;
  c.data.assign(16, 0);
  {
    rosbag::Bag bag(d / "c.bag", rosbag::bagmode::Write);
    bag.write("/points", c.header.stamp, c);
  }
  const RunResult r = run_tool("tec-bag", {"cloud", d / "c.bag", "-o", d / "c.ply"});
  EXPECT_EQ(r.status, 65) << r.err;
  expect_one_line(r, "tec-bag", d / "c.bag", "colour field rgb is not 4 bytes");
  EXPECT_FALSE(fs::exists(d / "c.ply"));
}
