#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "tec/core/error.hpp"
#include "tec/io/cloud.hpp"
#include "tec/io/ply.hpp"
#include "test_util.hpp"

using namespace tec;

namespace {

// One element with a property of every scalar type, extreme values included, and a list.
ply::File every_type_doc(ply::Format f) {
  ply::File d;
  d.format = f;
  d.comments = {"written by test", "second comment"};
  d.obj_info = {"info line"};
  ply::Element e;
  e.name = "vertex";
  e.count = 4;
  struct Col {
    const char* name;
    ply::Type t;
    std::vector<double> v;
  };
  const double fmin = double(std::numeric_limits<float>::denorm_min());
  std::vector<Col> cols = {
      {"a_i8", ply::Type::int8, {-128, 127, 0, -1}},
      {"a_u8", ply::Type::uint8, {0, 255, 1, 128}},
      {"a_i16", ply::Type::int16, {-32768, 32767, 0, -2}},
      {"a_u16", ply::Type::uint16, {0, 65535, 3, 4}},
      {"a_i32", ply::Type::int32, {-2147483648.0, 2147483647.0, 0, -5}},
      {"a_u32", ply::Type::uint32, {0, 4294967295.0, 6, 7}},
      {"a_f32", ply::Type::float32, {double(0.1f), -double(std::numeric_limits<float>::max()), fmin, 1e-30f}},
      {"a_f64", ply::Type::float64, {0.1, -std::numeric_limits<double>::max(), std::numeric_limits<double>::denorm_min(), M_PI}},
  };
  for (auto& c : cols) {
    ply::Property p;
    p.name = c.name;
    p.type = c.t;
    p.values = c.v;
    e.properties.push_back(p);
  }
  ply::Property list;
  list.name = "items";
  list.is_list = true;
  list.count_type = ply::Type::uint16;
  list.type = ply::Type::float64;
  list.values = {1.5, 2.5, 3.5, -0.25, 1e300};
  list.offsets = {0, 3, 3, 4, 5};  // lengths 3, 0, 1, 1
  e.properties.push_back(list);
  d.elements.push_back(e);
  ply::Element empty;
  empty.name = "nothing";
  empty.count = 0;
  d.elements.push_back(empty);
  return d;
}

void expect_same(const ply::File& a, const ply::File& b) {
  ASSERT_EQ(a.elements.size(), b.elements.size());
  EXPECT_EQ(a.comments, b.comments);
  EXPECT_EQ(a.obj_info, b.obj_info);
  for (std::size_t i = 0; i < a.elements.size(); ++i) {
    const auto &ea = a.elements[i], &eb = b.elements[i];
    EXPECT_EQ(ea.name, eb.name);
    EXPECT_EQ(ea.count, eb.count);
    ASSERT_EQ(ea.properties.size(), eb.properties.size());
    for (std::size_t k = 0; k < ea.properties.size(); ++k) {
      const auto &pa = ea.properties[k], &pb = eb.properties[k];
      EXPECT_EQ(pa.name, pb.name);
      EXPECT_EQ(pa.type, pb.type);
      EXPECT_EQ(pa.is_list, pb.is_list);
      EXPECT_EQ(pa.offsets, pb.offsets);
      ASSERT_EQ(pa.values.size(), pb.values.size());
      for (std::size_t j = 0; j < pa.values.size(); ++j)  // bit-exact, not approximately equal
        EXPECT_EQ(std::memcmp(&pa.values[j], &pb.values[j], sizeof(double)), 0) << pa.name << "[" << j << "]";
    }
  }
}

}  // namespace

class PlyRoundTrip : public ::testing::TestWithParam<ply::Format> {};

TEST_P(PlyRoundTrip, EveryTypeBitExact) {
  const ply::File doc = every_type_doc(GetParam());
  const std::string bytes = ply::serialize(doc);
  const ply::File back = ply::parse(bytes, "mem.ply");
  EXPECT_EQ(back.format, GetParam());
  expect_same(doc, back);
  EXPECT_EQ(ply::serialize(back), bytes);  // and the bytes themselves are stable
}

INSTANTIATE_TEST_SUITE_P(Encodings, PlyRoundTrip,
                         ::testing::Values(ply::Format::ascii, ply::Format::binary_little_endian,
                                           ply::Format::binary_big_endian));

TEST(Ply, BigEndianBytesAreBigEndian) {
  ply::File d;
  d.format = ply::Format::binary_big_endian;
  ply::Element e;
  e.name = "vertex";
  e.count = 1;
  ply::Property p;
  p.name = "v";
  p.type = ply::Type::uint32;
  p.values = {0x01020304};
  e.properties.push_back(p);
  d.elements.push_back(e);
  const std::string s = ply::serialize(d);
  EXPECT_EQ(s.substr(s.size() - 4), std::string("\x01\x02\x03\x04", 4));
}

