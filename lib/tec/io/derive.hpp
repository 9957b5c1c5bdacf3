#pragma once
// The HDF5 output of a pipeline stage: everything its input holds, plus what the stage adds
// (tec-eigs adds /eigs, tec-target /target, …), so one file flows down the pipeline.
#include <memory>
#include <string>
#include <vector>

#include "tec/io/cloud.hpp"
#include "tec/io/h5.hpp"

namespace tec::io {

class AtomicOutput;

class DerivedH5 {
 public:
  // An HDF5 input is copied: byte for byte into the output's temporary (a named input and
  // output), or in memory (stdin or stdout). Any other cloud format starts a new file that
  // holds the cloud, unless `hdf5_only` (then it is refused as not HDF5). Errors reading it
  // name the input.
  // `drop` (an HDF5 input only): top-level groups or datasets left out of the output — a
  // coverage run's output without the input's /laplacian and /eigs (tec-cover --lean). The
  // tool then reads them from source().
  DerivedH5(const std::string& input, AtomicOutput& out, bool hdf5_only = false, const std::vector<std::string>& drop = {});
  ~DerivedH5();
  DerivedH5(const DerivedH5&) = delete;
  DerivedH5& operator=(const DerivedH5&) = delete;

  h5::File& file() { return *file_; }
  // Where the input's data is read: the output itself, or with `drop` the input.
  h5::File& source() { return source_ ? *source_ : *file_; }
  // The input's points, colours, normals, fields (read from an HDF5 input on first use).
  const Cloud& cloud();
  bool from_hdf5() const { return from_hdf5_; }
  // Appends the history line, sets the parameters, writes the bytes out (stdout) or closes
  // the temporary, and commits the output.
  void commit(const std::string& history_line, const std::string& parameters);

 private:
  AtomicOutput& out_;
  std::unique_ptr<h5::File> file_, source_;
  std::vector<std::string> history_;  // with `drop`: the input's (the output starts empty)
  Cloud cloud_;
  std::string name_;
  bool in_memory_ = false, from_hdf5_ = false, have_cloud_ = false;
};

}  // namespace tec::io
