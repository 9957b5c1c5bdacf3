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
