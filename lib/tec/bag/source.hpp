#pragma once
// Inside tec-bag's reader: a bag as a list of topics and a stream of messages, whatever wrote
// it — a ROS 1 bag through rosbag_storage, or a ROS 2 bag (MCAP or sqlite3 storage, CDR
// messages) through tec's own reader — decoded into the ROS 1 C++ message types, so the
// import logic (lib/tec/bag/bag.cpp) is one.
#include <geometry_msgs/WrenchStamped.h>
#include <sensor_msgs/JointState.h>
#include <nav_msgs/Path.h>
#include <sensor_msgs/PointCloud2.h>
#include <trajectory_msgs/JointTrajectory.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <new>
#include <string>
#include <vector>

namespace tec::bag::detail {

// A damaged array length in a message makes ROS's deserializer allocate that many elements
// before it finds the message too short: minutes and gigabytes for one flipped byte. Messages
// are read into containers whose allocator refuses any block larger than the bound set for
// the message being read (8 × its serialized size: the widest element, a std::string, takes 32
// bytes against at least 4 serialized), so a lying length fails at once.
extern thread_local std::size_t allocation_bound;

struct DamagedLength : std::bad_alloc {
  const char* what() const noexcept override { return "an array length larger than the message"; }
};

template <typename T>
struct Bounded {
  using value_type = T;
  template <typename U>
  struct rebind {
    using other = Bounded<U>;
  };
  Bounded() = default;
  template <typename U>
  Bounded(const Bounded<U>&) {}
  T* allocate(std::size_t n) {
    if (allocation_bound && n > allocation_bound / sizeof(T)) throw DamagedLength();
    return std::allocator<T>().allocate(n);
  }
  void deallocate(T* p, std::size_t n) { std::allocator<T>().deallocate(p, n); }
  template <typename U>
  bool operator==(const Bounded<U>&) const { return true; }
  template <typename U>
  bool operator!=(const Bounded<U>&) const { return false; }
};

using JointState = sensor_msgs::JointState_<Bounded<void>>;
using WrenchStamped = geometry_msgs::WrenchStamped_<Bounded<void>>;
using PointCloud2 = sensor_msgs::PointCloud2_<Bounded<void>>;
using PointField = sensor_msgs::PointField_<Bounded<void>>;
using JointTrajectory = trajectory_msgs::JointTrajectory_<Bounded<void>>;
using Path = nav_msgs::Path_<Bounded<void>>;

struct Connection {
  std::string topic;
  std::string type;  // as the bag names it: sensor_msgs/JointState (ROS 1), sensor_msgs/msg/JointState (ROS 2)
};

// The ROS 1 spelling of a type name ("sensor_msgs/msg/JointState" → "sensor_msgs/JointState"),
// which topics are matched by.
std::string common_type(const std::string& type);

class Message {
 public:
  virtual ~Message() = default;
  virtual const std::string& topic() const = 0;
  virtual std::int64_t receive_ns() const = 0;
  // The message as that type; null when it is another. Exceptions name what is damaged.
  virtual std::shared_ptr<JointState> joint_state() const = 0;
  virtual std::shared_ptr<WrenchStamped> wrench() const = 0;
  virtual std::shared_ptr<PointCloud2> cloud() const = 0;
  virtual std::shared_ptr<JointTrajectory> trajectory() const = 0;
  virtual std::shared_ptr<Path> path() const = 0;
};

class Source {
 public:
  virtual ~Source() = default;
  virtual std::vector<Connection> connections() = 0;
  // Every message on `topics` (on every topic when empty), in receive-time order.
  virtual void each(const std::vector<std::string>& topics, const std::function<void(const Message&)>& visit) = 0;
  virtual std::string format() const = 0;  // "ROS 1 bag", "ROS 2 bag (mcap)", …
};

// A ROS 1 bag file, or a ROS 2 bag (a directory, or one .mcap / .db3 file); Exit::no_input
// when it cannot be opened.
std::unique_ptr<Source> open_source(const std::string& path);
// The one topic of `type` (ROS 1 spelling: a ROS 2 bag's sensor_msgs/msg/JointState matches
// sensor_msgs/JointState), or the named one, checked to have that type.
std::string pick_topic(Source& bag, const std::string& path, const std::string& wanted, const std::string& type);

// A ROS 2 bag: a directory holding metadata.yaml and its storage files, or one .mcap or .db3
// file. Exit::data (naming the file) for what it cannot read.
std::unique_ptr<Source> open_ros2(const std::string& path);
// Whether `path` is a ROS 2 bag by its first bytes or, for a directory, its contents.
bool is_ros2(const std::string& path);

}  // namespace tec::bag::detail
