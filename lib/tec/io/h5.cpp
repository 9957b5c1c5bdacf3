#include "tec/io/h5.hpp"

#include <hdf5.h>
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <nlohmann/json.hpp>

#include "tec/core/error.hpp"
#include "tec/core/strings.hpp"
#include "tec/io/bytes.hpp"
#include "tec/io/h5_probe.hpp"

namespace tec::h5 {
namespace {

// Silences HDF5's own stack printing once per process; errors become tec::Error instead.
struct QuietErrors {
  QuietErrors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
};
void quiet() { static QuietErrors q; }

// The innermost description on the HDF5 error stack: usually the most specific.
std::string hdf5_reason() {
  std::string msg;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_DOWNWARD,
      [](unsigned, const H5E_error2_t* e, void* out) -> herr_t {
        if (e->desc && *e->desc) *static_cast<std::string*>(out) = e->desc;
        return 0;
      },
      &msg);
  H5Eclear2(H5E_DEFAULT);
  if (msg.empty()) return "HDF5 call failed";
  // The file drivers' messages span lines and carry the time of day ("file write failed:
  // time = …, filename = …, errno = 28, error message = 'No space left on device', …"): one
  // line, the same for every run.
  const std::string tag = "error message = '";
  if (const auto at = msg.find(tag); at != std::string::npos) {
    const auto end = msg.find('\'', at + tag.size());
    const std::string head = msg.substr(0, msg.find(':'));
    msg = head + ": " + msg.substr(at + tag.size(), end == std::string::npos ? std::string::npos : end - at - tag.size());
  }
  for (char& c : msg)
    if (c == '\n' || c == '\r') c = ' ';
  return msg;
}

std::atomic<bool> g_write_failed{false};

[[noreturn]] void h5fail(const std::string& file, const std::string& what, Exit code = Exit::io) {
  if (code == Exit::io) g_write_failed = true;
  fail(code, file, what + " (" + hdf5_reason() + ")");
}

// Any HDF5 identifier, released by reference count whatever its kind.
class Handle {
 public:
  explicit Handle(hid_t id = -1) : id_(id) {}
  Handle(Handle&& o) noexcept : id_(o.id_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept {
    std::swap(id_, o.id_);
    return *this;
  }
  Handle(const Handle&) = delete;
  ~Handle() {
    if (id_ >= 0) H5Idec_ref(id_);
  }
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
};

Handle no_timestamps_dcpl() {
  Handle p(H5Pcreate(H5P_DATASET_CREATE));
  H5Pset_obj_track_times(p.get(), 0);
  return p;
}

std::vector<std::string> components(const std::string& path) {
  std::vector<std::string> out;
  for (auto t : split_tokens(path, "/")) out.emplace_back(t);
  return out;
}

std::string parent_of(const std::string& path) {
  auto c = components(path);
  std::string p;
  for (std::size_t i = 0; i + 1 < c.size(); ++i) p += "/" + c[i];
  return p.empty() ? "/" : p;
}

std::string unique_memory_name() {
  static std::atomic<unsigned> n{0};
  return "tec-memory-" + std::to_string(n++);
}

Handle memory_fapl() {
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS));
  H5Pset_fapl_core(fapl.get(), 1 << 20, 0);
  return fapl;
}

Handle string_type() {
  Handle t(H5Tcopy(H5T_C_S1));
  H5Tset_size(t.get(), H5T_VARIABLE);
  H5Tset_cset(t.get(), H5T_CSET_UTF8);
  return t;
}

std::string dtype_of(hid_t type) {
  const H5T_class_t cls = H5Tget_class(type);
  const std::size_t size = H5Tget_size(type);
  if (cls == H5T_FLOAT) return "f" + std::to_string(size);
  if (cls == H5T_INTEGER) return (H5Tget_sign(type) == H5T_SGN_NONE ? "u" : "i") + std::to_string(size);
  if (cls == H5T_STRING) return "str";
  return "?";
}

bool is_numeric(hid_t type) {
  const H5T_class_t cls = H5Tget_class(type);
  return cls == H5T_FLOAT || cls == H5T_INTEGER;
}

}  // namespace

