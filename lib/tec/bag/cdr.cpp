#include "tec/bag/cdr.hpp"

#include <algorithm>

namespace tec::bag::detail {
namespace {

// ---- CDR (XCDR1, the encoding rmw_fastrtps and rmw_cyclonedds write): a 4-byte
// encapsulation header, then fields aligned to their size from the end of that header.
class Cdr {
 public:
  explicit Cdr(const std::string& bytes) : p_(reinterpret_cast<const std::uint8_t*>(bytes.data())), n_(bytes.size()) {
    if (n_ < 4) throw Damaged("a CDR message of " + std::to_string(n_) + " bytes (no encapsulation header)");
    if (p_[0] != 0 || p_[1] > 1)
      throw Damaged("CDR encapsulation " + std::to_string(p_[0]) + "," + std::to_string(p_[1]) +
                    " (only plain CDR, big or little endian, is read)");
    swap_ = p_[1] == 0;  // 0: big endian
    at_ = 4;
  }
  template <typename T>
  T get() {
    align(sizeof(T));
    need(sizeof(T));
    std::uint8_t b[sizeof(T)];
    std::memcpy(b, p_ + at_, sizeof(T));
    if (swap_) std::reverse(b, b + sizeof(T));
    at_ += sizeof(T);
    T v;
    std::memcpy(&v, b, sizeof(T));
    return v;
  }
  // A sequence's length, checked against the bytes left at `element` bytes each at least.
  std::uint32_t count(std::size_t element) {
    const auto c = get<std::uint32_t>();
    if (element && std::uint64_t(c) * element > n_ - at_)
      throw Damaged("a sequence of " + std::to_string(c) + " elements in " + std::to_string(n_ - at_) + " bytes");
    return c;
  }
  template <typename S>
  void string(S& out) {
    const std::uint32_t len = count(1);  // with its terminating NUL
    out.assign(reinterpret_cast<const char*>(p_ + at_), len ? len - 1 : 0);
    at_ += len;
  }
  const std::uint8_t* bytes(std::size_t len) {
    need(len);
    const std::uint8_t* b = p_ + at_;
    at_ += len;
    return b;
  }

 private:
  void align(std::size_t a) {
    const std::size_t off = (at_ - 4 + a - 1) / a * a;
    at_ = std::min(n_, 4 + off);
  }
  void need(std::size_t k) const {
    if (k > n_ - at_) throw Damaged("the message ends " + std::to_string(k - (n_ - at_)) + " bytes early");
  }
  const std::uint8_t* p_;
  std::size_t n_, at_ = 0;
  bool swap_ = false;
};

template <typename H>
void header(Cdr& c, H& h) {
  const auto sec = c.get<std::int32_t>();
  const auto nsec = c.get<std::uint32_t>();
  if (sec < 0 || nsec >= 1000000000u) throw Damaged("a header stamp of " + std::to_string(sec) + " s " + std::to_string(nsec) + " ns");
  h.stamp.sec = std::uint32_t(sec);
  h.stamp.nsec = nsec;
  c.string(h.frame_id);
}

template <typename V>
void doubles(Cdr& c, V& v) {
  const std::uint32_t k = c.count(8);
  v.resize(k);
  for (std::uint32_t i = 0; i < k; ++i) v[i] = c.get<double>();
}

}  // namespace

std::shared_ptr<JointState> decode_joint_state(const std::string& b) {
  Cdr c(b);
  auto m = std::make_shared<JointState>();
  header(c, m->header);
  const std::uint32_t names = c.count(4);
  m->name.resize(names);
  for (auto& n : m->name) c.string(n);
  doubles(c, m->position);
  doubles(c, m->velocity);
  doubles(c, m->effort);
  return m;
}

std::shared_ptr<WrenchStamped> decode_wrench(const std::string& b) {
  Cdr c(b);
  auto m = std::make_shared<WrenchStamped>();
  header(c, m->header);
  for (auto* v : {&m->wrench.force, &m->wrench.torque}) {
    v->x = c.get<double>();
    v->y = c.get<double>();
    v->z = c.get<double>();
  }
  return m;
}

std::shared_ptr<PointCloud2> decode_cloud(const std::string& b) {
  Cdr c(b);
  auto m = std::make_shared<PointCloud2>();
  header(c, m->header);
  m->height = c.get<std::uint32_t>();
  m->width = c.get<std::uint32_t>();
  const std::uint32_t fields = c.count(13);
  m->fields.resize(fields);
  for (auto& f : m->fields) {
    c.string(f.name);
    f.offset = c.get<std::uint32_t>();
    f.datatype = c.get<std::uint8_t>();
    f.count = c.get<std::uint32_t>();
  }
  m->is_bigendian = c.get<std::uint8_t>();
  m->point_step = c.get<std::uint32_t>();
  m->row_step = c.get<std::uint32_t>();
  const std::uint32_t k = c.count(1);
  const std::uint8_t* data = c.bytes(k);
  m->data.assign(data, data + k);
  m->is_dense = c.get<std::uint8_t>();
  return m;
}

std::shared_ptr<JointTrajectory> decode_trajectory(const std::string& b) {
  Cdr c(b);
  auto m = std::make_shared<JointTrajectory>();
  header(c, m->header);
  m->joint_names.resize(c.count(4));
  for (auto& n : m->joint_names) c.string(n);
  m->points.resize(c.count(24));  // four empty sequences and a duration
  for (auto& p : m->points) {
    doubles(c, p.positions);
    doubles(c, p.velocities);
    doubles(c, p.accelerations);
    doubles(c, p.effort);
    const auto sec = c.get<std::int32_t>();
    const auto nsec = c.get<std::uint32_t>();
    if (nsec >= 1000000000u) throw Damaged("a time_from_start of " + std::to_string(nsec) + " ns");
    p.time_from_start.sec = sec;
    p.time_from_start.nsec = std::int32_t(nsec);
  }
  return m;
}

std::shared_ptr<Path> decode_path(const std::string& b) {
  Cdr c(b);
  auto m = std::make_shared<Path>();
  header(c, m->header);
  m->poses.resize(c.count(68));  // a header of an empty frame and seven doubles
  for (auto& p : m->poses) {
    header(c, p.header);
    for (double* v : {&p.pose.position.x, &p.pose.position.y, &p.pose.position.z, &p.pose.orientation.x, &p.pose.orientation.y,
                      &p.pose.orientation.z, &p.pose.orientation.w})
      *v = c.get<double>();
  }
  return m;
}

}  // namespace tec::bag::detail
