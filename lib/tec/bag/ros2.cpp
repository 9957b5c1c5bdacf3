// ROS 2 bags: rosbag2's storage formats (MCAP, the default since Iron; sqlite3, Foxy to Humble)
// holding CDR-encoded messages, as one Source. Debian packages no ROS 2 library, so the reader
// is tec's own: the formats are cdr, mcap and db3 beside this file.
#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tec/bag/cdr.hpp"
#include "tec/bag/db3.hpp"
#include "tec/bag/mcap.hpp"
#include "tec/bag/source.hpp"
#include "tec/core/error.hpp"
#include "tec/core/limits.hpp"
#include "tec/core/strings.hpp"
#include "tec/io/bytes.hpp"

namespace tec::bag::detail {
namespace {

namespace fs = std::filesystem;

constexpr std::uint64_t kMaxMetadataBytes = std::uint64_t(1) << 20;

class Ros2Message : public Message {
 public:
  Ros2Message(const Channel& ch, std::int64_t ns, const std::string& bytes) : ch_(ch), ns_(ns), bytes_(bytes) {}
  const std::string& topic() const override { return ch_.topic; }
  std::int64_t receive_ns() const override { return ns_; }
  std::shared_ptr<JointState> joint_state() const override { return as("sensor_msgs/JointState", decode_joint_state); }
  std::shared_ptr<WrenchStamped> wrench() const override { return as("geometry_msgs/WrenchStamped", decode_wrench); }
  std::shared_ptr<PointCloud2> cloud() const override { return as("sensor_msgs/PointCloud2", decode_cloud); }
  std::shared_ptr<JointTrajectory> trajectory() const override { return as("trajectory_msgs/JointTrajectory", decode_trajectory); }
  std::shared_ptr<Path> path() const override { return as("nav_msgs/Path", decode_path); }

 private:
  template <typename F>
  auto as(const char* type, F decode) const -> decltype(decode(std::string())) {
    if (common_type(ch_.type) != type) return nullptr;
    if (ch_.encoding != "cdr") throw Damaged(ch_.topic + " is encoded as '" + ch_.encoding + "', not cdr");
    try {
      return decode(bytes_);
    } catch (const Damaged& e) {
      throw Damaged("a message on " + ch_.topic + ": " + e.what());
    }
  }
  const Channel& ch_;
  std::int64_t ns_;
  const std::string& bytes_;
};

std::string head_of(const std::string& path, std::size_t n) {
  std::ifstream f(path, std::ios::binary);
  std::string s(n, '\0');
  f.read(s.data(), std::streamsize(n));
  s.resize(std::size_t(f.gcount()));
  return s;
}

bool is_mcap(const std::string& path) { return head_of(path, 8) == std::string("\x89MCAP0\r\n", 8); }
bool is_db3(const std::string& path) { return head_of(path, 16) == std::string("SQLite format 3\0", 16); }

// The storage files of a bag directory: metadata.yaml's relative_file_paths, or else every
// .mcap/.db3 file in it, by name.
// metadata.yaml is a few kilobytes: bounded (a link to /dev/zero ends here), a regular file.
std::string metadata_text(const fs::path& meta) {
  if (!io::is_regular_file(meta.string()))
    fail(Exit::data, meta.string(), "not a regular file (a bag's metadata.yaml is a small text file)");
  io::ReadLimits lim;
  lim.max_bytes = kMaxMetadataBytes;
  lim.max_line = limits::kMaxConfigLine;
  lim.what = "a bag's metadata.yaml";
  return io::read_all(meta.string(), lim);
}

// A storage file metadata.yaml names, inside the bag's folder: rosbag2 stores names relative to
// it, so a name that leaves it (../x.db3, a link out) is refused rather than read.
std::string inside(const std::string& dir, const std::string& name) {
  std::error_code ec;
  const fs::path root = fs::canonical(dir, ec);
  const fs::path file = fs::weakly_canonical(fs::path(dir) / name, ec);
  const auto [r, f] = std::mismatch(root.begin(), root.end(), file.begin(), file.end());
  if (ec || r != root.end() || f == file.end())
    fail(Exit::data, dir, "metadata.yaml names '" + name + "', which is outside the bag's folder");
  return (fs::path(dir) / name).string();
}

std::vector<std::string> storage_files(const std::string& dir) {
  std::vector<std::string> files;
  const fs::path meta = fs::path(dir) / "metadata.yaml";
  std::error_code ec;
  if (fs::exists(fs::symlink_status(meta, ec))) {
    std::istringstream in(metadata_text(meta));
    std::string line;
    bool in_list = false;
    while (std::getline(in, line)) {
      const std::string_view t = trim(line);
      if (starts_with(t, "compression_mode:")) {
        std::string mode(trim(t.substr(17)));
        mode.erase(std::remove(mode.begin(), mode.end(), '"'), mode.end());
        mode.erase(std::remove(mode.begin(), mode.end(), '\''), mode.end());
        if (!mode.empty() && mode != "NONE" && mode != "none")
          fail(Exit::data, dir, "compressed by rosbag2 (compression_mode " + mode + "): run 'ros2 bag decompress' on it first");
      }
      if (starts_with(t, "relative_file_paths:")) {
        in_list = true;
        continue;
      }
      if (in_list) {
        if (starts_with(t, "- ")) {
          std::string name(trim(t.substr(2)));
          if (name.size() >= 2 && (name.front() == '"' || name.front() == '\'')) name = name.substr(1, name.size() - 2);
          files.push_back(inside(dir, name));
          continue;
        }
        in_list = false;
      }
    }
  }
  if (files.empty()) {
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file() && (e.path().extension() == ".mcap" || e.path().extension() == ".db3")) files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
  }
  if (files.empty()) fail(Exit::data, dir, "a directory without metadata.yaml or .mcap/.db3 files: not a ROS 2 bag");
  for (const std::string& f : files)
    if (!fs::exists(f)) fail(Exit::data, dir, "metadata.yaml names " + fs::path(f).filename().string() + ", which is not there");
  return files;
}

class Ros2Source : public Source {
 public:
  explicit Ros2Source(const std::string& path) {
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) files_ = storage_files(path);
    else files_ = {path};
    for (const std::string& f : files_) {
      // Seeking, and a FIFO would block the first read: tec-bag copies "-" and pipes to a file.
      if (!io::is_regular_file(f))
        fail(Exit::data, f, "not a regular file (a pipe or a device): a ROS 2 storage file is read by seeking (give a bag as - to copy it first)");
      if (is_mcap(f)) kinds_.push_back("mcap");
      else if (is_db3(f)) kinds_.push_back("sqlite3");
      else fail(Exit::data, f, "neither MCAP nor sqlite3: not a ROS 2 bag's storage file");
    }
    mcaps_.resize(files_.size());
  }

