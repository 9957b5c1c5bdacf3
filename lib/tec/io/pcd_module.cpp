// PCD through PCL, as a module the tools load only when they meet a PCD file (tec-pcd.so):
// PCL brings about a hundred libraries (VTK, Boost, OpenNI), whose loading took 60 ms of every
// tool's start. The generic PCLPointCloud2 keeps every field, whatever its type.
#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>

#include <cstring>
#include <new>
#include <stdexcept>
#include <string>

#include "tec/core/error.hpp"
#include "tec/io/pcd.hpp"
#include "tec/io/plugin.hpp"

namespace tec::io {
namespace {

double field_value(const std::uint8_t* p, std::uint8_t type) {
  auto get = [p](auto v) {
    std::memcpy(&v, p, sizeof v);
    return double(v);
  };
  switch (type) {
    case pcl::PCLPointField::INT8: return get(std::int8_t{});
    case pcl::PCLPointField::UINT8: return get(std::uint8_t{});
    case pcl::PCLPointField::INT16: return get(std::int16_t{});
    case pcl::PCLPointField::UINT16: return get(std::uint16_t{});
    case pcl::PCLPointField::INT32: return get(std::int32_t{});
    case pcl::PCLPointField::UINT32: return get(std::uint32_t{});
    case pcl::PCLPointField::FLOAT32: return get(float{});
    case pcl::PCLPointField::FLOAT64: return get(double{});
    default: return 0;
  }
}

}  // namespace

Cloud load_pcd(const std::string& file, const std::string& name) {
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  pcl::PCLPointCloud2 pc;
  int status = 0;
  try {
    status = pcl::io::loadPCDFile(file, pc);
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    // PCL's reader throws std::length_error and the like on damaged bodies: the file's fault.
    fail(Exit::data, name, std::string("not a readable PCD file (PCL: ") + e.what() + ")");
  }
  if (status < 0) fail(Exit::data, name, "not a readable PCD file");
  const std::size_t n = std::size_t(pc.width) * pc.height;
  if (pc.data.size() < n * pc.point_step) fail(Exit::data, name, "PCD data shorter than its header says");
  auto find = [&](const char* f) -> const pcl::PCLPointField* {
    for (const auto& fl : pc.fields)
      if (fl.name == f) return &fl;
    return nullptr;
  };
  auto column = [&](const pcl::PCLPointField& f, Eigen::Index i) {
    return field_value(pc.data.data() + std::size_t(i) * pc.point_step + f.offset, f.datatype);
  };
  const auto *fx = find("x"), *fy = find("y"), *fz = find("z");
  if (!fx || !fy || !fz) fail(Exit::data, name, "PCD has no x y z fields");
  Cloud c;
  c.points.resize(Eigen::Index(n), 3);
  for (Eigen::Index i = 0; i < Eigen::Index(n); ++i) c.points.row(i) << column(*fx, i), column(*fy, i), column(*fz, i);
  const auto *nx = find("normal_x"), *ny = find("normal_y"), *nz = find("normal_z");
  if (nx && ny && nz) {
    c.normals.resize(Eigen::Index(n), 3);
    for (Eigen::Index i = 0; i < Eigen::Index(n); ++i) c.normals.row(i) << column(*nx, i), column(*ny, i), column(*nz, i);
  }
  const pcl::PCLPointField* rgb = find("rgb");
  if (!rgb) rgb = find("rgba");
  if (rgb && pcl::getFieldSize(rgb->datatype) == 4) {
    c.colors.resize(Eigen::Index(n), 3);
    for (Eigen::Index i = 0; i < Eigen::Index(n); ++i) {
      std::uint32_t v;
      std::memcpy(&v, pc.data.data() + std::size_t(i) * pc.point_step + rgb->offset, 4);
      c.colors.row(i) << std::uint8_t(v >> 16), std::uint8_t(v >> 8), std::uint8_t(v);
    }
  }
  for (const auto& fl : pc.fields) {
    const std::string& f = fl.name;
    if (f == "x" || f == "y" || f == "z" || f == "normal_x" || f == "normal_y" || f == "normal_z" || &fl == rgb ||
        f == "_" || fl.count != 1)
      continue;
    Eigen::VectorXd v(static_cast<Eigen::Index>(n));
    for (Eigen::Index i = 0; i < Eigen::Index(n); ++i) v[i] = column(fl, i);
    c.set_field(f, std::move(v));
  }
  if (!pc.is_dense) {
    // Organised RGB-D clouds mark pixels without depth by NaN: those are absent points.
    std::vector<Eigen::Index> keep;
    for (Eigen::Index i = 0; i < c.size(); ++i)
      if (c.points.row(i).allFinite()) keep.push_back(i);
    if (keep.size() != std::size_t(c.size())) {
      Cloud d;
      d.points = c.points(keep, Eigen::all);
      if (c.has_normals()) d.normals = c.normals(keep, Eigen::all);
      if (c.has_colors()) d.colors = c.colors(keep, Eigen::all);
      for (const Field& f : c.fields) d.set_field(f.name, f.values(keep));
      d.comments.push_back("dropped " + std::to_string(c.size() - Eigen::Index(keep.size())) +
                           " points without depth (non-finite x y z) of an organised PCD");
      c = std::move(d);
    }
  }
  return c;
}

void save_pcd(const std::string& path, const Cloud& c, bool ascii, bool double_fields) {
  pcl::PCLPointCloud2 pc;
  pc.height = 1;
  pc.width = std::uint32_t(c.size());
  pc.is_dense = true;
  std::uint32_t offset = 0;
  auto add = [&](const std::string& name, std::uint8_t type) {
    pcl::PCLPointField f;
    f.name = name;
    f.offset = offset;
    f.datatype = type;
    f.count = 1;
    offset += std::uint32_t(pcl::getFieldSize(type));
    pc.fields.push_back(f);
  };
  for (const char* n : {"x", "y", "z"}) add(n, pcl::PCLPointField::FLOAT64);
  if (c.has_normals())
    for (const char* n : {"normal_x", "normal_y", "normal_z"}) add(n, pcl::PCLPointField::FLOAT64);
  if (c.has_colors()) add("rgb", pcl::PCLPointField::FLOAT32);  // PCL's packed 0x00RRGGBB
  // As for PLY: a field that would overflow float is stored as double.
  std::vector<bool> as_double;
  for (const Field& f : c.fields) {
    as_double.push_back(double_fields || !fits_float(f.values));
    add(f.name, as_double.back() ? pcl::PCLPointField::FLOAT64 : pcl::PCLPointField::FLOAT32);
  }
  pc.point_step = offset;
  pc.row_step = offset * pc.width;
  pc.data.resize(std::size_t(pc.row_step));
  for (Eigen::Index i = 0; i < c.size(); ++i) {
    std::uint8_t* p = pc.data.data() + std::size_t(i) * offset;
    auto put_d = [&p](double v) { std::memcpy(p, &v, 8); p += 8; };
    auto put_f = [&p](float v) { std::memcpy(p, &v, 4); p += 4; };
    for (int k = 0; k < 3; ++k) put_d(c.points(i, k));
    if (c.has_normals())
      for (int k = 0; k < 3; ++k) put_d(c.normals(i, k));
    if (c.has_colors()) {
      const std::uint32_t v = std::uint32_t(c.colors(i, 0)) << 16 | std::uint32_t(c.colors(i, 1)) << 8 | c.colors(i, 2);
      std::memcpy(p, &v, 4);
      p += 4;
    }
    for (std::size_t k = 0; k < c.fields.size(); ++k) {
      if (as_double[k]) put_d(c.fields[k].values[i]);
      else put_f(float(c.fields[k].values[i]));
    }
  }
  pcl::PCDWriter w;
  const int rc = ascii ? w.writeASCII(path, pc, Eigen::Vector4f::Zero(), Eigen::Quaternionf::Identity(), 17)
                       : w.writeBinary(path, pc);
  if (rc < 0) fail(Exit::io, path, "PCL could not write the PCD file");
}

}  // namespace tec::io

extern "C" TEC_PLUGIN_EXPORT int tec_pcd_read_v1(const std::string* file, const std::string* name, tec::Cloud* out,
                                             std::string* message) {
  return tec::io::guarded([&] { *out = tec::io::load_pcd(*file, *name); }, message);
}

extern "C" TEC_PLUGIN_EXPORT int tec_pcd_write_v1(const std::string* file, const tec::Cloud* c, int ascii, int double_fields,
                                              std::string* message) {
  return tec::io::guarded([&] { tec::io::save_pcd(*file, *c, ascii != 0, double_fields != 0); }, message);
}
