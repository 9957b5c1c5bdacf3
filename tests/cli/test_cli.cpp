// The tools as a user meets them: exit codes, messages, files left behind, pipes.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <regex>
#include <sstream>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "../unit/test_util.hpp"
#include "run.hpp"
#include "tec/core/strings.hpp"
#include "tec/io/atomic.hpp"
#include "tec/io/bytes.hpp"
#include "tec/io/h5.hpp"
#include "tec/core/random.hpp"
#include "tec/io/cloud_io.hpp"

using nlohmann::json;

namespace {

// Every tool this build made (tools/CMakeLists.txt's list: tec-view and tec-bag when built).
const std::vector<std::string> kTools = [] {
  std::vector<std::string> out;
  for (std::string_view t : tec::split_tokens(TEC_TOOLS_BUILT, ",")) out.emplace_back(t);
  return out;
}();

std::string slurp(const std::string& p) { return tec::io::read_all(p); }

json info_json(const std::string& file) {
  const RunResult r = run_tool("tec-info", {"--json", file});
  EXPECT_EQ(r.status, 0) << r.err;
  return json::parse(r.out);
}

}  // namespace

TEST(Cli, HelpAndVersionOnStdoutExitZero) {
  ASSERT_GE(kTools.size(), 13u) << TEC_TOOLS_BUILT;  // the twelve core tools and tec-view at least
  for (const auto& t : kTools) {
    const RunResult h = run_tool(t, {"--help"});
    EXPECT_EQ(h.status, 0) << t;
    EXPECT_NE(h.out.find("Usage: " + t), std::string::npos) << t;
    EXPECT_NE(h.out.find("Exit status: 0 ok, 64 usage"), std::string::npos) << t;
    EXPECT_EQ(h.err, "") << t;
    // Types and defaults, not CLI11's check descriptions ("INT:a thread count from 1 to 4096=2").
    for (const char* noise : {"INT:", "FLOAT:", "UINT:", "TEXT:", ":NUMBER", "thread count from"})
      EXPECT_EQ(h.out.find(noise), std::string::npos) << t << ": " << noise;
    EXPECT_NE(h.out.find("--threads INT (default "), std::string::npos) << t;
    const RunResult v = run_tool(t, {"--version"});
    EXPECT_EQ(v.status, 0);
    EXPECT_EQ(v.out, t + " (tec) 0.1.0\n");
  }
}

