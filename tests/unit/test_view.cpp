#include <gtest/gtest.h>

#include "tec/io/cloud_io.hpp"
#include "tec/io/h5.hpp"
#include "tec/view/view.hpp"
#include "test_util.hpp"

using namespace tec;

TEST(View, Base64MatchesRfc4648) {
  const auto b = [](const std::string& s) { return view::base64(s.data(), s.size()); };
  EXPECT_EQ(b(""), "");
  EXPECT_EQ(b("f"), "Zg==");
  EXPECT_EQ(b("fo"), "Zm8=");
  EXPECT_EQ(b("foo"), "Zm9v");
  EXPECT_EQ(b("foob"), "Zm9vYg==");
  EXPECT_EQ(b("fooba"), "Zm9vYmE=");
  EXPECT_EQ(b("foobar"), "Zm9vYmFy");
  const unsigned char high[] = {0xff, 0xfe, 0x00};
  EXPECT_EQ(view::base64(high, 3), "//4A");
}

TEST(View, PageDataDecimatesAndNamesWhatItShows) {
  TempDir d;
  Cloud c;
  c.points.resize(1000, 3);
  for (Eigen::Index i = 0; i < 1000; ++i) c.points.row(i) << double(i % 40) * 0.001, double(i / 40) * 0.001, 0.0;
  {
    h5::File f = h5::File::create(d / "c.h5");
    io::write_cloud_h5(f, c);
    Eigen::VectorXd p = Eigen::VectorXd::Zero(1000);
    p[7] = 1;
    f.write_vector("/target/p", p);
  }
  const h5::File f = h5::File::open(d / "c.h5");
  view::Options o;
  o.max_points = 300;
  const nlohmann::json j = view::page_data(f, "c.h5", o);
  EXPECT_EQ(j["points_total"], 1000);
  EXPECT_EQ(j["points_shown"], 250);  // every 4th: ceil(1000 / 300)
  EXPECT_EQ(j["buffers"]["positions"]["length"], 750);
  EXPECT_NE(j["note"].get<std::string>().find("250 of 1000"), std::string::npos);
  EXPECT_EQ(j["default_field"], "target");
  EXPECT_FALSE(j.contains("trajectory"));  // a target, not a run: no timeline
  o.field = "coverage";
  expect_error([&] { view::page_data(f, "c.h5", o); }, Exit::usage, "--field 'coverage'", "target");
  // The page: the data cannot end its script element early, and it names the file.
  nlohmann::json tricky = {{"history", {"a </script> b"}}};
  const std::string html = view::page(tricky, "/* viewer */", "licence", "t<1>");
  EXPECT_EQ(html.find("a </script>"), std::string::npos);
  EXPECT_NE(html.find("a <\\/script> b"), std::string::npos);
  EXPECT_NE(html.find("<title>t&lt;1&gt;</title>"), std::string::npos);
}

// Issue 33: the page draws the surface as triangles: a mesh's own faces, a cloud's Delaunay fans
// (a 30 × 30 grid: its 2 × 29 × 29 cells, each split one way or the other, and nothing across
// the open border), each triangle once.
TEST(View, TheSurfaceIsAMeshsFacesOrACloudsFans) {
  TempDir d;
  Cloud c;
  const int n = 30;
  c.points.resize(n * n, 3);
  for (int i = 0; i < n * n; ++i) c.points.row(i) << double(i % n) * 0.001, double(i / n) * 0.001, 0.0002 * double((i * 7) % 5);
  {
    h5::File f = h5::File::create(d / "cloud.h5");
    io::write_cloud_h5(f, c);
  }
  const nlohmann::json cloud = view::page_data(h5::File::open(d / "cloud.h5"), "cloud.h5", {});
  EXPECT_EQ(cloud["surface"]["from"], "fans");
  const std::size_t fan_triangles = cloud["surface"]["triangles"].get<std::size_t>();
  EXPECT_GE(fan_triangles, std::size_t(2 * 29 * 29));  // every cell covered (overlaps counted)
  EXPECT_LE(fan_triangles, std::size_t(4 * 29 * 29));  // each triangle once, not once per fan
  c.faces.resize(2 * 29 * 29, 3);
  Eigen::Index k = 0;
  for (int y = 0; y + 1 < n; ++y)
    for (int x = 0; x + 1 < n; ++x) {
      const int a = y * n + x;
      c.faces.row(k++) << a, a + 1, a + n + 1;
      c.faces.row(k++) << a, a + n + 1, a + n;
    }
  {
    h5::File f = h5::File::create(d / "mesh.h5");
    io::write_cloud_h5(f, c);
  }
  const nlohmann::json mesh = view::page_data(h5::File::open(d / "mesh.h5"), "mesh.h5", {});
  EXPECT_EQ(mesh["surface"]["from"], "faces");
  EXPECT_EQ(mesh["surface"]["triangles"], 2 * 29 * 29);
  EXPECT_EQ(mesh["buffers"]["triangles"]["length"], 3 * 2 * 29 * 29);
  EXPECT_EQ(mesh["buffers"]["normals"]["length"], 3 * n * n);
}
