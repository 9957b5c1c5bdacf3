#pragma once
// An untrusted HDF5 file is first read by libhdf5 in a child process: damaged object headers
// and attribute messages crash or hang libhdf5 1.10 (fuzz/RESULTS.md, h5-1 … h5-10) where no
// check of tec's can see them coming. The child walks every object the tools could read
// (attributes with their values, dataset headers, chunk indexes, variable-length datasets'
// values); if it dies, runs out of time or of memory, the file is refused before the tool
// touches it.
#include <functional>
#include <string>

namespace tec::h5 {

struct ProbeLimits {
  unsigned seconds = 60;                         // wall time of the child's walk
  unsigned long long memory = 4ull << 30;        // address space the child may add (not under ASan)
  unsigned long long data_bytes = 64ull << 20;   // dataset values read in all
  unsigned long long dataset_bytes = 16ull << 20;  // a larger dataset: header and chunk index only
};

// Refuses (Exit::data, naming `name`) a file whose walk does not end normally. `path` is a
// regular file; `image`, when not null, is the file's bytes (stdin, FIFO) and `path` unused.
// `check_heaps`, if set, runs (in the child) before the first variable-length value is read and
// throws tec::Error on heaps libhdf5 would loop on; the parent then runs it for the message.
// TEC_CONTAIN=0 skips the walk (files from a trusted source, many small reads; see io/contain).
// False when libhdf5 could not open the file at all, so nothing was walked: the caller must not
// read it unless it knows why (a file renamed over is retried; otherwise its own open fails).
bool probe_untrusted(const std::string& path, const std::string* image, const std::string& name,
                     const std::function<void()>& check_heaps, const ProbeLimits& limits = {});

// For the fuzz harness only: after one probe of an image, its several opens (one per reader,
// as separate tool runs would) skip the walk. Tools never call this.
void set_probing(bool on);

}  // namespace tec::h5
