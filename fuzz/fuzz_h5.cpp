// libFuzzer entry: HDF5 is every tool's input, so any bytes given as a file image to what the
// tools read (cloud, /laplacian, /eigs, /target, /cover lines, attributes) must end in tec::Error.
#include <cstddef>
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "tec/core/error.hpp"
#include "tec/coverage/cover_h5.hpp"
#include "tec/io/cloud_io.hpp"
#include "tec/io/h5.hpp"
#include "tec/io/h5_probe.hpp"
#include "tec/laplace/laplace_h5.hpp"
#include "tec/robot/replay.hpp"
#include "tec/spectral/eigs_h5.hpp"
#include "tec/target/target_h5.hpp"

namespace {

template <typename F>
void expect(F&& f) {
  try {
    f();
  } catch (const tec::Error&) {
  }
}

// Every object under `path` (bounded: a file may link a group into itself).
void walk(const tec::h5::File& f, const std::string& path, int depth, int& budget) {
  if (depth > 6 || --budget < 0) return;
  expect([&] {
    for (const std::string& a : f.attr_names(path)) {
      (void)f.attr(path, a);
      (void)f.attr_string(path, a);
      (void)f.attr_double(path, a);
    }
  });
  tec::h5::Kind k = tec::h5::Kind::none;
  expect([&] { k = f.kind(path); });
  if (k == tec::h5::Kind::dataset) {
    expect([&] {
      const tec::h5::DatasetInfo info = f.info(path);
      std::vector<std::uint64_t> shape;
      if (info.dtype == "str") (void)f.read_strings(path);
      else (void)f.read_flat(path, shape);
    });
  } else if (k == tec::h5::Kind::group) {
    std::vector<std::string> children;
    expect([&] { children = f.children(path); });
    for (const std::string& c : children) {
      if (c == "indptr") expect([&] { (void)f.read_csc(path); });
      walk(f, path == "/" ? "/" + c : path + "/" + c, depth + 1, budget);
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  // As the tools meet a file: probed once (lib/tec/io/h5_probe), then each reader on its own
  // open, as a separate tool run would (one long sequence of every reader on one handle is
  // no tool's, and leaves libhdf5 in states no tool reaches).
  tec::h5::set_probing(true);
  try {
    (void)tec::h5::File::from_image(bytes, "fuzz.h5", false);
  } catch (const tec::Error&) {
    return 0;
  }
  tec::h5::set_probing(false);
  const auto each = [&](auto&& reader) {
    try {
      const tec::h5::File f = tec::h5::File::from_image(bytes, "fuzz.h5", false);
      reader(f);
    } catch (const tec::Error&) {
    }
  };
  each([](const tec::h5::File& f) { (void)tec::io::read_cloud_h5(f, true); });
  each([](const tec::h5::File& f) { (void)tec::io::read_history(f); });
  each([](const tec::h5::File& f) { (void)tec::laplace::read_laplacian(f); });
  each([](const tec::h5::File& f) { (void)tec::spectral::read_eigs(f); });
  each([](const tec::h5::File& f) { (void)tec::target::read_target(f); });
  each([](const tec::h5::File& f) { (void)tec::robot::read_cover_lines(f, 0); });
  each([](const tec::h5::File& f) { (void)tec::coverage::load_problem(f, nullptr); });
  // tec-info's and tec-diff's walk over everything.
  each([](const tec::h5::File& f) {
    int budget = 64;
    walk(f, "/", 0, budget);
  });
  return 0;
}
