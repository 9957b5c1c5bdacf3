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
  // holds the cloud. Errors reading it name the input.
  DerivedH5(const std::string& input, AtomicOutput& out);
  ~DerivedH5();
  DerivedH5(const DerivedH5&) = delete;
  DerivedH5& operator=(const DerivedH5&) = delete;

  h5::File& file() { return *file_; }
  const Cloud& cloud() const { return cloud_; }  // the input's points, colours, normals, fields
  bool from_hdf5() const { return from_hdf5_; }
  // Appends the history line, sets the parameters, writes the bytes out (stdout) or closes
  // the temporary, and commits the output.
  void commit(const std::string& history_line, const std::string& parameters);

 private:
  AtomicOutput& out_;
  std::unique_ptr<h5::File> file_;
  Cloud cloud_;
  bool in_memory_ = false, from_hdf5_ = false;
};

}  // namespace tec::io
