#include "tec/io/h5_probe.hpp"

#include <hdf5.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "tec/core/error.hpp"
#include "tec/io/contain.hpp"

namespace tec::h5 {
namespace {

struct Walk {
  ProbeLimits limits;
  const std::function<void()>* check_heaps = nullptr;
  unsigned long long data_read = 0;
};

constexpr int kChildOutOfMemory = 3;
constexpr int kChildDamagedHeap = 4;
constexpr int kChildUnopened = 5;  // libhdf5 could not open the file at all (nothing was walked)

// The values of one attribute or dataset, read as libhdf5's native memory type and released
// again (variable-length strings and sequences included: their heap reads are where damaged
// files crashed libhdf5).
void read_values(hid_t obj, hid_t file_type, hid_t space, bool is_attribute, unsigned long long bound, Walk& w) {
  const hid_t mem = H5Tget_native_type(file_type, H5T_DIR_DEFAULT);
  if (mem < 0) return;
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  const std::size_t size = H5Tget_size(mem);
  if (n > 0 && size > 0 && static_cast<unsigned long long>(n) <= bound / size &&
      w.data_read + static_cast<unsigned long long>(n) * size <= w.limits.data_bytes) {
    const std::size_t bytes = static_cast<std::size_t>(n) * size;
    w.data_read += bytes;
    if (w.check_heaps && *w.check_heaps && (H5Tdetect_class(mem, H5T_VLEN) > 0 || H5Tis_variable_str(mem) > 0)) {
      try {
        (*w.check_heaps)();
      } catch (const tec::Error&) {
        _exit(kChildDamagedHeap);
      }
      w.check_heaps = nullptr;
    }
    std::vector<unsigned char> buf(bytes);
    const herr_t ok = is_attribute ? H5Aread(obj, mem, buf.data()) : H5Dread(obj, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data());
    if (ok >= 0 && (H5Tdetect_class(mem, H5T_VLEN) > 0 || H5Tis_variable_str(mem) > 0))
      H5Dvlen_reclaim(mem, space, H5P_DEFAULT, buf.data());
  }
  H5Tclose(mem);
}

herr_t visit_attribute(hid_t loc, const char* name, const H5A_info_t*, void* data) {
  Walk& w = *static_cast<Walk*>(data);
  const hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
  if (a < 0) return 0;
  const hid_t type = H5Aget_type(a);
  const hid_t space = H5Aget_space(a);
  if (type >= 0 && space >= 0) read_values(a, type, space, true, 1ull << 20, w);
  if (space >= 0) H5Sclose(space);
  if (type >= 0) H5Tclose(type);
  H5Aclose(a);
  return 0;
}

void visit_dataset(hid_t ds, Walk& w) {
  const hid_t type = H5Dget_type(ds);
  const hid_t space = H5Dget_space(ds);
  const hid_t dcpl = H5Dget_create_plist(ds);
  (void)H5Dget_storage_size(ds);
  if (dcpl >= 0 && space >= 0 && H5Pget_layout(dcpl) == H5D_CHUNKED) {
    // The chunk index (a B-tree) is what H5Dread walks first.
    hsize_t chunks = 0;
    const int rank = H5Sget_simple_extent_ndims(space);
    if (rank > 0 && rank <= 32 && H5Dget_num_chunks(ds, space, &chunks) >= 0) {
      std::vector<hsize_t> offset(static_cast<std::size_t>(rank));
      unsigned mask = 0;
      haddr_t addr = 0;
      hsize_t size = 0;
      for (hsize_t i = 0; i < chunks && i < 100000; ++i)
        if (H5Dget_chunk_info(ds, space, i, offset.data(), &mask, &addr, &size) < 0) break;
    }
  }
  // Values only where libhdf5 follows pointers in them (variable-length strings and
  // sequences, into the global heap); fixed-size values are copied or inflated from the
  // chunks indexed above, where damage is an error, not a crash.
  const bool indirect = type >= 0 && (H5Tdetect_class(type, H5T_VLEN) > 0 || H5Tis_variable_str(type) > 0);
  if (indirect && space >= 0) read_values(ds, type, space, false, w.limits.dataset_bytes, w);
  if (dcpl >= 0) H5Pclose(dcpl);
  if (space >= 0) H5Sclose(space);
  if (type >= 0) H5Tclose(type);
}

// Twice: a damaged attribute table that fails one iteration leaves libhdf5's cached header
// such that the next iteration (a tool's has_attr after attr_names) crashes.
void visit_attributes(hid_t o, Walk& w) {
  for (int pass = 0; pass < 2; ++pass) {
    hsize_t at = 0;
    H5Aiterate2(o, H5_INDEX_NAME, H5_ITER_NATIVE, &at, visit_attribute, &w);
  }
}

herr_t collect_link(hid_t, const char* name, const H5L_info_t*, void* data) {
  auto& names = *static_cast<std::vector<std::string>*>(data);
  names.emplace_back(name);
  return names.size() < 100000 ? 0 : 1;
}

// By links, as the tools reach objects (by path): a damaged object does not end the walk,
// as it would end H5Ovisit's; every object once, whatever links lead to it.
void visit_group(hid_t g, int depth, Walk& w, std::set<std::string>& seen) {
  visit_attributes(g, w);
  std::vector<std::string> names;
  hsize_t at = 0;
  H5Literate(g, H5_INDEX_NAME, H5_ITER_NATIVE, &at, collect_link, &names);
  for (const std::string& name : names) {
    const hid_t o = H5Oopen(g, name.c_str(), H5P_DEFAULT);
    if (o < 0) continue;
#if H5_VERSION_GE(1, 12, 0)
    H5O_info2_t info;
    const bool known = H5Oget_info3(o, &info, H5O_INFO_BASIC) >= 0;
    const std::string id = known ? std::string(reinterpret_cast<const char*>(&info.token), sizeof info.token) : name;
#else
    H5O_info_t info;
    const bool known = H5Oget_info2(o, &info, H5O_INFO_BASIC) >= 0;
    const std::string id = known ? std::to_string(info.addr) : name;
#endif
    if (known && seen.insert(id).second) {
      if (info.type == H5O_TYPE_GROUP) {
        if (depth < 64) visit_group(o, depth + 1, w, seen);
      } else {
        visit_attributes(o, w);
        if (info.type == H5O_TYPE_DATASET) visit_dataset(o, w);
      }
    }
    H5Oclose(o);
  }
}

// Set when libhdf5 reports an allocation it could not make: within the walk's allowance that
// is a size read from a damaged header, which the tool itself would try to allocate for real.
bool g_out_of_memory = false;

herr_t note_allocation_failure(hid_t stack, void*) {
  H5Ewalk2(
      stack, H5E_WALK_DOWNWARD,
      [](unsigned, const H5E_error2_t* e, void*) -> herr_t {
        if (e->min_num == H5E_CANTALLOC || e->min_num == H5E_NOSPACE) g_out_of_memory = true;
        return 0;
      },
      nullptr);
  return 0;
}


// The walk, in the child: 0, or kChildOutOfMemory / kChildDamagedHeap / kChildUnopened.
int walk(const std::string& path, const std::string* image, const std::function<void()>& check_heaps, const ProbeLimits& limits) {
  H5Eset_auto2(H5E_DEFAULT, note_allocation_failure, nullptr);
  hid_t file = -1;
  if (image) {
    const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    H5Pset_fapl_core(fapl, 1 << 20, 0);
    H5Pset_file_image(fapl, const_cast<char*>(image->data()), image->size());
    file = H5Fopen("tec-probe", H5F_ACC_RDONLY, fapl);
  } else {
    file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  }
  if (file >= 0) {
    Walk w{limits, &check_heaps};
    std::set<std::string> seen;
    visit_group(file, 0, w, seen);
    H5Fclose(file);  // damaged attribute messages also crashed libhdf5 at close (h5-6)
  } else if (!g_out_of_memory) {
    return kChildUnopened;
  }
  return g_out_of_memory ? kChildOutOfMemory : 0;
}

std::atomic<bool> g_probing{true};

}  // namespace

void set_probing(bool on) { g_probing = on; }

bool probe_untrusted(const std::string& path, const std::string* image, const std::string& name,
                     const std::function<void()>& check_heaps, const ProbeLimits& limits) {
  if (!g_probing || !io::containment_enabled()) return true;
  // A file already walked in this process, unchanged since, is not walked again (tec-eval
  // and tec-collect open the same preprocessing for every run).
  struct stat st {};
  std::string key;
  if (!image && ::stat(path.c_str(), &st) == 0)
    key = std::to_string(st.st_dev) + ":" + std::to_string(st.st_ino) + ":" + std::to_string(st.st_size) + ":" +
          std::to_string(st.st_mtim.tv_sec) + "." + std::to_string(st.st_mtim.tv_nsec);
  static std::mutex walked_mutex;
  static std::set<std::string> walked;
  if (!key.empty()) {
    std::lock_guard<std::mutex> lock(walked_mutex);
    if (walked.count(key)) return true;
  }
  io::ContainLimits cl;
  cl.seconds = limits.seconds;
  cl.memory = limits.memory;
  const io::ChildResult r = io::run_in_child([&] { return walk(path, image, check_heaps, limits); }, cl);
  const std::string who = "damaged HDF5 file: the HDF5 library";
  if (r.end == io::ChildEnd::failed && r.code == kChildDamagedHeap && check_heaps) {
    check_heaps();  // throws the precise message
    fail(Exit::data, name, "damaged HDF5 file: its global heap");
  }
  if (r.end == io::ChildEnd::failed && r.code == kChildOutOfMemory)
    fail(Exit::data, name, who + " needed more than " + std::to_string(limits.memory >> 20) +
                               " MiB to read its metadata (a size in a damaged header)");
  if (r.end == io::ChildEnd::failed && r.code == kChildUnopened) return false;
  io::refuse_unless_normal(r, name, who, "reading its metadata", cl);
  if (!key.empty()) {
    std::lock_guard<std::mutex> lock(walked_mutex);
    walked.insert(key);
  }
  return true;
}

}  // namespace tec::h5