TEST(Ply, HandWrittenAsciiWithFacesAndSizedTypeNames) {
  const std::string text =
      "ply\r\nformat ascii 1.0\r\ncomment made by hand\r\n"
      "element vertex 4\r\nproperty float32 x\r\nproperty float32 y\r\nproperty float32 z\r\n"
      "property uint8 red\r\nproperty uint8 green\r\nproperty uint8 blue\r\nproperty float intensity\r\n"
      "element face 1\r\nproperty list uchar int vertex_indices\r\nend_header\r\n"
      "0 0 0 255 0 0 0.5\r\n1 0 0 0 255 0 1.5\n1 1 0 0 0 255 2.5\n0 1 0 1 2 3 3.5\n"
      "4 0 1 2 3\n";
  const Cloud c = cloud_from_ply(ply::parse(text, "hand.ply"), "hand.ply");
  ASSERT_EQ(c.size(), 4);
  EXPECT_EQ(c.points(2, 0), 1.0);
  EXPECT_EQ(c.colors(0, 0), 255);
  EXPECT_EQ(c.colors(3, 2), 3);
  ASSERT_EQ(c.faces.rows(), 2);  // the quad is split into a fan of two triangles
  EXPECT_EQ(c.faces(1, 0), 0);
  EXPECT_EQ(c.faces(1, 1), 2);
  EXPECT_EQ(c.faces(1, 2), 3);
  ASSERT_NE(c.field("intensity"), nullptr);
  EXPECT_EQ(c.field("intensity")->values[3], 3.5);
  EXPECT_EQ(c.comments, std::vector<std::string>{"made by hand"});
}

TEST(Ply, UnknownPropertiesAndElementsAreKeptNotFatal) {
  const std::string text =
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty double x\nproperty double y\nproperty double z\n"
      "property list uchar float weird\nproperty short scalar_quality\nelement edge 1\nproperty int vertex1\n"
      "property int vertex2\nend_header\n1 2 3 2 0.5 0.25 -7\n0 0\n";
  const ply::File doc = ply::parse(text, "x.ply");
  ASSERT_NE(doc.find("edge"), nullptr);
  const Cloud c = cloud_from_ply(doc, "x.ply");
  ASSERT_NE(c.field("quality"), nullptr);
  EXPECT_EQ(c.field("quality")->values[0], -7);
  EXPECT_EQ(c.field("weird"), nullptr);
}

TEST(Ply, CloudRoundTripKeepsEverything) {
  Cloud c;
  c.points.resize(3, 3);
  c.points << 0.1, 0.2, 0.3, -1e-9, 5, 6, 7, 8, 1e9;
  c.normals = Points::Identity(3, 3);
  c.colors.resize(3, 3);
  c.colors << 255, 0, 0, 1, 2, 3, 0, 0, 255;
  c.faces.resize(1, 3);
  c.faces << 0, 1, 2;
  c.set_field("target", Eigen::Vector3d(0.25, 0.5, 0.25));
  c.history = {"tec-synth 0.1.0 -o a.ply"};
  c.parameters = R"({"a":1})";
  c.comments = {"hello"};
  for (auto f : {ply::Format::ascii, ply::Format::binary_little_endian, ply::Format::binary_big_endian}) {
    PlyWriteOptions o;
    o.format = f;
    const Cloud b = cloud_from_ply(ply::parse(ply::serialize(cloud_to_ply(c, o)), "m"), "m");
    EXPECT_EQ(b.points, c.points);
    EXPECT_EQ(b.normals, c.normals);
    EXPECT_EQ(b.colors, c.colors);
    EXPECT_EQ(b.faces, c.faces);
    EXPECT_EQ(b.field("target")->values, c.field("target")->values);
    EXPECT_EQ(b.history, c.history);
    EXPECT_EQ(b.parameters, c.parameters);
    EXPECT_EQ(b.comments, c.comments);
  }
}

TEST(Ply, ScalarFieldsAreWrittenAsFloatScalarProperties) {
  Cloud c;
  c.points = Points::Zero(1, 3);
  c.set_field("coverage", Eigen::VectorXd::Constant(1, 0.1));
  const std::string s = ply::serialize(cloud_to_ply(c));
  EXPECT_NE(s.find("property float scalar_coverage\n"), std::string::npos);
  EXPECT_NE(s.find("format binary_little_endian 1.0\n"), std::string::npos);
}

// Bad input: each must be a tec::Error with Exit::data and a message that names the problem.
struct BadPly {
  const char* label;
  std::string bytes;
  const char* message_part;
};
inline void PrintTo(const BadPly& c, std::ostream* os) { *os << c.label; }


class PlyBadInput : public ::testing::TestWithParam<BadPly> {};