void check_global_heaps(const char* bytes, std::size_t size, const std::string& name) {
  // Global heap collection (HDF5 file format spec, III.E): "GCOL", version 1, 3 reserved
  // bytes, the collection size (8 bytes: tec and h5py files use 8-byte lengths), then objects:
  // index (2), reference count (2), reserved (4), size (8), data padded to 8 bytes; index 0 is
  // the free space, whose size is the rest of the collection.
  static const char kSignature[8] = {'G', 'C', 'O', 'L', 1, 0, 0, 0};
  const auto u64 = [&](std::size_t at) {
    std::uint64_t v = 0;
    for (int b = 7; b >= 0; --b) v = (v << 8) | static_cast<unsigned char>(bytes[at + std::size_t(b)]);
    return v;
  };
  const auto bad = [&](std::size_t at, const std::string& what) {
    fail(Exit::data, name, "damaged HDF5 file: the global heap (variable-length strings) at byte " + std::to_string(at) +
                               " " + what);
  };
  for (const char* hit = bytes; size >= 16;) {
    hit = static_cast<const char*>(memmem(hit, std::size_t(bytes + size - hit), kSignature, sizeof kSignature));
    if (!hit || std::size_t(hit - bytes) + 16 > size) break;
    const std::size_t at = std::size_t(hit - bytes);
    const std::uint64_t length = u64(at + 8);
    if (length < 4096 || length > size - at) bad(at, "declares " + std::to_string(length) + " bytes, past the end of the file");
    const std::size_t end = at + std::size_t(length);
    std::vector<bool> seen(65536, false);
    for (std::size_t p = at + 16; p + 16 <= end;) {
      const unsigned index = static_cast<unsigned char>(bytes[p]) | (unsigned(static_cast<unsigned char>(bytes[p + 1])) << 8);
      const std::uint64_t object = u64(p + 8);
      if (index == 0) {
        if (object != end - p) bad(at, "has a free-space entry of " + std::to_string(object) + " bytes where " + std::to_string(end - p) + " remain");
        break;
      }
      if (seen[index]) bad(at, "holds object " + std::to_string(index) + " twice");
      seen[index] = true;
      const std::uint64_t padded = (object + 7) / 8 * 8;
      if (object > end - p - 16 || padded > end - p - 16)
        bad(at, "has object " + std::to_string(index) + " of " + std::to_string(object) + " bytes, larger than its collection");
      p += 16 + std::size_t(padded);
    }
    hit += 8;
  }
}

namespace {

// check_global_heaps over a file on disk, mapped (the heaps lie anywhere in it).
void check_file_heaps(const std::string& path, const std::string& name) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return;  // HDF5 has it open: a failure here is not the file's
  struct stat st {};
  if (::fstat(fd, &st) == 0 && st.st_size > 0) {
    void* map = ::mmap(nullptr, std::size_t(st.st_size), PROT_READ, MAP_PRIVATE, fd, 0);
    if (map != MAP_FAILED) {
      struct Unmap {
        void* p;
        std::size_t n;
        ~Unmap() { ::munmap(p, n); }
      } unmap{map, std::size_t(st.st_size)};
      ::close(fd);
      check_global_heaps(static_cast<const char*>(map), std::size_t(st.st_size), name);
      return;
    }
  }
  ::close(fd);
}

}  // namespace

void File::check_heaps() const {
  if (heaps_checked_) return;
  heaps_checked_ = true;
  if (!path_.empty()) check_file_heaps(path_, name_);
}

bool write_failed() { return g_write_failed; }

bool is_hdf5(const std::string& b) { return b.size() >= 8 && std::memcmp(b.data(), "\x89HDF\r\n\x1a\n", 8) == 0; }

namespace {

// Stdin, a FIFO or a device, read once into memory (HDF5 seeks, and a second open would
// block); a start that is not HDF5 fails before the rest is read.
std::string read_stream(const std::string& path) {
  const std::string name = display_input(path);
  io::ReadLimits lim;
  lim.what = "an HDF5 stream";
  lim.check_head = [&](std::string_view head) -> std::size_t {
    if (!is_hdf5(std::string(head.substr(0, 8))))
      fail(Exit::data, name, head.empty() ? (path == "-" ? "empty input" : "empty file") : "not an HDF5 file");
    return 0;
  };
  return io::read_all(path, lim);
}

}  // namespace

std::string File::object_id(const std::string& path) const {
#if H5_VERSION_GE(1, 12, 0)
  H5O_info2_t info;
  if (H5Oget_info_by_name3(id_, path.c_str(), &info, H5O_INFO_BASIC, H5P_DEFAULT) < 0) return path;
  return std::string(reinterpret_cast<const char*>(&info.token), sizeof info.token);
#else
  H5O_info_t info;
  if (H5Oget_info_by_name2(id_, path.c_str(), &info, H5O_INFO_BASIC, H5P_DEFAULT) < 0) return path;
  return std::to_string(info.addr);
#endif
}

namespace {

// The name through which a descriptor's file can be opened again, by libhdf5 or a child:
// the same inode whatever the path names by then. Without /proc, the path itself.
std::string pinned_name(int fd, const std::string& path) {
  const std::string at = "/proc/self/fd/" + std::to_string(fd);
  return ::access(at.c_str(), F_OK) == 0 ? at : path;
}

// True when `path` no longer names the file open as `fd` (renamed over, removed).
bool replaced(int fd, const std::string& path) {
  struct stat held {}, named {};
  return ::fstat(fd, &held) != 0 || ::stat(path.c_str(), &named) != 0 || held.st_dev != named.st_dev ||
         held.st_ino != named.st_ino;
}

constexpr int kOpenAttempts = 3;

}  // namespace

