#include "tec/io/derive.hpp"

#include <algorithm>

#include "tec/core/error.hpp"
#include "tec/io/atomic.hpp"
#include "tec/io/bytes.hpp"
#include "tec/io/cloud_io.hpp"

namespace tec::io {

DerivedH5::DerivedH5(const std::string& input, AtomicOutput& out, bool hdf5_only, const std::vector<std::string>& drop)
    : out_(out), name_(display_input(input)) {
  const std::string& name = name_;
  // A stream (stdin, a FIFO, <(…)) is read once: a second open would find it empty or block.
  const bool stream = !is_regular_file(input);
  const std::string bytes = stream ? read_all(input, cloud_stream_limits(input, hdf5_only ? Format::hdf5 : Format::unknown))
                                   : std::string();
  // hdf5_only: whatever the input is, it is opened as HDF5 below, which says why it is not.
  const Format f = hdf5_only ? Format::hdf5
                   : stream ? detect_input_format(input, bytes.substr(0, 512))
                            : detect_input_format(input, read_head(input, 512));
  from_hdf5_ = f == Format::hdf5;
  in_memory_ = stream || out.is_stdout();
  if (!from_hdf5_) {
    cloud_ = stream ? parse_cloud(bytes, input) : read_cloud(input);
    cloud_.comments.clear();  // the input file's own comments ("Created by Open3D"): not this output's
    have_cloud_ = true;
    file_ = std::make_unique<h5::File>(in_memory_ ? h5::File::in_memory() : h5::File::create(out.temp_path()));
    file_->set_name(display_output(out.path()));
    write_cloud_h5(*file_, cloud_);
    return;
  }
  if (!drop.empty()) {
    source_ = std::make_unique<h5::File>(stream ? h5::File::from_image(bytes, name, false) : h5::File::open(input));
    source_->set_name(name);
    file_ = std::make_unique<h5::File>(in_memory_ ? h5::File::in_memory() : h5::File::create(out.temp_path()));
    file_->set_name(display_output(out.path()));
    for (const std::string& child : source_->children("/"))
      if (std::find(drop.begin(), drop.end(), "/" + child) == drop.end()) file_->copy_from(*source_, "/" + child);
    history_ = read_history(*source_);
    return;
  }
  if (in_memory_) {
    file_ = std::make_unique<h5::File>(h5::File::from_image(stream ? bytes : read_all(input), name, true));
  } else {
    // Check it opens as HDF5 under its own name first, so errors name the input.
    h5::File::open(input).close();
    out.write_file_contents(input);
    file_ = std::make_unique<h5::File>(h5::File::open(out.temp_path(), true));
    file_->set_name(name);
  }
}

const Cloud& DerivedH5::cloud() {
  if (!have_cloud_) {
    cloud_ = with_file(name_, [&] { return read_cloud_h5(source()); });
    have_cloud_ = true;
  }
  return cloud_;
}

DerivedH5::~DerivedH5() = default;

void DerivedH5::commit(const std::string& history_line, const std::string& parameters) {
  std::vector<std::string> history = source_ ? history_ : read_history(*file_);
  history.push_back(history_line);
  file_->remove_attr("/", "comments");  // a converted file's comments described that file, not this one
  write_root_attrs(*file_, history, parameters);
  if (in_memory_) out_.write(file_->image());
  file_->close();
  out_.commit();
}

}  // namespace tec::io