TEST(Cli, UsageErrorsExit64WithOneLine) {
  const RunResult r = run_tool("tec-info", {"--bogus", "x.ply"});
  EXPECT_EQ(r.status, 64);
  EXPECT_EQ(r.err.rfind("tec-info: error: ", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(run_tool("tec-synth", {}).status, 64);  // -o is required
  const RunResult s = run_tool("tec-synth", {"-o", "x.ply", "--shape", "banana"});
  EXPECT_EQ(s.status, 64);
  EXPECT_EQ(s.err, "tec-synth: error: unknown --shape 'banana'\n");
}

TEST(Cli, InfoReportsTheRightCountsInEveryFormat) {
  TempDir d;
  ASSERT_EQ(run_tool("tec-synth", {"-o", d / "s.ply", "-n", "777", "--shape", "torus", "--target", "stripes"}).status, 0);
  for (const char* ext : {"h5", "pcd", "xyz", "csv"}) {
    const RunResult r = run_tool("tec-convert", {d / "s.ply", "-o", d / (std::string("s.") + ext)});
    ASSERT_EQ(r.status, 0) << r.err;
  }
  ASSERT_EQ(run_tool("tec-convert", {d / "s.ply", "-o", d / "a.ply", "--ascii"}).status, 0);
  for (const char* f : {"s.ply", "a.ply", "s.h5", "s.pcd", "s.xyz", "s.csv"}) {
    const json j = info_json(d / f);
    EXPECT_EQ(j["points"], 777) << f;
    EXPECT_EQ(j["fields"]["target"]["max"], 1.0) << f;
    EXPECT_EQ(j["normals"], true) << f;
    EXPECT_EQ(j["colors"], true) << f;
    EXPECT_GT(j["mean_spacing"].get<double>(), 0) << f;
  }
  EXPECT_EQ(info_json(d / "s.ply")["ply"]["encoding"], "binary_little_endian");
  EXPECT_EQ(info_json(d / "a.ply")["ply"]["encoding"], "ascii");
  const json h = info_json(d / "s.h5");
  EXPECT_EQ(h["format"], "hdf5");
  EXPECT_EQ(h["hdf5"]["attrs"]["conventions"], "tec-1");
  EXPECT_EQ(h["history"].size(), 2u);  // tec-synth, then tec-convert
  for (const char* m : {"pyramid.obj", "pyramid.off", "pyramid.stl", "pyramid_binary.stl", "pyramid.gltf", "pyramid.glb"}) {
    const json j = info_json(std::string(TEC_TESTDATA) + "/meshes/" + m);
    EXPECT_EQ(j["points"], 5) << m;
    EXPECT_EQ(j["faces"], 4) << m;
  }
}

TEST(Cli, InfoOnSharedDataMatchesItsReadme) {
  const std::string cup = std::string(TEC_SHARED_DATA) + "/cup_X.ply";
  if (!std::ifstream(cup)) GTEST_SKIP() << "shared data absent";
  EXPECT_EQ(info_json(cup)["points"], 1734);
  EXPECT_EQ(info_json(std::string(TEC_SHARED_DATA) + "/plate_shapes.ply")["points"], 7876);
  EXPECT_EQ(info_json(std::string(TEC_SHARED_DATA) + "/cup_X.starts.csv")["points"], 10);
  EXPECT_EQ(info_json(std::string(TEC_SHARED_DATA) + "/reference/sphere2k.ply")["points"], 2000);
  EXPECT_EQ(info_json(std::string(TEC_SHARED_DATA) + "/reference/cup_X.vox3mm.ply")["points"], 1511);
  EXPECT_EQ(info_json(std::string(TEC_SHARED_DATA) + "/reference/plate_shapes.vox3mm.ply")["points"], 6228);
  // The reference's own HDF5 (written by h5py) is readable too.
  const json st = info_json(std::string(TEC_SHARED_DATA) + "/reference/sphere2k.stages.h5");
  EXPECT_EQ(st["points"], 2000);
}

struct BadCase {
  const char* label;
  std::string content;  // written to the input file; "<missing>" = no file
  const char* name;
  int status;
  const char* message;  // expected after "tec-convert: error: <file>: "
};
inline void PrintTo(const BadCase& c, std::ostream* os) { *os << c.label; }


class CliBadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(CliBadInput, CleanFailureAndNoOutput) {
  const BadCase& b = GetParam();
  TempDir d;
  const std::string in = d / b.name;
  if (b.content != "<missing>") tec::io::write_file_atomic(in, b.content);
  const RunResult r = run_tool("tec-convert", {in, "-o", d / "out.h5"});
  EXPECT_EQ(r.status, b.status) << r.err;
  const std::string expect = "tec-convert: error: " + in + ": " + b.message;
  EXPECT_EQ(r.err.substr(0, expect.size()), expect) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.out, "");
  std::vector<std::string> left = d.files();
  left.erase(std::remove(left.begin(), left.end(), std::string(b.name)), left.end());
  EXPECT_TRUE(left.empty()) << "left behind: " << left.front();
  // tec-info refuses the same input the same way.
  EXPECT_EQ(run_tool("tec-info", {in}).status, b.status);
}

const std::string kPlyHead = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\nend_header\n";

INSTANTIATE_TEST_SUITE_P(
    Cases, CliBadInput,
    ::testing::Values(
        BadCase{"missing", "<missing>", "nope.ply", 66, "cannot open: No such file or directory"},
        BadCase{"empty", "", "empty.ply", 65, "empty file"},
        BadCase{"truncated", kPlyHead + std::string(40, '\0'), "t.ply", 65, "truncated or corrupt: header declares 3 'vertex' elements, more than the 40 data bytes can hold"},
        BadCase{"counts_exceed_file", "ply\nformat ascii 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n", "lie.ply", 65, "truncated or corrupt: header declares 4000000000 'vertex' elements"},
        BadCase{"unknown_property_type", "ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n0\n", "u.ply", 65, "PLY header line 4: unknown property type 'quad'"},
        BadCase{"nan", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\nnan 0 0\n", "nan.ply", 65, "point 0 has a non-finite coordinate (NaN or Inf)"},
        BadCase{"inf_xyz", "0 0 0\n1 inf 2\n", "inf.xyz", 65, "point 1 has a non-finite coordinate"},
        BadCase{"zero_points", "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\nproperty float z\nend_header\n", "zero.ply", 65, "no points"},
        BadCase{"unknown_format", "\x7f\x45garbage", "what.bin", 65, "unknown format"},
        BadCase{"hdf5_not_really", "\x89HDF\r\n\x1a\n and then nothing", "fake.h5", 65, "corrupt HDF5 file"}),
    [](const auto& i) { return std::string(i.param.label); });

TEST(Cli, HdfWithoutExpectedGroups) {
  TempDir d;
  {
    tec::h5::File f = tec::h5::File::create(d / "other.h5");
    f.write_vector("/target/p", Eigen::Vector2d(0.5, 0.5));
  }
  const RunResult r = run_tool("tec-convert", {d / "other.h5", "-o", d / "out.ply"});
  EXPECT_EQ(r.status, 65);
  EXPECT_EQ(r.err, "tec-convert: error: " + (d / "other.h5") + ": no dataset '/points' (a tec file holds the cloud in /points)\n");
  EXPECT_EQ(d.files(), std::vector<std::string>{"other.h5"});
}

TEST(Cli, UnwritableOutputFolder) {
  TempDir d;
  const std::string out = unwritable_folder(d) + "/out.ply";
  const RunResult r = run_tool("tec-synth", {"-o", out, "-n", "10"});
  EXPECT_EQ(r.status, 73);
  EXPECT_EQ(r.err, "tec-synth: error: " + out + ": cannot create output: Permission denied\n");
  const RunResult m = run_tool("tec-synth", {"-o", d / "no/such/folder/out.ply", "-n", "10"});
  EXPECT_EQ(m.status, 73);
  EXPECT_NE(m.err.find("folder '" + (d / "no/such/folder") + "' does not exist"), std::string::npos) << m.err;
}

class CliKilled : public ::testing::TestWithParam<int> {};

TEST_P(CliKilled, MidWriteLeavesNothingAndKeepsTheOldFile) {
  const int sig = GetParam();
  TempDir d;
  const std::string out = d / "big.ply";
  tec::io::write_file_atomic(out, "old contents");
  // Large enough that the write takes a while; SIGTERM once the temporary exists.
  for (std::size_t n : {2000000u, 8000000u}) {
    const pid_t pid = fork();
    if (pid == 0) {
      const std::string tool = tool_path("tec-synth"), count = std::to_string(n);
      execl(tool.c_str(), tool.c_str(), "-o", out.c_str(), "-n", count.c_str(), "--ascii", "-q", static_cast<char*>(nullptr));
      _exit(127);
    }
    bool seen = false;
    for (int i = 0; i < 20000 && !seen; ++i) {
      for (const auto& f : d.files()) seen = seen || f.find(".tmp.") != std::string::npos;
      if (!seen) std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
    if (seen) kill(pid, sig);
    int st = 0;
    waitpid(pid, &st, 0);
    if (!seen) continue;  // finished before we saw it: try a bigger run
    ASSERT_TRUE(WIFSIGNALED(st)) << "expected death by signal " << sig;
    EXPECT_EQ(WTERMSIG(st), sig);
    EXPECT_EQ(d.files(), std::vector<std::string>{"big.ply"});
    EXPECT_EQ(slurp(out), "old contents");
    return;
  }
  FAIL() << "never saw the temporary file";
}

INSTANTIATE_TEST_SUITE_P(Signals, CliKilled, ::testing::Values(SIGTERM, SIGINT, SIGHUP),
                         [](const auto& i) { return i.param == SIGINT ? "SIGINT" : i.param == SIGTERM ? "SIGTERM" : "SIGHUP"; });

TEST(Cli, PipesThroughStdinAndStdout) {
  const RunResult s = run_tool("tec-synth", {"-o", "-", "-n", "300", "--shape", "hemisphere"});
  ASSERT_EQ(s.status, 0) << s.err;
  EXPECT_EQ(s.out.rfind("ply\n", 0), 0u);
  const RunResult h = run_tool("tec-convert", {"-", "-o", "-", "--format", "h5"}, s.out);
  ASSERT_EQ(h.status, 0) << h.err;
  EXPECT_TRUE(tec::h5::is_hdf5(h.out));
  const RunResult i = run_tool("tec-info", {"--json", "-"}, h.out);
  ASSERT_EQ(i.status, 0) << i.err;
  EXPECT_EQ(json::parse(i.out)["points"], 300);
  EXPECT_EQ(json::parse(i.out)["file"], "<stdin>");
  const RunResult p = run_tool("tec-convert", {"-", "-o", "-", "--format", "pcd"}, s.out);
  ASSERT_EQ(p.status, 0) << p.err;
  EXPECT_EQ(json::parse(run_tool("tec-info", {"--json", "-"}, p.out).out)["points"], 300);
  const RunResult bad = run_tool("tec-info", {"-"}, "not a cloud at all");
  EXPECT_EQ(bad.status, 65);
  EXPECT_EQ(bad.err, "tec-info: error: <stdin>: unknown format (expected PLY, HDF5, PCD, XYZ/CSV, OBJ, STL, OFF or glTF)\n");
}

TEST(Cli, BrokenPipeLeavesNoTemporary) {
  TempDir d;
  const std::string cmd = tool_path("tec-synth") + " -o - -n 200000 --summary " + (d / "s.json") + " | head -c 3 >/dev/null";
  const RunResult r = run_tool("/bin/sh", {"-c", cmd});
  EXPECT_EQ(r.status, 0);
  EXPECT_TRUE(d.files().empty()) << d.files().front();
}

TEST(Cli, JsonRefusedWhenStdoutCarriesData) {
  const RunResult r = run_tool("tec-synth", {"-o", "-", "--json"});
  EXPECT_EQ(r.status, 64);
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find("use --summary FILE"), std::string::npos);
  TempDir d;
  const RunResult s = run_tool("tec-synth", {"-o", "-", "-n", "50", "--summary", d / "sum.json"});
  EXPECT_EQ(s.status, 0);
  EXPECT_EQ(json::parse(slurp(d / "sum.json"))["points"], 50);
}

TEST(Cli, SummaryProblemsFailBeforeAnyOutput) {
  const RunResult r = run_tool("tec-synth", {"-o", "-", "--summary", "-"});
  EXPECT_EQ(r.status, 64);
  EXPECT_EQ(r.out, "");
  TempDir d;
  const RunResult m = run_tool("tec-synth", {"-o", d / "s.ply", "--summary", d / "missing/sum.json"});
  EXPECT_EQ(m.status, 73);
  EXPECT_TRUE(d.files().empty()) << d.files().front();
}

TEST(Cli, InfoFromStdinWithExplicitFormat) {
  const RunResult r = run_tool("tec-info", {"--json", "--from", "xyz", "-"}, "0 0 0\n1 0 0\n0 2 0\n");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["points"], 3);
}

TEST(Cli, ConvertSaysWhenFacesCannotBeKept) {
  TempDir d;
  const RunResult r = run_tool("tec-convert", {std::string(TEC_TESTDATA) + "/meshes/pyramid.obj", "-o", d / "p.xyz"});
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.err, "tec-convert: note: " + (d / "p.xyz") + ": 4 faces dropped: XYZ holds points only\n");
}