File File::open(const std::string& path, bool writable) {
  quiet();
  if (path == "-") return from_image(read_stream(path), "<stdin>", writable);
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) fail(Exit::no_input, path, std::string("cannot open: ") + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) fail(Exit::no_input, path, "is a directory, not a file");
  if (!S_ISREG(st.st_mode)) return from_image(read_stream(path), path, writable);
  // Opened once: the check below (in a child, which inherits the descriptor) and libhdf5 both
  // read that inode through /proc/self/fd, so a file another process renames over `path`
  // meanwhile is never read unchecked. libhdf5 1.10 cannot open a descriptor whose name was
  // renamed over (it realpath()s the link, which then names "... (deleted)"): such a run pins
  // the new file and starts again.
  for (int attempt = 0; attempt < kOpenAttempts; ++attempt) {
    const int fd = ::open(path.c_str(), (writable ? O_RDWR : O_RDONLY) | O_CLOEXEC);
    if (fd < 0) fail(writable ? Exit::cant_create : Exit::no_input, path, std::string("cannot open: ") + std::strerror(errno));
    struct Pin {
      int fd;
      ~Pin() {
        if (fd >= 0) ::close(fd);
      }
    } pin{fd};
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) fail(Exit::no_input, path, "cannot open: not a regular file");
    const std::string at = pinned_name(fd, path);
    if (H5Fis_hdf5(at.c_str()) <= 0) {
      H5Eclear2(H5E_DEFAULT);
      if (replaced(fd, path)) continue;
      fail(Exit::data, path, st.st_size == 0 ? "empty file" : "not an HDF5 file");
    }
    const bool walked = probe_untrusted(at, nullptr, path, [&] { check_file_heaps(at, path); });
    if (!walked && replaced(fd, path)) continue;
    hid_t id = H5Fopen(at.c_str(), writable ? H5F_ACC_RDWR : H5F_ACC_RDONLY, H5P_DEFAULT);
    if (id >= 0 && !walked) {  // opens now, could not in the child: not the file that was checked
      H5Fclose(id);
      continue;
    }
    if (id < 0) {
      if (replaced(fd, path)) {
        H5Eclear2(H5E_DEFAULT);
        continue;
      }
      h5fail(path, writable ? "cannot open HDF5 file for writing" : "corrupt HDF5 file", writable ? Exit::cant_create : Exit::data);
    }
    File f(id, path, at);
    f.pin_ = pin.fd;
    pin.fd = -1;
    return f;
  }
  fail(Exit::io, path, "was replaced while it was being opened, " + std::to_string(kOpenAttempts) + " times; try again once it is written");
}

std::uint64_t File::bytes_on_disk() const {
  struct stat st {};
  return pin_ >= 0 && ::fstat(pin_, &st) == 0 ? std::uint64_t(st.st_size) : 0;
}

File File::create(const std::string& path) {
  quiet();
  hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (id < 0) h5fail(path, "cannot create HDF5 file", Exit::cant_create);
  return File(id, path);
}

File File::in_memory(const std::string& name) {
  quiet();
  Handle fapl = memory_fapl();
  hid_t id = H5Fcreate(unique_memory_name().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get());
  if (id < 0) h5fail(name, "cannot create in-memory HDF5 file", Exit::internal);
  return File(id, name);
}

File File::from_image(const std::string& bytes, const std::string& name, bool writable) {
  quiet();
  if (bytes.empty()) fail(Exit::data, name, "empty input");
  if (!is_hdf5(bytes)) fail(Exit::data, name, "not an HDF5 file");
  check_global_heaps(bytes.data(), bytes.size(), name);
  probe_untrusted({}, &bytes, name, {});
  Handle fapl = memory_fapl();
  if (H5Pset_file_image(fapl.get(), const_cast<char*>(bytes.data()), bytes.size()) < 0)
    h5fail(name, "cannot load HDF5 image", Exit::internal);
  hid_t id = H5Fopen(unique_memory_name().c_str(), writable ? H5F_ACC_RDWR : H5F_ACC_RDONLY, fapl.get());
  if (id < 0) h5fail(name, "corrupt HDF5 file", Exit::data);
  return File(id, name);
}

File::File(File&& o) noexcept
    : id_(o.id_), name_(std::move(o.name_)), path_(std::move(o.path_)), pin_(o.pin_), heaps_checked_(o.heaps_checked_) {
  o.id_ = -1;
  o.pin_ = -1;
}
File& File::operator=(File&& o) noexcept {
  std::swap(id_, o.id_);
  std::swap(name_, o.name_);
  std::swap(path_, o.path_);
  std::swap(pin_, o.pin_);
  std::swap(heaps_checked_, o.heaps_checked_);
  return *this;
}
File::~File() {
  if (id_ >= 0) H5Fclose(id_);
  if (pin_ >= 0) ::close(pin_);  // after libhdf5 let go of the name it opened through it
}

void File::flush() {
  if (H5Fflush(id_, H5F_SCOPE_LOCAL) < 0) h5fail(name_, "cannot flush HDF5 file");
}

void File::close() {
  if (id_ < 0) return;
  const hid_t id = id_;
  id_ = -1;
  if (H5Fclose(id) < 0) h5fail(name_, "cannot close HDF5 file");
}

std::string File::image() {
  flush();
  const ssize_t n = H5Fget_file_image(id_, nullptr, 0);
  if (n < 0) h5fail(name_, "cannot take HDF5 file image", Exit::internal);
  std::string out(static_cast<std::size_t>(n), '\0');
  if (H5Fget_file_image(id_, out.data(), out.size()) < 0) h5fail(name_, "cannot take HDF5 file image", Exit::internal);
  return out;
}

