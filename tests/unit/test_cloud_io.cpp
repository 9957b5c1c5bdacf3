#include <gtest/gtest.h>

#include <fstream>

#include "tec/io/atomic.hpp"
#include "tec/io/cloud_io.hpp"
#include "test_util.hpp"

using namespace tec;

namespace {

Cloud sample_cloud(bool normals, bool colors, bool fields) {
  Cloud c;
  const int n = 50;
  c.points.resize(n, 3);
  for (int i = 0; i < n; ++i) c.points.row(i) << 0.1 * i, std::sin(i) * 1e-3, 1.0 / (i + 3);
  if (normals) {
    c.normals.resize(n, 3);
    for (int i = 0; i < n; ++i) c.normals.row(i) = Eigen::RowVector3d(std::cos(i), std::sin(i), 0.5).normalized();
  }
  if (colors) {
    c.colors.resize(n, 3);
    for (int i = 0; i < n; ++i) c.colors.row(i) << std::uint8_t(i * 5), std::uint8_t(255 - i), std::uint8_t(i % 2 ? 255 : 0);
  }
  if (fields) {
    Eigen::VectorXd f(n);
    for (int i = 0; i < n; ++i) f[i] = 0.25 * i;  // exact in float
    c.set_field("target", f);
  }
  return c;
}

void expect_equal(const Cloud& a, const Cloud& b) {
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.normals, b.normals);
  EXPECT_EQ(a.colors, b.colors);
  ASSERT_EQ(a.fields.size(), b.fields.size());
  for (std::size_t i = 0; i < a.fields.size(); ++i) {
    EXPECT_EQ(a.fields[i].name, b.fields[i].name);
    EXPECT_EQ(a.fields[i].values, b.fields[i].values);
  }
}

}  // namespace

struct FormatCase {
  const char* ext;
  bool ascii;
};
inline void PrintTo(const FormatCase& c, std::ostream* os) { *os << c.ext; }


class CloudRoundTrip : public ::testing::TestWithParam<FormatCase> {};

TEST_P(CloudRoundTrip, BitExactInEveryFormat) {
  TempDir d;
  for (int variant = 0; variant < 4; ++variant) {
    const Cloud c = sample_cloud(variant & 1, variant & 2, variant != 0);
    const std::string path = d / ("c" + std::to_string(variant) + "." + GetParam().ext);
    io::WriteOptions wo;
    wo.ascii = GetParam().ascii;
    io::write_cloud(path, c, wo);
    SCOPED_TRACE(path);
    expect_equal(io::read_cloud(path), c);
  }
  // Only the outputs remain: no temporaries.
  EXPECT_EQ(d.files().size(), 4u);
}

INSTANTIATE_TEST_SUITE_P(Formats, CloudRoundTrip,
                         ::testing::Values(FormatCase{"ply", false}, FormatCase{"ply", true}, FormatCase{"h5", false},
                                           FormatCase{"pcd", false}, FormatCase{"pcd", true}, FormatCase{"xyz", false},
                                           FormatCase{"csv", false}),
                         [](const auto& i) { return std::string(i.param.ext) + (i.param.ascii ? "_ascii" : ""); });

TEST(CloudIo, HdfKeepsFacesHistoryAndParameters) {
  TempDir d;
  Cloud c = sample_cloud(true, true, true);
  c.faces.resize(2, 3);
  c.faces << 0, 1, 2, 2, 3, 4;
  c.history = {"tec-synth 0.1.0 -o x", "tec-convert 0.1.0 x -o y"};
  c.parameters = R"({"tool":"tec-convert"})";
  io::write_cloud(d / "c.h5", c);
  const Cloud b = io::read_cloud(d / "c.h5");
  EXPECT_EQ(b.faces, c.faces);
  EXPECT_EQ(b.history, c.history);
  EXPECT_EQ(b.parameters, c.parameters);
}

TEST(CloudIo, ContentWinsOverMisleadingExtension) {
  TempDir d;
  const Cloud c = sample_cloud(false, false, false);
  io::write_cloud(d / "really_ply.xyz", c, {io::Format::ply});
  expect_equal(io::read_cloud(d / "really_ply.xyz"), c);
}