  std::string format() const override {
    return "ROS 2 bag (" + kinds_[0] + (files_.size() > 1 ? ", " + std::to_string(files_.size()) + " files" : "") + ")";
  }

  std::vector<Connection> connections() override {
    std::vector<Connection> out;
    const auto add = [&](const Channel& c) {
      for (const Connection& o : out)
        if (o.topic == c.topic) return;
      out.push_back({c.topic, c.type});
    };
    for (std::size_t k = 0; k < files_.size(); ++k)
      guard(files_[k], [&] {
        if (kinds_[k] == "mcap") {
          for (const auto& [id, c] : mcap(k).channels) add(c);
        } else {
          const Db3 d(files_[k]);
          for (const auto& [id, c] : d.topics) add(c);
        }
      });
    return out;
  }

  void each(const std::vector<std::string>& topics, const std::function<void(const Message&)>& visit) override {
    const auto wanted = [&](const std::string& t) { return topics.empty() || std::find(topics.begin(), topics.end(), t) != topics.end(); };
    for (std::size_t k = 0; k < files_.size(); ++k)
      guard(files_[k], [&] {
        if (kinds_[k] == "mcap") {
          Mcap& m = mcap(k);
          std::vector<const Mcap::Entry*> order;
          for (const Mcap::Entry& e : m.entries)
            if (wanted(m.channels[e.channel].topic)) order.push_back(&e);
          std::stable_sort(order.begin(), order.end(), [](const Mcap::Entry* a, const Mcap::Entry* b) { return a->ns < b->ns; });
          for (const Mcap::Entry* e : order) visit(Ros2Message(m.channels[e->channel], e->ns, m.data(*e)));
        } else {
          Db3 d(files_[k]);
          d.each([&](const Channel& c, std::int64_t ns, const std::string& data) {
            if (wanted(c.topic)) visit(Ros2Message(c, ns, data));
          });
        }
      });
  }

 private:
  template <typename F>
  void guard(const std::string& file, F&& f) {
    try {
      f();
    } catch (const Damaged& e) {
      fail(Exit::data, file, std::string("damaged ROS 2 bag: ") + e.what());
    } catch (const std::bad_alloc&) {
      fail(Exit::data, file, "damaged ROS 2 bag: a length asks for more memory than there is");
    }
  }
  // An MCAP file's index is made once (a pass that decompresses every chunk) and kept for
  // the reads that follow (topics, then messages).
  Mcap& mcap(std::size_t k) {
    if (!mcaps_[k]) mcaps_[k] = std::make_unique<Mcap>(files_[k]);
    return *mcaps_[k];
  }
  std::vector<std::string> files_, kinds_;
  std::vector<std::unique_ptr<Mcap>> mcaps_;
};

}  // namespace

std::string common_type(const std::string& type) {
  const auto at = type.find("/msg/");
  return at == std::string::npos ? type : type.substr(0, at) + "/" + type.substr(at + 5);
}

bool is_ros2(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return false;
  if (S_ISDIR(st.st_mode)) return true;  // storage_files() says what is missing
  if (!S_ISREG(st.st_mode)) return false;  // reading a FIFO's head here would lose it
  return is_mcap(path) || is_db3(path);
}

std::unique_ptr<Source> open_ros2(const std::string& path) { return std::make_unique<Ros2Source>(path); }

}  // namespace tec::bag::detail