// Issue 34: a mesh's faces sampled into an even cloud: points in proportion to area on the
// faces, their normals the faces', the same bytes for the same seed, a cloud refused.
TEST(Cli, ConvertSamplesAMeshsFacesEvenlyAndRefusesACloud) {
  TempDir d;
  ASSERT_EQ(run_tool("tec-synth", {"-s", "box", "--size", "0.1", "--height", "0.05", "-n", "2000", "--mesh", "--sampling", "uneven",
                                   "--uneven-ratio", "8", "-o", d / "m.ply"})
                .status,
            0);
  const RunResult r = run_tool("tec-convert", {d / "m.ply", "--sample-faces", "0.002", "-o", d / "s.h5", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const json s = json::parse(r.out);
  // 0.04 m² at one point per 4 mm²: 10,000 expected, the rounding's spread about √N.
  EXPECT_NEAR(s["points"].get<double>(), 10000, 300);
  EXPECT_EQ(s["sampled"]["faces"], 2 * s["sampled"]["vertices"].get<int>() - 4);  // a closed genus-0 mesh
  const tec::h5::File f = tec::h5::File::open(d / "s.h5");
  const tec::h5::RowMatrixXd P = f.read_matrix("/points"), N = f.read_matrix("/normals");
  long top = 0;
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    // On a face, its normal the face's axis pointing out (the box spans z from 0 to 0.05).
    const Eigen::Vector3d q = (P.row(i).transpose() - Eigen::Vector3d(0, 0, 0.025)).cwiseQuotient(Eigen::Vector3d(0.05, 0.05, 0.025));
    Eigen::Index axis = 0;
    q.cwiseAbs().maxCoeff(&axis);
    ASSERT_NEAR(std::abs(q[axis]), 1, 1e-9) << i;
    ASSERT_NEAR(N(i, axis), q[axis] > 0 ? 1 : -1, 1e-12) << i;
    top += axis == 2 && q[2] > 0;
  }
  // The top is a quarter of the area, however unevenly its triangles are graded.
  EXPECT_NEAR(double(top) / double(P.rows()), 0.25, 0.02);
  // The same bytes for the same seed (the history names the output: one name, two folders).
  std::filesystem::create_directories(d / "a"), std::filesystem::create_directories(d / "b");
  ASSERT_EQ(run_tool("tec-convert", {d / "m.ply", "--sample-faces", "0.002", "-o", "t.ply"}, "", d / "a").status, 0);
  ASSERT_EQ(run_tool("tec-convert", {d / "m.ply", "--sample-faces", "0.002", "-o", "t.ply"}, "", d / "b").status, 0);
  EXPECT_TRUE(tec::io::read_all(d / "a/t.ply") == tec::io::read_all(d / "b/t.ply"));
  ASSERT_EQ(run_tool("tec-convert", {d / "m.ply", "--sample-faces", "0.002", "--seed", "2", "-o", "t.ply"}, "", d / "b").status, 0);
  EXPECT_FALSE(tec::io::read_all(d / "a/t.ply") == tec::io::read_all(d / "b/t.ply"));
  const RunResult cloud = run_tool("tec-convert", {d / "a/t.ply", "--sample-faces", "0.002", "-o", d / "w.ply"});
  EXPECT_EQ(cloud.status, 65);
  EXPECT_EQ(cloud.err, "tec-convert: error: " + (d / "a/t.ply") + ": has no faces to sample: --sample-faces turns a mesh into a cloud\n");
  EXPECT_FALSE(std::filesystem::exists(d / "w.ply"));
}

// Issue 34: tec-laplace names the remedy when a mesh's vertices crowd (a can's caps meshed as
// fans: vertex areas over 200:1), and is silent on a mesh graded 6:1.
TEST(Cli, LaplaceWarnsOfAMeshWhoseVertexAreasVaryWidely) {
  TempDir d;
  for (const std::string shape : {"can", "box"}) {
    ASSERT_EQ(run_tool("tec-synth", {"-s", shape, "--radius", "0.04", "--height", "0.08", "--size", "0.1", "-n", "3000", "--mesh",
                                     "--sampling", "uneven", "--uneven-ratio", "6", "-o", d / (shape + ".ply")})
                  .status,
              0);
    const RunResult r = run_tool("tec-laplace", {d / (shape + ".ply"), "-o", d / (shape + ".h5"), "--json"});
    ASSERT_EQ(r.status, 0) << r.err;
    const bool warned = r.err.find("vertex areas vary") != std::string::npos;
    EXPECT_EQ(warned, shape == "can") << r.err;
    if (shape == "can") {
      EXPECT_NE(r.err.find("tec-convert --sample-faces"), std::string::npos) << r.err;
    }
  }
}

TEST(Cli, MeshWithExternalBufferFromAnotherFolder) {
  TempDir d;
  const RunResult r = run_tool("tec-info", {"--json", std::string(TEC_TESTDATA) + "/meshes/pyramid_external.gltf"}, "",
                               d.path().string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["faces"], 4);
}

TEST(Cli, DiffToleranceDefaultsToTheGlobalAtol) {
  TempDir d;
  tec::io::write_file_atomic(d / "a.json", R"({"x": 0.0})");
  tec::io::write_file_atomic(d / "b.json", R"({"x": 1e-6})");
  EXPECT_EQ(run_tool("tec-diff", {d / "a.json", d / "b.json", "--atol", "1e-5"}).status, 0);
  EXPECT_EQ(run_tool("tec-diff", {d / "a.json", d / "b.json", "--atol", "1e-5", "--tolerance", "/x=0"}).status, 0);
  EXPECT_EQ(run_tool("tec-diff", {d / "a.json", d / "b.json", "--atol", "1e-5", "--tolerance", "/x=0,0"}).status, 1);
  const RunResult q = run_tool("tec-diff", {d / "a.json", d / "b.json", "-q"});
  EXPECT_EQ(q.status, 1);
  EXPECT_EQ(q.err, "");
}

TEST(Cli, SameArgumentsSameBytes) {
  TempDir d;
  for (const char* ext : {"ply", "h5", "pcd"}) {
    const std::string name = std::string("r.") + ext;
    const std::vector<std::string> args = {"-o", name, "--shape", "cylinder", "--noise", "0.001", "--outliers", "0.02",
                                           "--target", "x", "--seed", "9"};
    ASSERT_EQ(run_tool("tec-synth", args, "", d.path().string()).status, 0);
    const std::string first = slurp(d / name);
    std::this_thread::sleep_for(std::chrono::milliseconds(1100));  // a timestamp would now differ
    ASSERT_EQ(run_tool("tec-synth", args, "", d.path().string()).status, 0);
    EXPECT_EQ(slurp(d / name), first) << ext;
  }
}

TEST(Cli, ConfigFileAndPrintConfig) {
  TempDir d;
  const RunResult pc = run_tool("tec-synth", {"--print-config", "--shape", "disk", "-n", "123", "-o", "x.ply"});
  ASSERT_EQ(pc.status, 0);
  EXPECT_NE(pc.out.find("shape=\"disk\""), std::string::npos) << pc.out;
  tec::io::write_file_atomic(d / "run.toml", pc.out);
  const RunResult r = run_tool("tec-synth", {"--config", d / "run.toml", "-o", d / "c.ply", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["points"], 123);
  EXPECT_EQ(j["parameters"]["shape"], "disk");
  // A missing config file is a missing input (66), named.
  const RunResult bad = run_tool("tec-synth", {"--config", d / "missing.toml", "-o", d / "c.ply"});
  EXPECT_EQ(bad.status, 66);
  EXPECT_NE(bad.err.find("missing.toml: cannot open"), std::string::npos) << bad.err;
  // A flag a config file sets to false is false, in the run and in what it records.
  tec::io::write_file_atomic(d / "off.toml", "ascii=false\n");
  const RunResult off = run_tool("tec-synth", {"--config", d / "off.toml", "-o", d / "o.ply", "-n", "5", "--json"});
  ASSERT_EQ(off.status, 0) << off.err;
  EXPECT_EQ(json::parse(off.out)["parameters"]["ascii"], false);
  EXPECT_EQ(slurp(d / "o.ply").find("format ascii"), std::string::npos);
}

// CLI11 opens --config by name after tec read it to check it: a pipe or stdin read twice is
// empty the second time, and the run silently took the defaults (points = 2000 here).
TEST(Cli, ConfigFromStdinOrAPipeIsReadOnce) {
  TempDir d;
  for (const std::vector<std::string>& how : {std::vector<std::string>{"--config", "-"}, {"--config=-"}, {"--config", "/dev/stdin"}}) {
    std::vector<std::string> args = how;
    args.insert(args.end(), {"-o", d / "p.ply", "--json"});
    const RunResult r = run_tool("tec-synth", args, "points = 55\nshape = \"disk\"\n");
    ASSERT_EQ(r.status, 0) << how.back() << ": " << r.err;
    const json j = json::parse(r.out);
    EXPECT_EQ(j["points"], 55) << how.back();
    EXPECT_EQ(j["parameters"]["shape"], "disk") << how.back();
  }
  // Errors in such a config still name the line, and the source.
  const RunResult bad = run_tool("tec-synth", {"--config", "-", "-o", d / "q.ply"}, "points 55\n");
  EXPECT_EQ(bad.status, 65);
  EXPECT_NE(bad.err.find("<stdin>: line 1: expected key = value"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(d / "q.ply"));
  const RunResult unknown = run_tool("tec-synth", {"--config", "-", "-o", d / "q.ply"}, "pionts = 55\n");
  EXPECT_EQ(unknown.status, 64);
  EXPECT_NE(unknown.err.find("<stdin>: unknown key 'pionts'"), std::string::npos) << unknown.err;
}

// --print-config is how a user starts a config file: like --help it needs no input or output.
TEST(Cli, PrintConfigNeedsNoRequiredOptions) {
  const RunResult e = run_tool("tec-eigs", {"--print-config", "-k", "42"});
  ASSERT_EQ(e.status, 0) << e.err;
  EXPECT_NE(e.out.find("eigenpairs=42"), std::string::npos) << e.out;
  const RunResult s = run_tool("tec-synth", {"--print-config"});
  ASSERT_EQ(s.status, 0) << s.err;
  EXPECT_NE(s.out.find("points=2000"), std::string::npos) << s.out;
  // Without --print-config the missing option is still an error.
  const RunResult missing = run_tool("tec-eigs", {"-k", "42"});
  EXPECT_EQ(missing.status, 64);
  EXPECT_NE(missing.err.find("input is required"), std::string::npos) << missing.err;
}

TEST(Cli, ThreadsFromEnvironment) {
  TempDir d;
  auto threads = [&](const std::vector<std::string>& env, const std::vector<std::string>& extra = {}) {
    std::vector<std::string> args = {"-o", d / "t.ply", "-n", "10", "--json"};
    args.insert(args.end(), extra.begin(), extra.end());
    return json::parse(run_tool("tec-synth", args, "", "", env).out)["threads"].get<int>();
  };
  EXPECT_EQ(threads({"OMP_NUM_THREADS=3"}), 3);
  EXPECT_EQ(threads({"OMP_NUM_THREADS=", "SLURM_CPUS_PER_TASK=5"}), 5);
  EXPECT_EQ(threads({"OMP_NUM_THREADS=3"}, {"--threads", "1"}), 1);
}

TEST(Cli, ThreadsChosenAreReportedAndSmallLaplaciansUseOne) {
  TempDir d;
  auto laplace = [&](int n, const std::vector<std::string>& env) {
    const std::string cloud = d / ("c" + std::to_string(n) + ".ply");
    EXPECT_EQ(run_tool("tec-synth", {"-o", cloud, "-n", std::to_string(n), "--shape", "sphere"}).status, 0);
    return json::parse(run_tool("tec-laplace", {cloud, "-o", d / "l.h5", "--json"}, "", "", env).out);
  };
  const json small = laplace(2000, {"OMP_NUM_THREADS=2"});
  EXPECT_EQ(small["threads"], 2);
  EXPECT_EQ(small["threads_from"], "OMP_NUM_THREADS");
  EXPECT_EQ(small["laplacian_threads"], 1);  // below 20,000 points: one thread whatever --threads says
  const json large = laplace(20000, {"OMP_NUM_THREADS=", "SLURM_CPUS_PER_TASK=2"});
  EXPECT_EQ(large["threads_from"], "SLURM_CPUS_PER_TASK");
  EXPECT_EQ(large["laplacian_threads"], 2);
}

// What a batch job's --mem must cover (share/tec/slurm/resources.tsv is fitted from these): in
// bytes, and growing with the work. A million points hold 72 MB of coordinates and normals.
TEST(Cli, SummariesReportPeakMemory) {
  TempDir d;
  const auto peak = [&](const std::string& n) {
    const RunResult r = run_tool("tec-synth", {"-n", n, "-o", d / ("s" + n + ".h5"), "--json"});
    EXPECT_EQ(r.status, 0) << r.err;
    return json::parse(r.out)["peak_memory_bytes"].get<double>();
  };
  const double small = peak("10"), large = peak("1000000");
  EXPECT_GT(small, 1e6);    // a process is more than a megabyte (not KiB read as bytes)
  EXPECT_LT(small, 200e6);  // and not a thousand times that
  EXPECT_GT(large - small, 72e6);
  EXPECT_LT(large, 2e9);
}

TEST(Cli, ProgressOnlyOnATerminalAndNotWhenQuiet) {
  TempDir d;
  std::vector<std::string> files;
  for (int i = 0; i < 3; ++i) {
    files.push_back(d / ("f" + std::to_string(i) + ".ply"));
    ASSERT_EQ(run_tool("tec-synth", {"-o", files.back(), "-n", "50"}).status, 0);
  }
  const RunResult tty = run_tool_on_terminal("tec-info", files);
  EXPECT_EQ(tty.status, 0);
  EXPECT_NE(tty.err.find("tec-info: files"), std::string::npos) << tty.err;
  EXPECT_NE(tty.err.find("100% (3/3)"), std::string::npos) << tty.err;
  std::vector<std::string> quiet = files;
  quiet.insert(quiet.begin(), "-q");
  EXPECT_EQ(run_tool_on_terminal("tec-info", quiet).err, "");
  EXPECT_EQ(run_tool("tec-info", files).err, "");  // a pipe gets no progress
}

// Issue 33: into a pipe or a log, no progress bar, and one line saying what the run did; -q: nothing.
TEST(Cli, OneLineOnSuccessWhenNotATerminalAndNoneWithQuiet) {
  TempDir d;
  const RunResult r = run_tool("tec-synth", {"-o", d / "q.ply", "-n", "100000"});
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.err, "");  // no progress bar
  EXPECT_TRUE(std::regex_match(r.done, std::regex("tec-synth: " + (d / "q.ply") + ": 100000 points on a sphere, 0 in the target, [0-9.]+ s")))
      << r.done;
  const RunResult q = run_tool("tec-synth", {"-o", d / "q.ply", "-n", "1000", "-q"});
  EXPECT_EQ(q.status, 0);
  EXPECT_EQ(q.err, "");
  EXPECT_EQ(q.done, "");
}

// Every tool ends a successful run with that line, and it says the run's own figures.
TEST(Cli, EveryToolSaysWhatItDid) {
  TempDir d;
  const std::string c = cylinder_run(d.path().string(), 60);
  ASSERT_FALSE(c.empty());
  const std::vector<std::pair<std::string, std::vector<std::string>>> runs = {
      {"tec-synth", {"-o", d / "s2.ply", "-n", "500"}},
      {"tec-laplace", {d / "s2.ply", "-o", d / "l2.h5"}},
      {"tec-eigs", {d / "l2.h5", "-k", "10", "-o", d / "e2.h5"}},
      {"tec-target", {d / "e2.h5", "--disk", "0,0,0.05,0.03", "-o", d / "t2.h5"}},
      {"tec-cover", {d / "t.h5", "--start", "0.05,0,0.06", "--steps", "20", "-o", d / "c2.h5"}},
      {"tec-eval", {c}},
      {"tec-info", {c}},
      {"tec-diff", {c, c}},
      {"tec-convert", {d / "s2.ply", "-o", d / "s2.xyz"}},
      {"tec-view", {c, "-o", d / "v.html"}},
      {"tec-collect", {d.path().string(), "--json"}},
      {"tec-geodesic", {d / "s2.ply", "--from", "0,0,0.05", "-o", d / "g2.ply"}},
      {"tec-track", {"simulate", "--cover", c, "--steps", "5", "-o", d / "sim.h5"}},
      {"tec-track", {"replay", "--log", d / "sim.h5", "--cover", c, "-o", d / "rep.h5"}}};
  const std::vector<std::string> says = {": 500 points on a sphere",
                                         ": 500 points, h ",
                                         ": 10 eigenpairs of 500 points, λ up to ",
                                         ": a target on ",
                                         ": 20 steps, ε/ε₀ ",
                                         ": 1 run, epsilon_p final ",
                                         ": 5000 points",
                                         " matches ",
                                         ": 500 points from ",
                                         ": a viewer of ",
                                         " runs",
                                         ": distance from 1 point to 500, farthest ",
                                         " samples, ",
                                         " samples replayed, lines by log, torques 0 N·m RMS from the applied"};
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const RunResult r = run_tool(runs[i].first, runs[i].second);
    ASSERT_EQ(r.status, 0) << runs[i].first << ": " << r.err;
    EXPECT_EQ(r.done.rfind(runs[i].first + ": ", 0), 0u) << runs[i].first << " said '" << r.done << "' after '" << r.err << "'";
    EXPECT_NE(r.done.find(says[i]), std::string::npos) << r.done;
  }
}

TEST(Cli, DiffExitsOneAndNamesTheDifference) {
  TempDir d;
  ASSERT_EQ(run_tool("tec-synth", {"-o", d / "a.h5", "-n", "100"}).status, 0);
  ASSERT_EQ(run_tool("tec-synth", {"-o", d / "b.h5", "-n", "100", "--seed", "2"}).status, 0);
  ASSERT_EQ(run_tool("tec-synth", {"-o", d / "c.h5", "-n", "101"}).status, 0);
  EXPECT_EQ(run_tool("tec-diff", {d / "a.h5", d / "a.h5"}).status, 0);
  const RunResult r = run_tool("tec-diff", {d / "b.h5", d / "a.h5"});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("tec-diff: " + (d / "b.h5") + ": /normals: 300 of 300 values differ; worst at ["), std::string::npos) << r.err;
  const RunResult c = run_tool("tec-diff", {d / "c.h5", d / "a.h5", "--json"});
  EXPECT_EQ(c.status, 1);
  EXPECT_EQ(json::parse(c.out)["differences"][0]["what"], "shape [101,3], expected [100,3]");
  EXPECT_EQ(run_tool("tec-diff", {d / "a.h5", d / "nothing.h5"}).status, 66);
}