TEST(CloudIo, TextColumnsByHeaderAndByCount) {
  EXPECT_EQ(io::parse_text_cloud("x,y,z,intensity\n1,2,3,0.5\n", "a.csv", io::Format::csv).field("intensity")->values[0], 0.5);
  const Cloud rgb = io::parse_text_cloud("0 0 0 255 0 0\n1 1 1 0 128 0\n", "a.xyz", io::Format::xyz);
  EXPECT_TRUE(rgb.has_colors());
  EXPECT_FALSE(rgb.has_normals());
  const Cloud nrm = io::parse_text_cloud("0 0 0 0 0 1\n1 1 1 1 0 0\n", "a.xyz", io::Format::xyz);
  EXPECT_TRUE(nrm.has_normals());
  expect_error([] { io::parse_text_cloud("1 2 3\n1 2\n", "bad.xyz", io::Format::xyz); }, Exit::data,
               "bad.xyz: line 2: 2 columns, expected 3");
  expect_error([] { io::parse_text_cloud("1 2 3\n1 2 x\n", "bad.xyz", io::Format::xyz); }, Exit::data,
               "line 2: not a number");
  expect_error([] { io::parse_text_cloud("# only a comment\n", "c.xyz", io::Format::xyz); }, Exit::data, "no points");
  expect_error([] { io::parse_text_cloud("0 nan 0\n", "n.xyz", io::Format::xyz); }, Exit::data, "non-finite");
}

class MeshFormats : public ::testing::TestWithParam<const char*> {};