Kind File::kind(const std::string& path) const {
  std::string p;
  for (const auto& c : components(path)) {
    p += "/" + c;
    const htri_t e = H5Lexists(id_, p.c_str(), H5P_DEFAULT);
    if (e <= 0) {
      H5Eclear2(H5E_DEFAULT);
      return Kind::none;
    }
  }
  if (p.empty()) return Kind::group;  // the root
  Handle o(H5Oopen(id_, p.c_str(), H5P_DEFAULT));
  if (!o.ok()) {
    H5Eclear2(H5E_DEFAULT);
    return Kind::none;
  }
  switch (H5Iget_type(o.get())) {
    case H5I_GROUP: return Kind::group;
    case H5I_DATASET: return Kind::dataset;
    default: return Kind::other;
  }
}

std::vector<std::string> File::children(const std::string& group) const {
  std::vector<std::string> names;
  Handle g(H5Gopen2(id_, group.c_str(), H5P_DEFAULT));
  if (!g.ok()) h5fail(name_, "no group '" + group + "'", Exit::data);
  H5Literate(
      g.get(), H5_INDEX_NAME, H5_ITER_INC, nullptr,
      [](hid_t, const char* n, const H5L_info_t*, void* out) -> herr_t {
        static_cast<std::vector<std::string>*>(out)->emplace_back(n);
        return 0;
      },
      &names);
  std::sort(names.begin(), names.end());
  return names;
}

DatasetInfo File::info(const std::string& dataset) const {
  Handle d(open_dataset(dataset, ""));
  Handle space(H5Dget_space(d.get()));
  Handle type(H5Dget_type(d.get()));
  const int rank = H5Sget_simple_extent_ndims(space.get());
  std::vector<hsize_t> dims(std::max(rank, 0));
  if (rank > 0) H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  DatasetInfo out;
  out.shape.assign(dims.begin(), dims.end());
  out.dtype = dtype_of(type.get());
  return out;
}

void File::ensure_group(const std::string& path) {
  std::string p;
  for (const auto& c : components(path)) {
    p += "/" + c;
    const htri_t e = H5Lexists(id_, p.c_str(), H5P_DEFAULT);
    if (e > 0) continue;
    H5Eclear2(H5E_DEFAULT);
    Handle gcpl(H5Pcreate(H5P_GROUP_CREATE));
    H5Pset_obj_track_times(gcpl.get(), 0);
    Handle g(H5Gcreate2(id_, p.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT));
    if (!g.ok()) h5fail(name_, "cannot create group '" + p + "'");
  }
}

void File::copy_from(const File& source, const std::string& path) {
  if (!source.has(path)) fail(Exit::data, source.name(), "no '" + path + "' to copy");
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE));
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  if (H5Ocopy(source.id_, path.c_str(), id_, path.c_str(), H5P_DEFAULT, lcpl.get()) < 0)
    h5fail(name_, "cannot copy '" + path + "' from " + source.name(), Exit::io);
}

void File::remove(const std::string& path) {
  if (!has(path)) return;
  if (H5Ldelete(id_, path.c_str(), H5P_DEFAULT) < 0) h5fail(name_, "cannot remove '" + path + "'");
}

