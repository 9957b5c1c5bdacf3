#pragma once
// A small value-oriented layer over the HDF5 C API with the project's invariants built in:
// no object timestamps (identical runs give identical bytes), groups created as needed,
// any stored numeric type read back as double, files in memory for stdin/stdout.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <nlohmann/json_fwd.hpp>

namespace tec::h5 {

using RowMatrixXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using Hid = std::int64_t;  // hid_t without including hdf5.h in every translation unit

enum class Kind { none, group, dataset, other };
enum class Store { f8, f4 };  // on-disk type of floating-point data

struct DatasetInfo {
  std::vector<std::uint64_t> shape;
  std::string dtype;  // numpy-style: f8 f4 i8 i4 i2 i1 u8 u4 u2 u1 str, "?" for others
};

class File {
 public:
  // "-" reads stdin into memory; the in-memory copy can be modified and then image()d.
  static File open(const std::string& path, bool writable = false);
  static File create(const std::string& path);  // truncates
  static File in_memory(const std::string& name = "<stdout>");
  static File from_image(const std::string& bytes, const std::string& name, bool writable);

  File(File&& o) noexcept;
  File& operator=(File&& o) noexcept;
  File(const File&) = delete;
  File& operator=(const File&) = delete;
  ~File();

  const std::string& name() const { return name_; }
  // Bytes of the file as opened (not of whatever the name holds now); 0 for images.
  std::uint64_t bytes_on_disk() const;
  void set_name(std::string name) { name_ = std::move(name); }  // what errors call the file
  Hid id() const { return id_; }
  void flush();
  void close();  // closes now; errors surface here rather than in the destructor
  std::string image();  // the bytes of the file as it stands

  Kind kind(const std::string& path) const;
  bool has(const std::string& path) const { return kind(path) != Kind::none; }
  std::vector<std::string> children(const std::string& group) const;  // sorted by name
  // Where the object at `path` lives in the file: the same for every hard link to it (walks
  // use it to visit a group once); `path` itself when HDF5 cannot say.
  std::string object_id(const std::string& path) const;
  DatasetInfo info(const std::string& dataset) const;
  void ensure_group(const std::string& path);
  void remove(const std::string& path);
  // A group or dataset of another file, with everything under it, to the same path here.
  void copy_from(const File& source, const std::string& path);

  // Writes replace an existing dataset of that name.
  void write_matrix(const std::string& path, const Eigen::Ref<const RowMatrixXd>& m, Store s = Store::f8);
  void write_vector(const std::string& path, const Eigen::Ref<const Eigen::VectorXd>& v, Store s = Store::f8);
  // cols = 0: a vector of `rows` values.
  void write_u8(const std::string& path, const std::uint8_t* data, std::uint64_t rows, std::uint64_t cols);
  void write_i32(const std::string& path, const std::int32_t* data, std::uint64_t rows, std::uint64_t cols);
  void write_i64(const std::string& path, const std::vector<std::int64_t>& v);

  // Reads convert any stored numeric type. `hint` finishes the "missing dataset" message.
  RowMatrixXd read_matrix(const std::string& path, const std::string& hint = "") const;
  Eigen::VectorXd read_vector(const std::string& path, const std::string& hint = "") const;
  std::vector<std::int64_t> read_i64(const std::string& path, const std::string& hint = "") const;
  // A string dataset (fixed or variable length), flattened.
  std::vector<std::string> read_strings(const std::string& path) const;
  // Any rank, row-major, as double; `shape` receives the dimensions.
  std::vector<double> read_flat(const std::string& path, std::vector<std::uint64_t>& shape) const;
  std::vector<std::uint8_t> read_u8(const std::string& path, const std::string& hint = "") const;

  // Sparse matrices as the anndata CSC group: data, indices, indptr + encoding attributes.
  void write_csc(const std::string& group, const Eigen::SparseMatrix<double>& m);
  Eigen::SparseMatrix<double> read_csc(const std::string& group, const std::string& hint = "") const;

  void set_attr(const std::string& obj, const std::string& attr, const std::string& value);
  void set_attr(const std::string& obj, const std::string& attr, double value);
  void set_attr(const std::string& obj, const std::string& attr, std::int64_t value);
  void set_attr(const std::string& obj, const std::string& attr, const std::vector<std::int64_t>& value);
  void set_attr(const std::string& obj, const std::string& attr, const std::vector<double>& value);
  std::vector<std::string> attr_names(const std::string& obj) const;
  bool has_attr(const std::string& obj, const std::string& attr) const;
  void remove_attr(const std::string& obj, const std::string& attr);  // if there
  // Any attribute as JSON: strings, numbers, arrays of numbers; null for other types.
  nlohmann::json attr(const std::string& obj, const std::string& attr) const;
  std::optional<std::string> attr_string(const std::string& obj, const std::string& attr) const;
  std::optional<double> attr_double(const std::string& obj, const std::string& attr) const;

 private:
  File(Hid id, std::string name, std::string path = {}) : id_(id), name_(std::move(name)), path_(std::move(path)) {}
  Hid open_dataset(const std::string& path, const std::string& hint) const;
  // Refuses the file if a global heap collection (where variable-length strings live) is
  // inconsistent: libhdf5 1.10 loops forever or overruns its buffers on such heaps.
  void check_heaps() const;
  void write_raw(const std::string& path, Hid file_type, Hid mem_type, const void* data,
                 const std::vector<std::uint64_t>& dims);
  Hid id_ = -1;
  std::string name_;
  // The file on disk as this File holds it open ("/proc/self/fd/N" of pin_): the contained
  // check, the heap check and libhdf5 all read the inode opened first, so a file replaced or
  // renamed over meanwhile is not read unchecked. Empty for images (checked on load).
  std::string path_;
  int pin_ = -1;
  mutable bool heaps_checked_ = false;
};

// The global heap collections of an HDF5 file's bytes are consistent (each object inside its
// collection, the free space exactly the rest); otherwise Exit::data naming `name`.
void check_global_heaps(const char* bytes, std::size_t size, const std::string& name);

// A dataset that grows along its first axis, chunked, so long runs stream to disk.
class Series {
 public:
  // row_shape: the shape of one step, e.g. {A, 3}; {} for a scalar per step.
  Series(File& f, const std::string& path, std::vector<std::uint64_t> row_shape, Store s = Store::f8,
         std::uint64_t chunk_rows = 256);
  Series(Series&&) noexcept;
  Series(const Series&) = delete;
  ~Series();
  // prod(row_shape) values. Rows are buffered and written a chunk at a time: call flush()
  // (or let the destructor, which cannot report errors) before the file is closed.
  void append(const double* row);
  void flush();
  std::uint64_t rows() const { return rows_ + buffered_; }

 private:
  File* file_;
  std::string path_;
  std::vector<std::uint64_t> row_shape_;
  std::uint64_t row_size_ = 1, rows_ = 0, chunk_rows_ = 256, buffered_ = 0;
  std::vector<double> buffer_;
  Hid ds_ = -1;
};

// True once a write or flush failed (a full disk): libhdf5 1.10 may then crash in its exit
// handler while closing what the failure left open, so the tools end by _exit instead.
bool write_failed();

// True when the bytes start with the HDF5 signature (at offset 0; user blocks are not used).
bool is_hdf5(const std::string& bytes_prefix);

}  // namespace tec::h5