TEST_P(MeshFormats, PyramidHasFiveJoinedVerticesAndFourTriangles) {
  const std::string path = std::string(TEC_TESTDATA) + "/meshes/" + GetParam();
  const Cloud c = io::read_cloud(path);
  EXPECT_EQ(c.size(), 5) << "vertices shared between triangles must be joined";
  ASSERT_EQ(c.faces.rows(), 4);
  // The apex is in every triangle.
  Eigen::Index apex = -1;
  for (Eigen::Index i = 0; i < c.size(); ++i)
    if (std::abs(c.points(i, 2) - 0.5) < 1e-6) apex = i;
  ASSERT_GE(apex, 0);
  for (Eigen::Index f = 0; f < 4; ++f) EXPECT_TRUE((c.faces.row(f).array() == apex).any()) << "face " << f;
  // Total area: four triangles of base 1 and slant height sqrt(0.5).
  double area = 0;
  for (Eigen::Index f = 0; f < 4; ++f) {
    const Eigen::Vector3d a = c.points.row(c.faces(f, 0)), b = c.points.row(c.faces(f, 1)), e = c.points.row(c.faces(f, 2));
    area += 0.5 * (b - a).cross(e - a).norm();
  }
  EXPECT_NEAR(area, 2 * std::sqrt(0.5), 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Assimp, MeshFormats,
                         ::testing::Values("pyramid.obj", "pyramid.off", "pyramid.stl", "pyramid_binary.stl",
                                           "pyramid.gltf", "pyramid_external.gltf", "pyramid.glb"),
                         [](const auto& i) {
                           std::string s = i.param;
                           for (auto& ch : s)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return s;
                         });

TEST(CloudIo, PlyMeshKeepsFacesThroughHdf) {
  TempDir d;
  const Cloud m = io::read_cloud(std::string(TEC_TESTDATA) + "/meshes/pyramid.off");
  io::write_cloud(d / "m.ply", m);
  io::write_cloud(d / "m.h5", io::read_cloud(d / "m.ply"));
  EXPECT_EQ(io::read_cloud(d / "m.h5").faces, m.faces);
}

TEST(CloudIo, CsvEmptyCellIsAnErrorNotAShiftedColumn) {
  expect_error([] { io::parse_text_cloud("x,y,z\n0,,1\n", "e.csv", io::Format::csv); }, Exit::data,
               "e.csv: line 2: empty cell");
  const Cloud c = io::parse_text_cloud("x;y;z\n0;1.5;2\n", "semi.csv", io::Format::csv);  // ';' files
  EXPECT_EQ(c.size(), 1);
  // Longer than any small-string buffer: the delimiter is detected on the file itself.
  std::string longer = "x,y,z,intensity\n";
  for (int i = 0; i < 50; ++i) longer += "0.125,0.25,0.5,1\n";
  longer += "1,2,,4\n";
  expect_error([&] { io::parse_text_cloud(longer, "long.csv", io::Format::csv); }, Exit::data, "line 52: empty cell");
}

TEST(CloudIo, XyzCarriesHistory) {
  TempDir d;
  Cloud c = sample_cloud(false, false, true);
  c.history = {"tec-synth 0.1.0 -o x y z"};  // "x y z" must not be taken for a column header
  c.parameters = R"({"tool":"tec-synth"})";
  io::write_cloud(d / "h.xyz", c);
  const Cloud b = io::read_cloud(d / "h.xyz");
  EXPECT_EQ(b.history, c.history);
  EXPECT_EQ(b.parameters, c.parameters);
  expect_equal(b, c);
}

TEST(CloudIo, HdfIntegerColoursAreValuesNotFractions) {
  h5::File f = h5::File::in_memory();
  f.write_matrix("/points", h5::RowMatrixXd::Zero(2, 3));
  f.write_i64("/colors", {255, 0, 0, 10, 20, 30});
  tec::h5::File g = h5::File::from_image(f.image(), "c.h5", false);
  (void)g;
  // write_i64 stores a vector; reshape through a matrix dataset instead.
  h5::File m = h5::File::in_memory();
  m.write_matrix("/points", h5::RowMatrixXd::Zero(2, 3));
  h5::RowMatrixXd col(2, 3);
  col << 255, 0, 0, 10, 20, 30;
  m.write_i32("/colors", std::vector<std::int32_t>{255, 0, 0, 10, 20, 30}.data(), 2, 3);
  const Cloud c = io::read_cloud_h5(m);
  EXPECT_EQ(c.colors(1, 2), 30);
  m.write_matrix("/colors", col / 255.0);  // floats are fractions
  EXPECT_EQ(io::read_cloud_h5(m).colors(1, 1), 20);
}

TEST(CloudIo, PlyFieldTooLargeForFloatBecomesDouble) {
  Cloud c = sample_cloud(false, false, false);
  Eigen::VectorXd big = Eigen::VectorXd::Constant(c.size(), 1e300);
  c.set_field("huge", big);
  c.set_field("small", Eigen::VectorXd::Constant(c.size(), 0.5));
  const ply::File doc = cloud_to_ply(c);
  EXPECT_EQ(doc.find("vertex")->find("scalar_huge")->type, ply::Type::float64);
  EXPECT_EQ(doc.find("vertex")->find("scalar_small")->type, ply::Type::float32);
  EXPECT_EQ(cloud_from_ply(ply::parse(ply::serialize(doc), "m"), "m").field("huge")->values[0], 1e300);
}

TEST(CloudIo, OrganisedPcdDropsPointsWithoutDepth) {
  const std::string pcd =
      "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 2\n"
      "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 4\nDATA ascii\n0 0 0\nnan nan nan\n1 0 0\n0 1 0\n";
  TempDir d;
  io::write_file_atomic(d / "o.pcd", pcd);
  const Cloud c = io::read_cloud(d / "o.pcd");
  EXPECT_EQ(c.size(), 3);
  EXPECT_EQ(c.points(1, 0), 1.0);
}

TEST(CloudIo, BadInputs) {
  TempDir d;
  expect_error([&] { io::read_cloud(d / "nope.ply"); }, Exit::no_input, "nope.ply: cannot open");
  io::write_file_atomic(d / "empty.ply", "");
  expect_error([&] { io::read_cloud(d / "empty.ply"); }, Exit::data, "empty.ply: empty file");
  io::write_file_atomic(d / "junk.bin", "\x01\x02\x03 garbage");
  expect_error([&] { io::read_cloud(d / "junk.bin"); }, Exit::data, "junk.bin: unknown format");
  io::write_file_atomic(d / "broken.obj", "v 1 2\nf 1 2 3\n");
  expect_error([&] { io::read_cloud(d / "broken.obj"); }, Exit::data, "broken.obj: ");
  expect_error([&] { io::read_cloud(d.path().string()); }, Exit::no_input, "is a directory");
  h5::File f = h5::File::create(d / "nopoints.h5");
  f.write_vector("/something", Eigen::Vector2d(1, 2));
  f.close();
  expect_error([&] { io::read_cloud(d / "nopoints.h5"); }, Exit::data, "nopoints.h5: no dataset '/points'");
  expect_error([&] { io::write_cloud(d / "out.obj", sample_cloud(false, false, false)); }, Exit::usage,
               "writing obj is not supported");
  expect_error([&] { io::write_cloud(d / "out.unknownext", sample_cloud(false, false, false)); }, Exit::usage,
               "cannot tell the output format");
}

TEST(CloudIo, ReadsSharedPlateCloud) {
  const std::string path = std::string(TEC_SHARED_DATA) + "/plate_shapes.ply";
  if (!std::ifstream(path)) GTEST_SKIP() << "shared data absent";
  const Cloud c = io::read_cloud(path);
  EXPECT_EQ(c.size(), 7876);
  EXPECT_TRUE(c.has_colors());
}