void File::write_raw(const std::string& path, Hid file_type, Hid mem_type, const void* data,
                     const std::vector<std::uint64_t>& dims) {
  remove(path);
  ensure_group(parent_of(path));
  std::vector<hsize_t> d(dims.begin(), dims.end());
  Handle space(H5Screate_simple(int(d.size()), d.data(), nullptr));
  Handle dcpl = no_timestamps_dcpl();
  Handle ds(H5Dcreate2(id_, path.c_str(), file_type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT));
  if (!ds.ok()) h5fail(name_, "cannot create dataset '" + path + "'");
  std::uint64_t total = 1;
  for (auto x : dims) total *= x;
  if (total > 0 && H5Dwrite(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    h5fail(name_, "cannot write dataset '" + path + "'");
}

void File::write_matrix(const std::string& path, const Eigen::Ref<const RowMatrixXd>& m, Store s) {
  // Eigen::Ref may be strided; a packed row-major copy is what HDF5 needs.
  const RowMatrixXd packed = m;
  write_raw(path, s == Store::f8 ? H5T_IEEE_F64LE : H5T_IEEE_F32LE, H5T_NATIVE_DOUBLE, packed.data(),
            {std::uint64_t(m.rows()), std::uint64_t(m.cols())});
}

void File::write_vector(const std::string& path, const Eigen::Ref<const Eigen::VectorXd>& v, Store s) {
  const Eigen::VectorXd packed = v;
  write_raw(path, s == Store::f8 ? H5T_IEEE_F64LE : H5T_IEEE_F32LE, H5T_NATIVE_DOUBLE, packed.data(),
            {std::uint64_t(v.size())});
}

void File::write_u8(const std::string& path, const std::uint8_t* data, std::uint64_t rows, std::uint64_t cols) {
  write_raw(path, H5T_STD_U8LE, H5T_NATIVE_UINT8, data, cols ? std::vector<std::uint64_t>{rows, cols} : std::vector<std::uint64_t>{rows});
}

void File::write_i32(const std::string& path, const std::int32_t* data, std::uint64_t rows, std::uint64_t cols) {
  write_raw(path, H5T_STD_I32LE, H5T_NATIVE_INT32, data, {rows, cols});
}

void File::write_i64(const std::string& path, const std::vector<std::int64_t>& v) {
  write_raw(path, H5T_STD_I64LE, H5T_NATIVE_INT64, v.data(), {std::uint64_t(v.size())});
}

Hid File::open_dataset(const std::string& path, const std::string& hint) const {
  if (kind(path) != Kind::dataset)
    fail(Exit::data, name_, "no dataset '" + path + "'" + (hint.empty() ? "" : " (" + hint + ")"));
  hid_t d = H5Dopen2(id_, path.c_str(), H5P_DEFAULT);
  if (d < 0) h5fail(name_, "cannot open dataset '" + path + "'", Exit::data);
  return d;
}

namespace {

// A header can declare any shape: before allocating for it, the bytes the file really holds
// for the dataset must account for it (a 1.4 KB file declaring 10⁸ points would otherwise
// cost gigabytes and minutes of fill values). Compressed data may hold up to deflate's
// 1032:1 ratio.
void check_declared_size(hid_t ds, hid_t type, hsize_t values, const std::string& file, const std::string& path) {
  if (values == 0) return;
  const std::size_t element = std::max<std::size_t>(H5Tget_size(type), 1);
  if (values > (hsize_t(1) << 60) / element)
    fail(Exit::data, file, "dataset '" + path + "' declares " + std::to_string(values) + " values, more than any file holds");
  const double declared = double(values) * double(element);
  const double stored = double(H5Dget_storage_size(ds));
  Handle dcpl(H5Dget_create_plist(ds));
  const int filters = dcpl.ok() ? H5Pget_nfilters(dcpl.get()) : 0;
  const double room = filters > 0 ? stored * 1100 + double(1 << 20) : stored;
  if (declared > room)
    fail(Exit::data, file, "dataset '" + path + "' declares " + std::to_string(values) + " values (" +
                               std::to_string(std::uint64_t(declared)) + " bytes) but the file stores " +
                               std::to_string(std::uint64_t(stored)) + " bytes for it (truncated or damaged)");
}

// The shape of a numeric dataset, checked against the bytes the file stores for it.
std::vector<hsize_t> checked_dims(hid_t ds, const std::string& file, const std::string& path, hsize_t& total) {
  Handle space(H5Dget_space(ds));
  Handle type(H5Dget_type(ds));
  if (!is_numeric(type.get())) fail(Exit::data, file, "dataset '" + path + "' is not numeric");
  const int rank = H5Sget_simple_extent_ndims(space.get());
  std::vector<hsize_t> dims(std::size_t(std::max(rank, 0)), 0);
  if (rank > 0) H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  total = 1;
  for (auto d : dims) {
    if (d != 0 && total > (hsize_t(1) << 62) / d) fail(Exit::data, file, "dataset '" + path + "' declares an impossible shape");
    total *= d;
  }
  check_declared_size(ds, type.get(), total, file, path);
  return dims;
}

void read_into(hid_t ds, hid_t mem_type, void* out, hsize_t total, const std::string& file, const std::string& path) {
  if (total > 0 && H5Dread(ds, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out) < 0)
    h5fail(file, "cannot read dataset '" + path + "'", Exit::data);
}

template <typename T>
std::vector<T> read_all_values(hid_t ds, hid_t mem_type, const std::string& file, const std::string& path,
                               std::vector<hsize_t>& dims) {
  hsize_t total = 0;
  dims = checked_dims(ds, file, path, total);
  std::vector<T> out(total);
  read_into(ds, mem_type, out.data(), total, file, path);
  return out;
}

}  // namespace

// Straight into the matrix: no zero-filled buffer, no copy (a million-point cloud's points,
// normals and field are 60 MB).
RowMatrixXd File::read_matrix(const std::string& path, const std::string& hint) const {
  Handle d(open_dataset(path, hint));
  hsize_t total = 0;
  const std::vector<hsize_t> dims = checked_dims(d.get(), name_, path, total);
  if (dims.size() > 2) fail(Exit::data, name_, "dataset '" + path + "' has rank " + std::to_string(dims.size()) + ", expected 1 or 2");
  const Eigen::Index rows = dims.empty() ? 1 : Eigen::Index(dims[0]);
  const Eigen::Index cols = dims.size() == 2 ? Eigen::Index(dims[1]) : 1;
  RowMatrixXd m(rows, cols);
  read_into(d.get(), H5T_NATIVE_DOUBLE, m.data(), total, name_, path);
  return m;
}

Eigen::VectorXd File::read_vector(const std::string& path, const std::string& hint) const {
  Handle d(open_dataset(path, hint));
  hsize_t total = 0;
  const std::vector<hsize_t> dims = checked_dims(d.get(), name_, path, total);
  if (dims.size() != 1 && !(dims.size() == 2 && dims[1] == 1))
    fail(Exit::data, name_, "dataset '" + path + "' is not a vector");
  Eigen::VectorXd v(static_cast<Eigen::Index>(total));
  read_into(d.get(), H5T_NATIVE_DOUBLE, v.data(), total, name_, path);
  return v;
}

std::vector<std::int64_t> File::read_i64(const std::string& path, const std::string& hint) const {
  Handle d(open_dataset(path, hint));
  {
    // Indices and counts: a float 2.7 converted to 2 would be silently wrong.
    Handle type(H5Dget_type(d.get()));
    if (H5Tget_class(type.get()) == H5T_FLOAT)
      fail(Exit::data, name_, "dataset '" + path + "' holds floating-point values where integers are expected");
  }
  std::vector<hsize_t> dims;
  return read_all_values<std::int64_t>(d.get(), H5T_NATIVE_INT64, name_, path, dims);
}

std::vector<std::string> File::read_strings(const std::string& path) const {
  Handle d(open_dataset(path, ""));
  Handle type(H5Dget_type(d.get()));
  Handle space(H5Dget_space(d.get()));
  if (H5Tget_class(type.get()) != H5T_STRING) fail(Exit::data, name_, "dataset '" + path + "' is not a string dataset");
  const auto n = std::size_t(std::max<hssize_t>(H5Sget_simple_extent_npoints(space.get()), 0));
  std::vector<std::string> out;
  if (H5Tis_variable_str(type.get()) > 0) {
    check_heaps();
    Handle mem = string_type();
    H5Tset_cset(mem.get(), H5Tget_cset(type.get()));  // HDF5 converts no character sets
    std::vector<char*> p(n, nullptr);
    if (n && H5Dread(d.get(), mem.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data()) < 0)
      h5fail(name_, "cannot read dataset '" + path + "'", Exit::data);
    for (char* s : p) out.emplace_back(s ? s : "");
    if (n) H5Dvlen_reclaim(mem.get(), space.get(), H5P_DEFAULT, p.data());
    return out;
  }
  const std::size_t size = H5Tget_size(type.get());
  check_declared_size(d.get(), type.get(), n, name_, path);
  std::string buf(n * size, '\0');
  Handle mem(H5Tcopy(H5T_C_S1));
  H5Tset_size(mem.get(), size);
  H5Tset_cset(mem.get(), H5Tget_cset(type.get()));
  if (n && H5Dread(d.get(), mem.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0)
    h5fail(name_, "cannot read dataset '" + path + "'", Exit::data);
  for (std::size_t i = 0; i < n; ++i) {
    std::string s = buf.substr(i * size, size);
    out.push_back(s.substr(0, s.find('\0')));
  }
  return out;
}

std::vector<double> File::read_flat(const std::string& path, std::vector<std::uint64_t>& shape) const {
  Handle d(open_dataset(path, ""));
  std::vector<hsize_t> dims;
  auto v = read_all_values<double>(d.get(), H5T_NATIVE_DOUBLE, name_, path, dims);
  shape.assign(dims.begin(), dims.end());
  return v;
}

std::vector<std::uint8_t> File::read_u8(const std::string& path, const std::string& hint) const {
  Handle d(open_dataset(path, hint));
  std::vector<hsize_t> dims;
  return read_all_values<std::uint8_t>(d.get(), H5T_NATIVE_UINT8, name_, path, dims);
}

void File::write_csc(const std::string& group, const Eigen::SparseMatrix<double>& m_in) {
  Eigen::SparseMatrix<double> m = m_in;
  m.makeCompressed();
  const auto nnz = std::uint64_t(m.nonZeros());
  remove(group);
  ensure_group(group);
  write_raw(group + "/data", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, m.valuePtr(), {nnz});
  static_assert(sizeof(*m.innerIndexPtr()) == 4, "Eigen StorageIndex is int");
  write_raw(group + "/indices", H5T_STD_I32LE, H5T_NATIVE_INT32, m.innerIndexPtr(), {nnz});
  write_raw(group + "/indptr", H5T_STD_I32LE, H5T_NATIVE_INT32, m.outerIndexPtr(), {std::uint64_t(m.cols()) + 1});
  set_attr(group, "encoding-type", std::string("csc_matrix"));
  set_attr(group, "encoding-version", std::string("0.1.0"));
  set_attr(group, "shape", std::vector<std::int64_t>{m.rows(), m.cols()});
}

Eigen::SparseMatrix<double> File::read_csc(const std::string& group, const std::string& hint) const {
  if (kind(group) != Kind::group)
    fail(Exit::data, name_, "no sparse matrix group '" + group + "'" + (hint.empty() ? "" : " (" + hint + ")"));
  const auto enc = attr_string(group, "encoding-type");
  if (enc && *enc != "csc_matrix")
    fail(Exit::data, name_, "'" + group + "' is encoded as " + *enc + ", expected csc_matrix");
  const nlohmann::json shape = attr(group, "shape");
  if (!shape.is_array() || shape.size() != 2) fail(Exit::data, name_, "'" + group + "' has no shape attribute [rows, cols]");
  const std::int64_t rows = shape[0].get<std::int64_t>(), cols = shape[1].get<std::int64_t>();
  const Eigen::VectorXd data = read_vector(group + "/data");
  const auto indices = read_i64(group + "/indices");
  const auto indptr = read_i64(group + "/indptr");
  const std::string where = "'" + group + "': ";
  if (rows < 0 || cols < 0 || rows > INT32_MAX || cols > INT32_MAX) fail(Exit::data, name_, where + "bad shape");
  if (std::int64_t(indptr.size()) != cols + 1) fail(Exit::data, name_, where + "indptr length is not cols+1");
  if (indices.size() != std::size_t(data.size())) fail(Exit::data, name_, where + "indices and data lengths differ");
  if (indptr.front() != 0 || indptr.back() != std::int64_t(indices.size()))
    fail(Exit::data, name_, where + "indptr does not span the data");
  if (indices.size() > std::size_t(INT32_MAX)) fail(Exit::data, name_, where + "more than 2^31 non-zeros");
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(indices.size());
  for (std::int64_t c = 0; c < cols; ++c) {
    if (indptr[c + 1] < indptr[c]) fail(Exit::data, name_, where + "indptr decreases");
    if (indptr[c + 1] > std::int64_t(indices.size()))
      fail(Exit::data, name_, where + "indptr[" + std::to_string(c + 1) + "] = " + std::to_string(indptr[c + 1]) +
                                  " is past the " + std::to_string(indices.size()) + " non-zeros");
    for (std::int64_t k = indptr[c]; k < indptr[c + 1]; ++k) {
      if (indices[k] < 0 || indices[k] >= rows) fail(Exit::data, name_, where + "row index out of range");
      trip.emplace_back(int(indices[k]), int(c), data[k]);
    }
  }
  // setFromTriplets sorts and sums duplicates, as scipy does for unsorted CSC input.
  Eigen::SparseMatrix<double> m(rows, cols);
  m.setFromTriplets(trip.begin(), trip.end());
  return m;
}

namespace {

void write_attr(hid_t file, const std::string& file_name, const std::string& obj, const std::string& attr,
                hid_t file_type, hid_t mem_type, const void* data, const std::vector<hsize_t>& dims) {
  if (H5Aexists_by_name(file, obj.c_str(), attr.c_str(), H5P_DEFAULT) > 0)
    H5Adelete_by_name(file, obj.c_str(), attr.c_str(), H5P_DEFAULT);
  H5Eclear2(H5E_DEFAULT);
  Handle space(dims.empty() ? H5Screate(H5S_SCALAR) : H5Screate_simple(int(dims.size()), dims.data(), nullptr));
  Handle a(H5Acreate_by_name(file, obj.c_str(), attr.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT,
                             H5P_DEFAULT));
  if (!a.ok() || H5Awrite(a.get(), mem_type, data) < 0)
    h5fail(file_name, "cannot write attribute '" + attr + "' of '" + obj + "'");
}

}  // namespace

void File::remove_attr(const std::string& obj, const std::string& attr) {
  if (has_attr(obj, attr) && H5Adelete_by_name(id_, obj.c_str(), attr.c_str(), H5P_DEFAULT) < 0)
    h5fail(name_, "cannot remove attribute '" + attr + "' of '" + obj + "'");
}

void File::set_attr(const std::string& obj, const std::string& attr, const std::string& value) {
  Handle t = string_type();
  const char* p = value.c_str();
  write_attr(id_, name_, obj, attr, t.get(), t.get(), &p, {});
}
void File::set_attr(const std::string& obj, const std::string& attr, double value) {
  write_attr(id_, name_, obj, attr, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value, {});
}
void File::set_attr(const std::string& obj, const std::string& attr, std::int64_t value) {
  write_attr(id_, name_, obj, attr, H5T_STD_I64LE, H5T_NATIVE_INT64, &value, {});
}
void File::set_attr(const std::string& obj, const std::string& attr, const std::vector<std::int64_t>& value) {
  write_attr(id_, name_, obj, attr, H5T_STD_I64LE, H5T_NATIVE_INT64, value.data(), {hsize_t(value.size())});
}
void File::set_attr(const std::string& obj, const std::string& attr, const std::vector<double>& value) {
  write_attr(id_, name_, obj, attr, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, value.data(), {hsize_t(value.size())});
}

bool File::has_attr(const std::string& obj, const std::string& attr) const {
  if (!has(obj)) return false;
  const htri_t e = H5Aexists_by_name(id_, obj.c_str(), attr.c_str(), H5P_DEFAULT);
  H5Eclear2(H5E_DEFAULT);
  return e > 0;
}

std::vector<std::string> File::attr_names(const std::string& obj) const {
  std::vector<std::string> names;
  Handle o(H5Oopen(id_, obj.c_str(), H5P_DEFAULT));
  if (!o.ok()) h5fail(name_, "no object '" + obj + "'", Exit::data);
  H5Aiterate2(
      o.get(), H5_INDEX_NAME, H5_ITER_INC, nullptr,
      [](hid_t, const char* n, const H5A_info_t*, void* out) -> herr_t {
        static_cast<std::vector<std::string>*>(out)->emplace_back(n);
        return 0;
      },
      &names);
  return names;
}

nlohmann::json File::attr(const std::string& obj, const std::string& attr) const {
  if (!has_attr(obj, attr)) return nullptr;
  Handle a(H5Aopen_by_name(id_, obj.c_str(), attr.c_str(), H5P_DEFAULT, H5P_DEFAULT));
  Handle type(H5Aget_type(a.get()));
  Handle space(H5Aget_space(a.get()));
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  const bool scalar = H5Sget_simple_extent_type(space.get()) == H5S_SCALAR;
  const H5T_class_t cls = H5Tget_class(type.get());
  if (cls == H5T_STRING) {
    if (n != 1) return nullptr;
    if (H5Tis_variable_str(type.get()) > 0) {
      check_heaps();
      Handle mem = string_type();
      H5Tset_cset(mem.get(), H5Tget_cset(type.get()));
      char* p = nullptr;
      if (H5Aread(a.get(), mem.get(), &p) < 0) return nullptr;
      std::string s = p ? p : "";
      H5free_memory(p);
      return s;
    }
    const std::size_t size = H5Tget_size(type.get());
    std::string s(size, '\0');
    Handle mem(H5Tcopy(H5T_C_S1));
    H5Tset_size(mem.get(), size);
    H5Tset_cset(mem.get(), H5Tget_cset(type.get()));
    if (H5Aread(a.get(), mem.get(), s.data()) < 0) return nullptr;
    s.resize(std::strlen(s.c_str()));
    return s;
  }
  if (cls == H5T_INTEGER) {
    std::vector<std::int64_t> v(std::size_t(std::max<hssize_t>(n, 0)));
    if (!v.empty() && H5Aread(a.get(), H5T_NATIVE_INT64, v.data()) < 0) return nullptr;
    if (scalar && v.size() == 1) return v[0];
    return v;
  }
  if (cls == H5T_FLOAT) {
    std::vector<double> v(std::size_t(std::max<hssize_t>(n, 0)));
    if (!v.empty() && H5Aread(a.get(), H5T_NATIVE_DOUBLE, v.data()) < 0) return nullptr;
    if (scalar && v.size() == 1) return v[0];
    return v;
  }
  return nullptr;
}

std::optional<std::string> File::attr_string(const std::string& obj, const std::string& a) const {
  auto j = attr(obj, a);
  if (!j.is_string()) return std::nullopt;
  return j.get<std::string>();
}

std::optional<double> File::attr_double(const std::string& obj, const std::string& a) const {
  auto j = attr(obj, a);
  if (!j.is_number()) return std::nullopt;
  return j.get<double>();
}

// Series ----------------------------------------------------------------------------------------

Series::Series(File& f, const std::string& path, std::vector<std::uint64_t> row_shape, Store s,
               std::uint64_t chunk_rows)
    : file_(&f), path_(path), row_shape_(std::move(row_shape)), chunk_rows_(std::max<std::uint64_t>(chunk_rows, 1)) {
  for (auto d : row_shape_) row_size_ *= d;
  f.remove(path);
  f.ensure_group(parent_of(path));
  std::vector<hsize_t> dims{0}, maxdims{H5S_UNLIMITED}, chunk{std::max<hsize_t>(chunk_rows, 1)};
  for (auto d : row_shape_) {
    dims.push_back(d);
    maxdims.push_back(d);
    chunk.push_back(std::max<hsize_t>(d, 1));
  }
  Handle space(H5Screate_simple(int(dims.size()), dims.data(), maxdims.data()));
  Handle dcpl = no_timestamps_dcpl();
  H5Pset_chunk(dcpl.get(), int(chunk.size()), chunk.data());
  ds_ = H5Dcreate2(f.id(), path.c_str(), s == Store::f8 ? H5T_IEEE_F64LE : H5T_IEEE_F32LE, space.get(), H5P_DEFAULT,
                   dcpl.get(), H5P_DEFAULT);
  if (ds_ < 0) h5fail(f.name(), "cannot create dataset '" + path + "'");
}

Series::Series(Series&& o) noexcept
    : file_(o.file_), path_(std::move(o.path_)), row_shape_(std::move(o.row_shape_)), row_size_(o.row_size_),
      rows_(o.rows_), chunk_rows_(o.chunk_rows_), buffered_(o.buffered_), buffer_(std::move(o.buffer_)), ds_(o.ds_) {
  o.ds_ = -1;
  o.buffered_ = 0;
}

Series::~Series() {
  if (ds_ >= 0) {
    try {
      flush();
    } catch (...) {  // the owner flushes explicitly to see errors
    }
    H5Dclose(ds_);
  }
}

void Series::append(const double* row) {
  buffer_.insert(buffer_.end(), row, row + row_size_);
  if (++buffered_ == chunk_rows_) flush();
}

void Series::flush() {
  if (buffered_ == 0) return;
  std::vector<hsize_t> dims{rows_ + buffered_}, start{rows_}, count{buffered_};
  for (auto d : row_shape_) {
    dims.push_back(d);
    start.push_back(0);
    count.push_back(d);
  }
  if (H5Dset_extent(ds_, dims.data()) < 0) h5fail(file_->name(), "cannot extend dataset '" + path_ + "'");
  Handle fspace(H5Dget_space(ds_));
  H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  Handle mspace(H5Screate_simple(int(count.size()), count.data(), nullptr));
  if (H5Dwrite(ds_, H5T_NATIVE_DOUBLE, mspace.get(), fspace.get(), H5P_DEFAULT, buffer_.data()) < 0)
    h5fail(file_->name(), "cannot write dataset '" + path_ + "'");
  rows_ += buffered_;
  buffered_ = 0;
  buffer_.clear();
}

}  // namespace tec::h5