TEST_P(PlyBadInput, FailsWithClearMessage) {
  const BadPly& b = GetParam();
  expect_error([&] { cloud_from_ply(ply::parse(b.bytes, "bad.ply"), "bad.ply"); }, Exit::data,
               std::string("bad.ply: ") , b.message_part);
}

const std::string kHead3 = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n";

INSTANTIATE_TEST_SUITE_P(
    Cases, PlyBadInput,
    ::testing::Values(
        BadPly{"empty", "", "empty file"},
        BadPly{"not_ply", "PLY\nformat ascii 1.0\n", "not a PLY file"},
        BadPly{"no_end_header", "ply\nformat ascii 1.0\nelement vertex 1\n", "no end_header"},
        BadPly{"truncated", kHead3 + std::string(20, '\0'), "more than the 20 data bytes"},
        BadPly{"truncated_list", "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n" + std::string(12, '\0') + "\x03" + std::string(4, '\0'), "truncated: data ends in 'face' element 0"},
        BadPly{"lying_count", "ply\nformat binary_little_endian 1.0\nelement vertex 99999999999999\nproperty double x\nproperty double y\nproperty double z\nend_header\n" + std::string(48, '\0'), "header declares 99999999999999 'vertex' elements"},
        BadPly{"huge_count_overflow", "ply\nformat ascii 1.0\nelement vertex 18446744073709551615\nproperty double x\nend_header\n1\n", "header declares"},
        BadPly{"unknown_type", "ply\nformat ascii 1.0\nelement vertex 1\nproperty int64 x\nend_header\n1\n", "unknown property type 'int64'"},
        BadPly{"unknown_format", "ply\nformat binary_middle_endian 1.0\nend_header\n", "unknown format"},
        BadPly{"bad_number", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 two 3\n", "bad number 'two'"},
        BadPly{"int_out_of_range", "ply\nformat ascii 1.0\nelement vertex 1\nproperty uchar x\nproperty float y\nproperty float z\nend_header\n300 0 0\n", "does not fit type uchar"},
        BadPly{"nan", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n1 nan 0\n", "point 1 has a non-finite coordinate"},
        BadPly{"inf", "ply\nformat ascii 1.0\nelement vertex 1\nproperty double x\nproperty double y\nproperty double z\nend_header\n0 0 -inf\n", "non-finite"},
        BadPly{"zero_points", "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\nproperty float z\nend_header\n", "no points"},
        BadPly{"no_xyz", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n1 2\n", "lacks scalar x y z"},
        BadPly{"no_vertex", "ply\nformat ascii 1.0\nelement point 1\nproperty float x\nend_header\n1\n", "no 'vertex' element"},
        BadPly{"bad_face_index", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n3 0 0 5\n", "refers to vertex 5"},
        BadPly{"duplicate_property", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float x\nend_header\n1 1\n", "duplicate property 'x'"},
        BadPly{"property_before_element", "ply\nformat ascii 1.0\nproperty float x\nend_header\n", "property before any element"},
        BadPly{"unknown_keyword", "ply\nformat ascii 1.0\nelephant vertex 1\nend_header\n", "unknown keyword 'elephant'"}),
    [](const auto& c) { return std::string(c.param.label); });

TEST(Ply, HugeCountOfPropertylessElementsIsNoWork) {
  // Found by the fuzzer: looping over 2^64 elements of nothing would never end.
  const std::string text = "ply\nformat ascii 1.0\nelement junk 18446744073709551615\nelement vertex 1\n"
                           "property float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n";
  const ply::File doc = ply::parse(text, "j.ply");
  EXPECT_EQ(cloud_from_ply(doc, "j.ply").points(0, 2), 3.0);
  EXPECT_NE(ply::serialize(doc).find("element junk 18446744073709551615"), std::string::npos);
}

TEST(Ply, ReadsOpen3dBinaryFromSharedData) {
  const std::string path = std::string(TEC_SHARED_DATA) + "/cup_X.ply";
  if (!std::ifstream(path)) GTEST_SKIP() << "shared data absent: " << path;
  const ply::File doc = ply::read(path);
  EXPECT_EQ(doc.format, ply::Format::binary_little_endian);
  const Cloud c = cloud_from_ply(doc, path);
  EXPECT_EQ(c.size(), 1734);
  ASSERT_TRUE(c.has_colors());
  // The first start position in the CSV lies near the cloud: a sanity check on decoding.
  EXPECT_GT(c.points.col(0).minCoeff(), 0.0);
  EXPECT_LT(c.points.col(0).maxCoeff(), 1.0);
  const auto red = (c.colors.col(0).array() == 255).count();
  EXPECT_GT(red, 0);
  EXPECT_LT(red, c.size());
  // Re-encoding reproduces the values bit for bit.
  const ply::File back = ply::parse(ply::serialize(doc), "again");
  expect_same(doc, back);
}