TEST(CliLaplace, WritesTheOperatorAndTheCloudUsed) {
  TempDir d;
  ASSERT_EQ(run_tool("tec-synth", {"-o", d / "s.ply", "-n", "2000", "--shape", "hemisphere", "--target", "disk"}).status, 0);
  const RunResult r = run_tool("tec-laplace", {d / "s.ply", "-o", d / "s.h5", "--ply", d / "b.ply", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["points"], 2000);
  EXPECT_EQ(j["method"], "robust_point_cloud");
  EXPECT_EQ(j["components"], 1);
  EXPECT_GT(j["boundary_points"].get<int>(), 20);  // the bowl's rim
  const tec::h5::File f = tec::h5::File::open(d / "s.h5");
  EXPECT_EQ(f.read_csc("/laplacian/C").rows(), 2000);
  EXPECT_EQ(f.info("/laplacian/boundary").shape, (std::vector<std::uint64_t>{2000}));
  EXPECT_NEAR(*f.attr_double("/laplacian", "h"), j["h"].get<double>(), 0);
  EXPECT_EQ(*f.attr_string("/laplacian/C", "sign"), "positive_semidefinite");
  EXPECT_EQ(f.read_vector("/fields/target").size(), 2000);  // fields travel with the points
  EXPECT_EQ(json::parse(run_tool("tec-info", {"--json", d / "b.ply"}).out)["fields"]["boundary"]["max"], 1.0);
  // Piped: PLY in, HDF5 out, the same bytes as the file written by name.
  const RunResult piped = run_tool("tec-laplace", {"-", "-o", "-"}, slurp(d / "s.ply"));
  ASSERT_EQ(piped.status, 0) << piped.err;
  tec::io::write_file_atomic(d / "piped.h5", piped.out);
  EXPECT_EQ(run_tool("tec-diff", {d / "piped.h5", d / "s.h5", "--rtol", "0", "--atol", "0"}).status, 0);
}

TEST(CliLaplace, PreprocessingIsReported) {
  TempDir d;
  // 300 points, every one twice, plus a far outlier and a NaN.
  std::string xyz;
  tec::Rng rng(3);
  for (int i = 0; i < 300; ++i) {
    const std::string line = std::to_string(rng.uniform()) + " " + std::to_string(rng.uniform()) + " 0\n";
    xyz += line + line;
  }
  xyz += "40 40 40\nnan 0 0\n";
  tec::io::write_file_atomic(d / "c.xyz", xyz);
  const RunResult plain = run_tool("tec-laplace", {d / "c.xyz", "-o", d / "o.h5"});
  EXPECT_EQ(plain.status, 65);
  EXPECT_NE(plain.err.find("non-finite"), std::string::npos);
  const RunResult r = run_tool("tec-laplace", {d / "c.xyz", "-o", d / "o.h5", "--drop-nonfinite", "--dedupe", "--sor", "10,3", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["input_points"], 602);
  EXPECT_EQ(j["removed_nonfinite"], 1);
  EXPECT_EQ(j["removed_duplicates"], 300);
  EXPECT_EQ(j["removed_outliers"], 1);
  EXPECT_EQ(j["points"], 300);
}

TEST(CliLaplace, ClearErrors) {
  TempDir d;
  tec::io::write_file_atomic(d / "few.xyz", "0 0 0\n1 0 0\n0 1 0\n1 1 0\n0.5 0.5 0.1\n");
  const RunResult few = run_tool("tec-laplace", {d / "few.xyz", "-o", d / "o.h5"});
  EXPECT_EQ(few.status, 65);
  EXPECT_EQ(few.err, "tec-laplace: error: " + (d / "few.xyz") +
                         ": 5 points are too few for 30 neighbours each (need at least 31)\n");
  EXPECT_EQ(run_tool("tec-laplace", {d / "few.xyz", "-o", d / "o.h5", "-k", "4"}).status, 0);
  const std::string mesh = std::string(TEC_TESTDATA) + "/meshes/pyramid.off";
  const RunResult vox = run_tool("tec-laplace", {mesh, "-o", d / "m.h5", "--voxel", "0.1"});
  EXPECT_EQ(vox.status, 64);
  EXPECT_NE(vox.err.find("is a mesh: --voxel, --dedupe, --sor and --drop-nonfinite need --as-cloud"), std::string::npos);
  EXPECT_EQ(run_tool("tec-laplace", {d / "few.xyz", "-o", d / "o.h5", "--compat", "robust"}).status, 64);
  const RunResult m = run_tool("tec-laplace", {mesh, "-o", d / "m.h5", "--json"});
  ASSERT_EQ(m.status, 0) << m.err;
  EXPECT_EQ(json::parse(m.out)["method"], "tufted_mesh");
  EXPECT_EQ(json::parse(m.out)["boundary_points"], 4);  // the pyramid has no base: its rim is boundary
  EXPECT_EQ(d.files(), (std::vector<std::string>{"few.xyz", "m.h5", "o.h5"}));
  EXPECT_EQ(run_tool("tec-laplace", {d / "few.xyz", "-o", d / "wrong.ply", "-k", "4"}).status, 64);
  EXPECT_EQ(run_tool("tec-laplace", {d / "few.xyz", "-o", "-", "--ply", "-", "-k", "4"}).status, 64);
  const RunResult neg = run_tool("tec-laplace", {d / "few.xyz", "-o", d / "n.h5", "--voxel", "-1"});
  EXPECT_EQ(neg.status, 64);
  EXPECT_LT(neg.err.size(), 200u) << neg.err;
}

TEST(CliEigs, PipelineKeepsEverythingAndIsDeterministic) {
  TempDir d;
  ASSERT_EQ(run_tool("tec-synth", {"-o", d / "s.ply", "-n", "2500", "--shape", "sphere", "--radius", "1", "--target", "disk"}).status, 0);
  const RunResult lap = run_tool("tec-laplace", {d / "s.ply", "-o", "-"});
  ASSERT_EQ(lap.status, 0) << lap.err;
  std::filesystem::create_directories(d / "x");
  std::filesystem::create_directories(d / "y");
  const RunResult a = run_tool("tec-eigs", {"-", "-o", "e.h5", "-k", "12"}, lap.out, d / "x");
  ASSERT_EQ(a.status, 0) << a.err;
  const RunResult b = run_tool("tec-eigs", {"-", "-o", "e.h5", "-k", "12"}, lap.out, d / "y");
  ASSERT_EQ(b.status, 0) << b.err;
  std::filesystem::rename(d / "x/e.h5", d / "a.h5");
  std::filesystem::rename(d / "y/e.h5", d / "b.h5");
  tec::io::write_file_atomic(d / "lap.h5", lap.out);
  const RunResult c = run_tool("tec-eigs", {d / "lap.h5", "-o", d / "c.h5", "-k", "12", "--json"});
  ASSERT_EQ(c.status, 0) << c.err;
  // Same input and arguments: the same bytes; by pipe or by name, the same content.
  EXPECT_TRUE(slurp(d / "a.h5") == slurp(d / "b.h5"));
  EXPECT_EQ(run_tool("tec-diff", {d / "c.h5", d / "a.h5", "--rtol", "0", "--atol", "0"}).status, 0);
  const tec::h5::File f = tec::h5::File::open(d / "a.h5");
  for (const char* path : {"/points", "/colors", "/fields/target", "/laplacian/C", "/laplacian/M", "/eigs/values", "/eigs/vectors"})
    EXPECT_TRUE(f.has(path)) << path;
  const Eigen::VectorXd ev = f.read_vector("/eigs/values");
  ASSERT_EQ(ev.size(), 12);
  EXPECT_NEAR(ev[1], 2.0, 0.15);  // unit sphere: l(l+1)
  EXPECT_EQ(f.info("/eigs/vectors").shape, (std::vector<std::uint64_t>{2500, 12}));
  EXPECT_EQ(tec::io::read_history(f).size(), 3u);  // synth, laplace, eigs
  const json j = json::parse(c.out);
  EXPECT_EQ(j["zero_eigenvalues"], 1);
  EXPECT_EQ(j["k"], 12);
  // float32 vectors, and the one-step form through tec-laplace --eigs.
  ASSERT_EQ(run_tool("tec-eigs", {d / "lap.h5", "-o", d / "f.h5", "-k", "12", "--float32"}).status, 0);
  EXPECT_EQ(tec::h5::File::open(d / "f.h5").info("/eigs/vectors").dtype, "f4");
  ASSERT_EQ(run_tool("tec-laplace", {d / "s.ply", "-o", d / "one.h5", "--eigs", "12"}).status, 0);
  EXPECT_EQ(run_tool("tec-diff", {d / "one.h5", d / "a.h5", "--ignore", "method", "--ignore", "sigma", "--ignore", "normalization",
                                  "--ignore", "zero_eigenvalues", "--tolerance", "/eigs=1e-9,1e-12"}).status, 0);
}

TEST(CliEigs, ClearErrors) {
  TempDir d;
  ASSERT_EQ(run_tool("tec-synth", {"-o", d / "s.h5", "-n", "100"}).status, 0);
  const RunResult no_lap = run_tool("tec-eigs", {d / "s.h5", "-o", d / "e.h5"});
  EXPECT_EQ(no_lap.status, 65);
  EXPECT_EQ(no_lap.err, "tec-eigs: error: " + (d / "s.h5") + ": no sparse matrix group '/laplacian/C' (make it with tec-laplace)\n");
  ASSERT_EQ(run_tool("tec-laplace", {d / "s.h5", "-o", d / "l.h5", "-k", "8"}).status, 0);
  const RunResult many = run_tool("tec-eigs", {d / "l.h5", "-o", d / "e.h5", "-k", "150"});
  EXPECT_EQ(many.status, 64);
  EXPECT_EQ(many.err, "tec-eigs: error: " + (d / "l.h5") + ": 150 eigenpairs requested, but 100 points allow at most 100\n");
  EXPECT_EQ(d.files(), (std::vector<std::string>{"l.h5", "s.h5"}));
  EXPECT_EQ(run_tool("tec-eigs", {d / "l.h5", "-o", d / "e.ply"}).status, 64);
  EXPECT_EQ(run_tool("tec-eigs", {d / "l.h5", "-o", d / "e.h5", "-k", "0"}).status, 64);
  // A read-only input gives an ordinary, writable output: contents are copied, not modes.
  std::filesystem::permissions(d / "l.h5", std::filesystem::perms::owner_read);
  ASSERT_EQ(run_tool("tec-eigs", {d / "l.h5", "-o", d / "e.h5", "-k", "5"}).status, 0);
  const auto perms = std::filesystem::status(d / "e.h5").permissions();
  EXPECT_NE(perms & std::filesystem::perms::owner_write, std::filesystem::perms::none);
}

TEST(Cli, AnInputFilesCommentsStayWithItsConversionNotWithDerivedOutputs) {
  TempDir d;
  ASSERT_EQ(run_tool("tec-synth", {"-o", d / "s.ply", "-n", "400", "--ascii"}).status, 0);
  std::string ply = tec::io::read_all(d / "s.ply");
  ply.insert(ply.find("element vertex"), "comment Created by Open3D\n");
  std::ofstream(d / "open3d.ply", std::ios::binary) << ply;
  // tec 0.1 carried the capture's comment into every output: the operator's file, its PLY, the next tool's.
  ASSERT_EQ(run_tool("tec-laplace", {d / "open3d.ply", "-o", d / "l.h5", "--ply", d / "l.ply"}).status, 0);
  EXPECT_FALSE(tec::h5::File::open(d / "l.h5").has_attr("/", "comments"));
  EXPECT_EQ(tec::io::read_all(d / "l.ply").find("Open3D"), std::string::npos);
  ASSERT_EQ(run_tool("tec-convert", {d / "open3d.ply", "-o", d / "c.h5"}).status, 0);  // the same file: kept
  EXPECT_NE(tec::h5::File::open(d / "c.h5").attr_string("/", "comments").value_or("").find("Created by Open3D"), std::string::npos);
  ASSERT_EQ(run_tool("tec-laplace", {d / "c.h5", "-o", d / "e.h5"}).status, 0);  // derived from it: dropped
  EXPECT_FALSE(tec::h5::File::open(d / "e.h5").has_attr("/", "comments"));
}

TEST(Cli, InfoNamesItsTwoSpacingsApartAndHIsTheLaplaciansH) {
  TempDir d;
  ASSERT_EQ(run_tool("tec-synth", {"-o", d / "s.ply", "-n", "1500", "--shape", "hemisphere"}).status, 0);
  ASSERT_EQ(run_tool("tec-laplace", {d / "s.ply", "-o", d / "l.h5"}).status, 0);
  const json j = info_json(d / "s.ply");
  const double h = tec::h5::File::open(d / "l.h5").attr("/laplacian", "h").get<double>();
  EXPECT_DOUBLE_EQ(j["h"].get<double>(), h);  // what every default scales with
  EXPECT_LT(j["mean_spacing"].get<double>(), 0.9 * h);  // the nearest point's distance: another, smaller length
  const RunResult text = run_tool("tec-info", {d / "s.ply"});
  EXPECT_NE(text.out.find("  nearest      "), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("  h            "), std::string::npos) << text.out;
  EXPECT_EQ(text.out.find("spacing      "), std::string::npos) << text.out;  // not one word for both
}

TEST(Cli, AVoxelInMillimetresGetsAnErrorThatSaysMetres) {
  TempDir d;
  ASSERT_EQ(run_tool("tec-synth", {"-o", d / "s.ply", "-n", "1500", "--shape", "hemisphere"}).status, 0);  // 15 cm across
  // Larger than the whole cloud: stopped before the work (exit 64).
  const RunResult mm = run_tool("tec-laplace", {d / "s.ply", "-o", d / "l.h5", "--voxel", "3"});
  EXPECT_EQ(mm.status, 64);
  EXPECT_EQ(mm.err, "tec-laplace: error: " + (d / "s.ply") +
                        ": --voxel 3 m is more than the whole cloud (0.15 m across); lengths are in metres: 3 mm is --voxel 0.003\n");
  // Larger than a tenth, leaving too few points: the error says why.
  const RunResult few = run_tool("tec-laplace", {d / "s.ply", "-o", d / "l.h5", "--voxel", "0.1"});
  EXPECT_EQ(few.status, 65);
  EXPECT_NE(few.err.find("too few for -k 30 (need 31): --voxel 0.1 m (100 mm) is more than a tenth of the cloud"), std::string::npos)
      << few.err;
  EXPECT_EQ(d.files(), (std::vector<std::string>{"s.ply"}));
  // Coarse but workable: it runs, and says what the voxel is next to the cloud.
  const RunResult coarse = run_tool("tec-laplace", {d / "s.ply", "-o", d / "l.h5", "--voxel", "0.03", "-k", "10", "--json"});
  ASSERT_EQ(coarse.status, 0) << coarse.err;
  EXPECT_NE(coarse.err.find("warning: " + (d / "s.ply") + ": --voxel 0.03 m (30 mm) is more than a tenth of the cloud"), std::string::npos);
  EXPECT_EQ(json::parse(coarse.out)["warnings"].size(), 1u);
  EXPECT_EQ(run_tool("tec-laplace", {d / "s.ply", "-o", d / "m.h5", "--voxel", "0.003"}).err, "");
  // The other way: a voxel below the spacing merges nothing, and says so.
  const RunResult fine = run_tool("tec-laplace", {d / "s.ply", "-o", d / "n.h5", "--voxel", "0.00001"});
  ASSERT_EQ(fine.status, 0) << fine.err;
  EXPECT_EQ(fine.err, "tec-laplace: warning: " + (d / "s.ply") + ": --voxel 1e-05 m (0.01 mm) merged no two points: they lie farther apart than that\n");
}

// Issue 33: a cloud in millimetres is said to be one, and --scale reads it in metres; a length in
// metres on it (a radius 1/240 of the spacing) stops with the reading in millimetres.
TEST(Cli, ACloudInMillimetresIsCaughtBothWays) {
  TempDir d;
  ASSERT_EQ(run_tool("tec-synth", {"-o", d / "s.ply", "-n", "1500", "--shape", "hemisphere"}).status, 0);
  const RunResult mm = run_tool("tec-laplace", {d / "s.ply", "-o", d / "mm.h5", "--scale", "1000", "--eigs", "20"});
  ASSERT_EQ(mm.status, 0) << mm.err;
  EXPECT_NE(mm.err.find("warning: " + (d / "s.ply") + ": the cloud is 150 m across with points 2.36 m apart: if its coordinates are "
                        "millimetres, give --scale 0.001"), std::string::npos) << mm.err;
  ASSERT_EQ(run_tool("tec-target", {d / "mm.h5", "--gaussian", "0,0,0,30", "-o", d / "t.h5", "-q"}).status, 0);
  const RunResult metres = run_tool("tec-cover", {d / "t.h5", "--start", "0,0,50", "--radius", "0.01", "-o", d / "c.h5"});
  EXPECT_EQ(metres.status, 64);
  EXPECT_NE(metres.err.find("error: " + (d / "t.h5") + ": --radius 0.01 m (10 mm) is 1/236 of the point spacing (2.36 m): the "
                            "footprint holds no point but the nearest; is the cloud in millimetres (150 units across)? then it is "
                            "--radius 10"), std::string::npos) << metres.err;
  EXPECT_EQ(d.files(), (std::vector<std::string>{"mm.h5", "s.ply", "t.h5"}));
  // Read back in metres, the same cloud is what tec-synth made (a bowl 10 cm wide).
  ASSERT_EQ(run_tool("tec-laplace", {d / "mm.h5", "-o", d / "m.h5", "--scale", "0.001", "-q"}).status, 0);
  const RunResult back = run_tool("tec-info", {d / "m.h5", "--json"});
  EXPECT_NEAR(json::parse(back.out)["bbox"]["max"][0].get<double>(), 0.05, 1e-3) << back.out;
}

namespace {
const Eigen::VectorXd* field_of(const tec::Cloud& c, const std::string& name) {
  for (const auto& f : c.fields)
    if (f.name == name) return &f.values;
  return nullptr;
}
}  // namespace

TEST(Cli, ConvertCarriesEveryPerPointResultAndNamesWhatACloudCannotHold) {
  TempDir d;
  ASSERT_EQ(cylinder_run(d.path().string(), 8), d / "c.h5");  // 5000 points, 40 eigenpairs, 8 steps
  const tec::h5::File run = tec::h5::File::open(d / "c.h5");
  const Eigen::VectorXd p = run.read_vector("/target/p"), cov = run.read_vector("/cover/c");
  const tec::h5::RowMatrixXd phi = run.read_matrix("/eigs/vectors");
  // tec 0.1 wrote x y z and colours: the target, the coverage and the eigenvectors were gone.
  for (const char* out : {"c.ply", "c.csv", "c.pcd"}) {
    const RunResult r = run_tool("tec-convert", {d / "c.h5", "-o", d / out, "--double-fields", "--json"});
    ASSERT_EQ(r.status, 0) << r.err;
    const tec::Cloud back = tec::io::read_cloud(d / out);
    ASSERT_NE(field_of(back, "target_p"), nullptr) << out;
    ASSERT_NE(field_of(back, "cover_c"), nullptr) << out;
    ASSERT_NE(field_of(back, "eigs_vectors_39"), nullptr) << out;
    EXPECT_LT((*field_of(back, "target_p") - p).cwiseAbs().maxCoeff(), 1e-12 * p.cwiseAbs().maxCoeff()) << out;
    EXPECT_LT((*field_of(back, "cover_c") - cov).cwiseAbs().maxCoeff(), 1e-12 * cov.cwiseAbs().maxCoeff()) << out;
    EXPECT_LT((*field_of(back, "eigs_vectors_39") - phi.col(39)).cwiseAbs().maxCoeff(), 1e-12) << out;
    EXPECT_NE(r.err.find("not per point, so not in the"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("/cover/x (8x1x3)"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("/laplacian/C (sparse matrix)"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("/eigs/values (40)"), std::string::npos) << r.err;
    const json carried = json::parse(r.out)["carried_fields"];
    EXPECT_EQ(std::count_if(carried.begin(), carried.end(), [](const json& n) { return n.get<std::string>().rfind("eigs_vectors_", 0) == 0; }), 40);
  }
  // --drop leaves a dataset out without a word; what is left is said.
  const RunResult lean = run_tool("tec-convert", {d / "c.h5", "-o", d / "lean.ply", "--drop", "/eigs", "--drop", "/cover", "--drop",
                                                  "/laplacian/C"});
  ASSERT_EQ(lean.status, 0) << lean.err;
  EXPECT_EQ(lean.err, "");
  const tec::Cloud l = tec::io::read_cloud(d / "lean.ply");
  EXPECT_EQ(field_of(l, "eigs_vectors_0"), nullptr);
  EXPECT_NE(field_of(l, "target_p"), nullptr);
  EXPECT_EQ(run_tool("tec-convert", {d / "c.h5", "-o", d / "x.ply", "--drop", "eigs"}).status, 64);  // not a path
  // HDF5 to HDF5 keeps every group as it was.
  ASSERT_EQ(run_tool("tec-convert", {d / "c.h5", "-o", d / "copy.h5", "--drop", "/eigs/vectors"}).status, 0);
  const tec::h5::File copy = tec::h5::File::open(d / "copy.h5");
  EXPECT_TRUE(copy.has("/cover/x"));
  EXPECT_TRUE(copy.has("/laplacian/C"));
  EXPECT_TRUE(copy.has("/eigs/values"));
  EXPECT_FALSE(copy.has("/eigs/vectors"));
}

TEST(Cli, ProgressForLogsIsLabelledLinesWithTimesAndEtas) {
  TempDir d;
#ifdef TEC_SANITIZED
  const char* points = "5000";  // as many progress lines in a quarter of the work
#else
  const char* points = "20000";
#endif
  ASSERT_EQ(run_tool("tec-synth", {"-o", d / "s.ply", "-n", points, "--shape", "hemisphere"}).status, 0);
  const std::regex line(R"(tec-laplace: [a-z]+(/[a-z]+( [a-z]+)*)*(( +[0-9]+%( \([0-9]+/[0-9]+\))?)?, [0-9]+:[0-9][0-9](, ETA [0-9]+:[0-9][0-9])?| (done|stopped) in [0-9]+:[0-9][0-9]))");
  auto check = [&](const RunResult& r, const char* how) {
    ASSERT_EQ(r.status, 0) << how << r.err;
    EXPECT_EQ(r.err.find('\r'), std::string::npos) << how;  // nothing redrawn in a log
    std::istringstream in(r.err);
    int lines = 0;
    for (std::string l; std::getline(in, l); ++lines) EXPECT_TRUE(std::regex_match(l, line)) << how << ": '" << l << "'";
    EXPECT_GT(lines, 0) << how;
    EXPECT_NE(r.err.find("tec-laplace: eigs/lanczos"), std::string::npos) << how << r.err;
    EXPECT_NE(r.err.find(" done in "), std::string::npos) << how << r.err;
  };
  // tec 0.1 printed nothing unless stderr was a terminal: a Slurm log stayed empty for minutes.
  check(run_tool("tec-laplace", {d / "s.ply", "-o", d / "a.h5", "--eigs", "60", "--progress=0.1"}), "--progress=0.1");
  check(run_tool("tec-laplace", {d / "s.ply", "-o", d / "b.h5", "--eigs", "60"}, "", "", {"TEC_PROGRESS=0.1"}), "TEC_PROGRESS");
  EXPECT_EQ(run_tool("tec-laplace", {d / "s.ply", "-o", d / "c.h5", "--eigs", "60", "--progress=0.1", "-q"}).err, "");
  EXPECT_EQ(run_tool("tec-laplace", {d / "s.ply", "-o", d / "c.h5"}).err, "");  // asked for by neither
  const RunResult bad = run_tool("tec-laplace", {d / "s.ply", "-o", d / "c.h5"}, "", "", {"TEC_PROGRESS=often"});
  EXPECT_EQ(bad.status, 64);
  EXPECT_EQ(bad.err, "tec-laplace: error: TEC_PROGRESS: want seconds between progress lines (0: none), not 'often'\n");
  // The run's bytes do not depend on being watched.
  std::filesystem::rename(d / "b.h5", d / "watched.h5");
  ASSERT_EQ(run_tool("tec-laplace", {d / "s.ply", "-o", d / "b.h5", "--eigs", "60"}).status, 0);
  EXPECT_TRUE(tec::io::read_all(d / "b.h5") == tec::io::read_all(d / "watched.h5"));
  EXPECT_EQ(run_tool("tec-laplace", {d / "s.ply", "-o", d / "c.h5", "--progress=soon"}).status, 64);
}

TEST(Cli, ProgressOnATerminalNamesEachStage) {
  TempDir d;
  ASSERT_EQ(run_tool("tec-synth", {"-o", d / "s.ply", "-n", "5000", "--shape", "hemisphere"}).status, 0);
  const RunResult tty = run_tool_on_terminal("tec-laplace", {d / "s.ply", "-o", d / "a.h5", "--eigs", "30"});
  ASSERT_EQ(tty.status, 0) << tty.err;
  for (const char* stage : {"tec-laplace: read", "tec-laplace: laplacian/knn", "tec-laplace: laplacian/fans", "tec-laplace: eigs/lanczos",
                            "tec-laplace: write"})
    EXPECT_NE(tty.err.find(stage), std::string::npos) << stage << " in " << tty.err;
}

// TEC_PLUGIN_DIR names the folder the PCD module is loaded from, before the ones beside the
// tools; a folder without it falls through to them; a module that is not tec's is named.
TEST(Cli, PluginDirChoosesThePcdModule) {
  TempDir d;
  ASSERT_EQ(run_tool("tec-synth", {"-o", d / "s.ply", "-n", "300"}).status, 0);
  const std::string module = std::string(TEC_BIN_DIR) + "/../lib/tec/tec-pcd.so";
  if (!std::filesystem::exists(module)) GTEST_SKIP() << "no PCD module in this build";
  std::filesystem::create_directories(d / "mine");
  std::filesystem::copy_file(module, d / "mine/tec-pcd.so");
  const RunResult r = run_tool("tec-convert", {d / "s.ply", "-o", d / "s.pcd"}, "", "", {"TEC_PLUGIN_DIR=" + d / "mine", "LD_DEBUG=files"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("file=" + d / "mine/tec-pcd.so"), std::string::npos) << "not loaded from TEC_PLUGIN_DIR";
  std::filesystem::create_directories(d / "empty");
  EXPECT_EQ(run_tool("tec-convert", {d / "s.ply", "-o", d / "t.pcd"}, "", "", {"TEC_PLUGIN_DIR=" + d / "empty"}).status, 0);
  std::filesystem::create_directories(d / "bogus");
  std::filesystem::copy_file("/lib/x86_64-linux-gnu/libz.so.1", d / "bogus/tec-pcd.so");
  const RunResult b = run_tool("tec-convert", {d / "s.ply", "-o", d / "u.pcd"}, "", "", {"TEC_PLUGIN_DIR=" + d / "bogus", "LD_DEBUG=files"});
  EXPECT_EQ(b.status, 0) << b.err;  // not tec's: the next folder's module is used
  EXPECT_NE(b.err.find("file=" + d / "bogus/tec-pcd.so"), std::string::npos) << "TEC_PLUGIN_DIR was not tried first";
}

// Issue 37: what a tool loads at start is what every run pays (the shared libhdf5's libcurl
// and its 30 libraries, assimp's): a tool reading a cloud loads neither libcurl nor assimp;
// a mesh brings in assimp through tec-mesh.so, from TEC_PLUGIN_DIR first.
TEST(Cli, ToolsStartWithoutLibcurlAndLoadAssimpOnlyForAMesh) {
  TempDir d;
  ASSERT_EQ(run_tool("tec-synth", {"-o", d / "s.ply", "-n", "300", "-q"}).status, 0);
  const RunResult cloud = run_tool("tec-info", {d / "s.ply"}, "", "", {"LD_DEBUG=files"});
  ASSERT_EQ(cloud.status, 0) << cloud.err;
  EXPECT_NE(cloud.err.find("file=libc.so.6"), std::string::npos) << "LD_DEBUG=files shows no loading here";
  EXPECT_EQ(cloud.err.find("libassimp"), std::string::npos) << "assimp loaded for a PLY cloud";
  EXPECT_EQ(cloud.err.find("tec-mesh.so"), std::string::npos);
#ifdef TEC_STATIC_HDF5
  EXPECT_EQ(cloud.err.find("libcurl"), std::string::npos) << "libcurl loaded (libhdf5 linked shared?)";
#endif
  const std::string module = std::string(TEC_BIN_DIR) + "/../lib/tec/tec-mesh.so";
  ASSERT_TRUE(std::filesystem::exists(module)) << module;
  std::filesystem::create_directories(d / "mine");
  std::filesystem::copy_file(module, d / "mine/tec-mesh.so");
  const RunResult mesh = run_tool("tec-info", {std::string(TEC_TESTDATA) + "/meshes/pyramid.obj", "--json"}, "", "",
                                  {"TEC_PLUGIN_DIR=" + d / "mine", "LD_DEBUG=files"});
  ASSERT_EQ(mesh.status, 0) << mesh.err;
  EXPECT_NE(mesh.err.find("file=" + d / "mine/tec-mesh.so"), std::string::npos) << "not loaded from TEC_PLUGIN_DIR";
  EXPECT_NE(mesh.err.find("libassimp"), std::string::npos);
  // A folder whose tec-mesh.so is not tec's falls through to the one beside the tools.
  std::filesystem::create_directories(d / "bogus");
  std::filesystem::copy_file("/lib/x86_64-linux-gnu/libz.so.1", d / "bogus/tec-mesh.so");
  const RunResult bogus = run_tool("tec-info", {std::string(TEC_TESTDATA) + "/meshes/pyramid.off"}, "", "", {"TEC_PLUGIN_DIR=" + d / "bogus"});
  EXPECT_EQ(bogus.status, 0) << bogus.err;
}

// Issue 34: the heat method's distance, written as a field; a piece without a source is out of
// reach; the same bytes twice; no source is a usage error naming the file.
TEST(Cli, GeodesicDistanceFromSourcesAndOutOfReachOnAnotherPiece) {
  TempDir d;
  ASSERT_EQ(run_tool("tec-synth", {"-o", d / "s.ply", "-s", "square", "--size", "0.2", "-n", "3000", "--cut", "0.05"}).status, 0);
  const RunResult r = run_tool("tec-geodesic", {d / "s.ply", "--from=-0.06,0,0", "-o", d / "g.ply", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const json s = json::parse(r.out);
  const tec::Cloud g = tec::io::read_cloud(d / "g.ply");
  const tec::Field* f = g.field("geodesic_distance");
  ASSERT_NE(f, nullptr);
  long out = 0, near = 0;
  double error = 0;
  Eigen::Index source = 0;  // the point nearest --from: distances are from it
  (g.points.rowwise() - Eigen::RowVector3d(-0.06, 0, 0)).rowwise().squaredNorm().minCoeff(&source);
  EXPECT_EQ(f->values[source], 0.0);
  for (Eigen::Index i = 0; i < g.size(); ++i) {
    if (g.points(i, 0) > 0) {
      EXPECT_TRUE(std::isinf(f->values[i])) << i;
      ++out;
      continue;
    }
    // On a plane the distance is the straight line's (from the source point), to a few per cent.
    const double e = (g.points.row(i) - g.points.row(source)).norm();
    if (e > 0.01) error += std::abs(f->values[i] - e) / e, ++near;
  }
  EXPECT_LT(error / double(near), 0.05);  // 2.6 % here, 3.4 % in the clang sanitizer build (3,000 points, two rims)
  EXPECT_EQ(s["out_of_reach"].get<long>(), out);
  EXPECT_NE(r.done.find(std::to_string(out) + " out of reach (another piece)"), std::string::npos) << r.done;
  const std::string first = slurp(d / "g.ply");
  ASSERT_EQ(run_tool("tec-geodesic", {d / "s.ply", "--from=-0.06,0,0", "-o", d / "g.ply", "--json"}).status, 0);
  EXPECT_TRUE(slurp(d / "g.ply") == first);  // the same bytes
  const RunResult none = run_tool("tec-geodesic", {d / "s.ply", "-o", d / "x.ply"});
  EXPECT_EQ(none.status, 64);
  EXPECT_NE(none.err.find(d / "s.ply" + ": no source"), std::string::npos) << none.err;
  EXPECT_FALSE(std::filesystem::exists(d / "x.ply"));
  // Points on a line span no surface: a data error naming the file, not an internal one.
  std::string line;
  for (int i = 0; i < 60; ++i) line += std::to_string(0.01 * i) + " 0 0\n";
  tec::io::write_file_atomic(d / "line.xyz", line);
  const RunResult flat = run_tool("tec-geodesic", {d / "line.xyz", "--from-index", "0", "-o", d / "x.ply"});
  EXPECT_EQ(flat.status, 65);
  EXPECT_NE(flat.err.find(d / "line.xyz" + ": no triangles: the points span no surface"), std::string::npos) << flat.err;
  EXPECT_FALSE(std::filesystem::exists(d / "x.ply"));
}
