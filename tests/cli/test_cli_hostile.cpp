// The audit of issue 21 as tests: hostile files, endless streams, full disks, absurd counts and
// numbers that are not a Laplacian's. Each case fails on the behaviour the audit found (a
// crash, a hang, exit 0 on garbage, a lost output) and checks the promise instead: one line
// naming the file and the problem, the documented exit code, nothing left behind.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "../unit/test_util.hpp"
#include "run.hpp"
#include "tec/io/atomic.hpp"
#include "tec/io/bytes.hpp"
#include "tec/io/h5.hpp"

using nlohmann::json;

namespace {

const std::string kHostile = std::string(TEC_TESTDATA) + "/hostile/";

std::string slurp(const std::string& p) { return tec::io::read_all(p); }

// Runs a tool under a wall-clock bound: a hang becomes status 124 instead of a stuck suite.
RunResult run_bounded(const std::string& tool, const std::vector<std::string>& args, int seconds = 60) {
  std::vector<std::string> a{std::to_string(seconds), tool_path(tool)};
  a.insert(a.end(), args.begin(), args.end());
  return run_tool("/usr/bin/timeout", a);
}

RunResult shell(const std::string& cmd) { return run_tool("/bin/sh", {"-c", cmd}); }

// One line, "<tool>: error: <file>: …", containing `what`.
void expect_one_line(const RunResult& r, const std::string& tool, const std::string& file, const std::string& what) {
  EXPECT_EQ(r.err.rfind(tool + ": error: " + file, 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
}

#ifdef TEC_SANITIZED
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif

// A tool killed inside a library: a signal in a release build, ASan's report and exit 1 under
// the sanitizers.
bool died_in_library(int status) { return kSanitized ? status != 0 && status != 65 : status > 128; }

bool has_temporary(const TempDir& d) {
  for (const auto& f : d.files())
    if (f.find(".tmp") != std::string::npos || f.rfind(".tec-", 0) == 0) return true;
  return false;
}

// A small cloud with a Laplacian, eigenpairs and a target, the inputs most tools take.
std::string prepared(const TempDir& d) {
  const std::string s = d / "s.ply", l = d / "l.h5", t = d / "t.h5";
  EXPECT_EQ(run_tool("tec-synth", {"-o", s, "-n", "600", "--shape", "hemisphere", "--target", "x", "-q"}).status, 0);
  EXPECT_EQ(run_tool("tec-laplace", {s, "-o", l, "--eigs", "20", "-q"}).status, 0);
  EXPECT_EQ(run_tool("tec-target", {l, "-o", t, "--red-full", "-q"}).status, 0);
  return t;
}

}  // namespace

TEST(CliHostile, ShippedHostileHdf5FilesAreRefusedInBoundedTime) {
  TempDir d;
  struct Case {
    std::string file, what;
  };
  const std::vector<Case> cases = {
      // tec-info meets a damaged object header or checksum first, the others the global heap
      // (checked below): libhdf5 aborted in H5HG_read on the first and looped in it on the second.
      {"hdf5-heap-overlap.h5", ""},
      {"hdf5-hang.h5", ""},
      {"hdf5-declared-1e8-points.h5", "declares 300000000 values"},
  };
  for (const Case& c : cases) {
    for (const std::string tool : {"tec-info", "tec-convert", "tec-laplace", "tec-diff"}) {
      const std::string out = d / "out.h5";
      tec::io::write_file_atomic(out, "old");
      std::vector<std::string> args{kHostile + c.file};
      if (tool == "tec-convert" || tool == "tec-laplace") args.insert(args.end(), {"-o", out});
      if (tool == "tec-diff") args.push_back(kHostile + c.file);
      const RunResult r = run_bounded(tool, args, 60);
      EXPECT_EQ(r.status, 65) << tool << " " << c.file << ": " << r.err;
      expect_one_line(r, tool, kHostile + c.file, c.what);
      EXPECT_EQ(slurp(out), "old") << tool << " " << c.file;
      EXPECT_FALSE(has_temporary(d)) << tool << " " << c.file;
    }
  }
  for (const std::string f : {"hdf5-heap-overlap.h5", "hdf5-hang.h5"}) {
    const RunResult r = run_bounded("tec-convert", {kHostile + f, "-o", d / "x.ply"}, 60);
    EXPECT_EQ(r.status, 65) << r.err;
    expect_one_line(r, "tec-convert", kHostile + f, "damaged HDF5 file: the global heap (variable-length strings) at byte");
  }
}

// The fuzzer's files that crash, hang or exhaust libhdf5 1.10 itself (fuzz/RESULTS.md,
// h5-1 … h5-10, log-1): the probe reads them in a child first, so a tool exits 0 or 65 with one
// line, never by a signal, whichever of its inputs the file is and however it arrives.
TEST(CliHostile, LibHdf5FaultsAreContainedByTheProbe) {
  TempDir d;
  const std::string dir = kHostile + "libhdf5/";
  std::vector<std::string> files;
  for (int i = 1; i <= 10; ++i)
    // h5-7 and h5-8 declare allocations of gigabytes: contained by the child's memory allowance,
    // which a sanitizer build has not.
    if (!kSanitized || (i != 7 && i != 8)) files.push_back("h5-" + std::to_string(i) + ".h5");
  files.push_back("log-1.h5");
  for (const std::string& f : files) {
    for (const std::string tool : {"tec-info", "tec-convert", "tec-laplace", "tec-eigs", "tec-cover"}) {
      const std::string out = d / "out.h5";
      tec::io::write_file_atomic(out, "old");
      std::vector<std::string> args{dir + f};
      if (tool != "tec-info") args.insert(args.end(), {"-o", out});
      const RunResult r = run_bounded(tool, args, 90);
      EXPECT_TRUE(r.status == 0 || r.status == 65 || r.status == 64) << tool << " " << f << ": status " << r.status << " " << r.err;
      if (r.status == 65) expect_one_line(r, tool, dir + f, "");
      if (r.status != 0) {
        EXPECT_EQ(slurp(out), "old") << tool << " " << f;
      }
      EXPECT_FALSE(has_temporary(d)) << tool << " " << f;
    }
  }
  struct Case {
    std::string file, what;
  };
  std::vector<Case> cases = {
      {"h5-10.h5", "damaged HDF5 file: the HDF5 library crashed reading its metadata (Segmentation fault)"},
  };
  if (!kSanitized) cases.push_back({"h5-8.h5", "damaged HDF5 file: the HDF5 library needed more than 4096 MiB to read its metadata"});
  for (const Case& c : cases) {
    const RunResult r = run_bounded("tec-info", {dir + c.file}, 60);
    EXPECT_EQ(r.status, 65) << r.err;
    expect_one_line(r, "tec-info", dir + c.file, c.what);
    // The same bytes from a pipe go through the in-memory image, probed the same way.
    const RunResult piped = shell("timeout 60 " + tool_path("tec-info") + " - < " + dir + c.file);
    EXPECT_EQ(piped.status, 65) << piped.err;
    expect_one_line(piped, "tec-info", "<stdin>", c.what);
  }
  // Without the probe (TEC_CONTAIN=0) libhdf5 itself dies on h5-10: the case is real, and the probe is what
  // contains it.
  const RunResult bare = shell("TEC_CONTAIN=0 timeout 60 " + tool_path("tec-info") + " " + dir + "h5-10.h5 2>/dev/null");
  EXPECT_TRUE(died_in_library(bare.status)) << bare.status;
}

// PCL 1.13's PCD reader on fuzzed bodies behind a header tec's check accepts: use-after-free
// and SEGV in PCDReader::read (fuzz/RESULTS.md). Contained in a child: 65 and one line.
TEST(CliHostile, PclFaultsAreContainedInAChild) {
  TempDir d;
  for (int i = 1; i <= 3; ++i) {
    const std::string f = kHostile + "pcd-pcl-crash-" + std::to_string(i) + ".pcd";
    for (const std::string tool : {"tec-convert", "tec-laplace"}) {
      const std::string out = d / (tool == "tec-laplace" ? "out.h5" : "out.ply");
      tec::io::write_file_atomic(out, "old");
      const RunResult r = run_bounded(tool, {f, "-o", out}, 60);
      EXPECT_EQ(r.status, 65) << tool << " " << f << ": " << r.err;
      // (Under ASan the heap differs: PCL reports a use-after-free, or throws, where it crashed.)
      expect_one_line(r, tool, f, kSanitized ? "PCD file" : "damaged PCD file: PCL crashed reading it (");
      EXPECT_EQ(slurp(out), "old");
      EXPECT_FALSE(has_temporary(d)) << tool << " " << f;
    }
    // From a pipe: PCL reads a private copy, which goes too.
    const RunResult piped = shell("TMPDIR=" + d.path().string() + " timeout 60 " + tool_path("tec-convert") +
                                  " - --from pcd -o " + d / "p.ply" + " < " + f);
    EXPECT_EQ(piped.status, 65) << piped.err;
    EXPECT_NE(piped.err.find(kSanitized ? "PCD file" : "damaged PCD file: PCL crashed reading it"), std::string::npos)
        << piped.err;
    EXPECT_FALSE(has_temporary(d));
  }
  // Without the child, PCL takes the tool down: the case is real (in a release build; under
  // ASan's heap PCL may throw instead).
  if (kSanitized) return;
  const RunResult bare = shell("TEC_CONTAIN=0 timeout 60 " + tool_path("tec-convert") + " " + kHostile +
                               "pcd-pcl-crash-1.pcd -o " + d / "b.ply" + " 2>/dev/null");
  EXPECT_TRUE(died_in_library(bare.status)) << bare.status;
}

TEST(CliHostile, CscIndptrPastTheNonZerosIsRefused) {
  TempDir d;
  const RunResult r = run_bounded("tec-eigs", {kHostile + "csc-indptr-interior-past-nnz.h5", "-o", d / "e.h5", "-k", "5"});
  EXPECT_EQ(r.status, 65) << r.err;
  expect_one_line(r, "tec-eigs", kHostile + "csc-indptr-interior-past-nnz.h5", "indptr[10] = 11374 is past the 10374 non-zeros");
  EXPECT_TRUE(d.files().empty());
}

TEST(CliHostile, OperatorsThatAreNotALaplacianAreRefused) {
  TempDir d;
  const std::string t = prepared(d);
  const auto edited = [&](const std::string& name, const std::function<void(tec::h5::File&)>& edit) {
    const std::string p = d / name;
    std::filesystem::copy_file(t, p, std::filesystem::copy_options::overwrite_existing);
    tec::h5::File f = tec::h5::File::open(p, true);
    edit(f);
    f.close();
    return p;
  };
  // Asymmetric C: tec-eigs used to return residuals of 10⁶ with exit 0.
  const std::string asym = edited("asym.h5", [](tec::h5::File& f) {
    Eigen::SparseMatrix<double> C = f.read_csc("/laplacian/C");
    C.coeffRef(0, 1) += 5.0;
    f.write_csc("/laplacian/C", C);
  });
  RunResult r = run_bounded("tec-eigs", {asym, "-o", d / "e.h5", "-k", "5"});
  EXPECT_EQ(r.status, 65) << r.err;
  expect_one_line(r, "tec-eigs", asym, "/laplacian/C is not symmetric: C(1,0) − C(0,1) = -5");
  // NaN in C: used to end in 70 "try a larger --ncv".
  const std::string nan = edited("nan.h5", [](tec::h5::File& f) {
    Eigen::SparseMatrix<double> C = f.read_csc("/laplacian/C");
    C.valuePtr()[3] = std::nan("");
    f.write_csc("/laplacian/C", C);
  });
  r = run_bounded("tec-eigs", {nan, "-o", d / "e.h5", "-k", "5"});
  EXPECT_EQ(r.status, 65) << r.err;
  expect_one_line(r, "tec-eigs", nan, "/laplacian/C holds NaN or Inf");
  // Float indices: 2.7 used to be read as 2.
  const std::string floats = edited("float.h5", [](tec::h5::File& f) {
    const auto idx = f.read_i64("/laplacian/C/indices");
    Eigen::VectorXd v(Eigen::Index(idx.size()));
    for (std::size_t i = 0; i < idx.size(); ++i) v[Eigen::Index(i)] = double(idx[i]) + 0.7;
    f.write_vector("/laplacian/C/indices", v);
  });
  r = run_bounded("tec-eigs", {floats, "-o", d / "e.h5", "-k", "5"});
  EXPECT_EQ(r.status, 65) << r.err;
  expect_one_line(r, "tec-eigs", floats, "'/laplacian/C/indices' holds floating-point values where integers are expected");
  // NaN or negative eigenvalues: tec-cover used to write all-NaN or ±2e28 heat with exit 0.
  for (const double bad : {std::nan(""), -1e6}) {
    const std::string e = edited("eig.h5", [&](tec::h5::File& f) {
      Eigen::VectorXd v = f.read_vector("/eigs/values");
      v[4] = bad;
      f.write_vector("/eigs/values", v);
    });
    const std::string out = d / "c.h5";
    r = run_bounded("tec-cover", {e, "--start", "0,0,-0.05", "--steps", "5", "-o", out, "-q"});
    EXPECT_EQ(r.status, 65) << r.err;
    expect_one_line(r, "tec-cover", e, std::isnan(bad) ? "/eigs/values holds NaN or Inf" : "/eigs/values[4] = -1e+06 is negative");
    EXPECT_FALSE(std::filesystem::exists(out));
  }
  EXPECT_FALSE(has_temporary(d));
}

TEST(CliHostile, EndlessStreamsEndInAnError) {
  TempDir d;
  const std::string t = prepared(d);
  RunResult r = run_bounded("tec-info", {"/dev/zero"}, 30);
  EXPECT_EQ(r.status, 65) << r.err;
  expect_one_line(r, "tec-info", "/dev/zero", "unknown format");
  r = run_bounded("tec-laplace", {"/dev/zero", "-o", d / "z.h5"}, 30);
  EXPECT_EQ(r.status, 65) << r.err;
  r = run_bounded("tec-convert", {"/dev/zero", "--from", "xyz", "-o", d / "z.ply"}, 30);
  EXPECT_EQ(r.status, 65) << r.err;
  expect_one_line(r, "tec-convert", "/dev/zero", "has a line longer than 1 MiB");
  r = run_bounded("tec-cover", {"--config", "/dev/zero", t, "-o", d / "c.h5"}, 30);
  EXPECT_EQ(r.status, 65) << r.err;
  expect_one_line(r, "tec-cover", "/dev/zero", "has a line longer than 64 KiB");
  EXPECT_FALSE(has_temporary(d));
}

TEST(CliHostile, FifosAndProcessSubstitutionAreReadOnce) {
  TempDir d;
  const std::string s = d / "s.ply";
  ASSERT_EQ(run_tool("tec-synth", {"-o", s, "-n", "400", "-q"}).status, 0);
  ASSERT_EQ(run_tool("tec-laplace", {s, "-o", d / "ref.h5", "-q"}).status, 0);
  // A named FIFO: the tool used to open it twice (sniff, then read) and block forever.
  const std::string fifo = d / "in.ply";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::thread writer([&] { tec::io::write_file_atomic(fifo, slurp(s)); });
  RunResult r = run_bounded("tec-laplace", {fifo, "-o", d / "fifo.h5", "-q"}, 60);
  writer.join();
  EXPECT_EQ(r.status, 0) << r.err;
  // <(cat x.ply) is /dev/fd/N: used to be "unknown format" (its head was read by the sniff).
  r = run_tool("/bin/bash", {"-c", tool_path("tec-laplace") + " <(cat " + s + ") -o " + (d / "sub.h5") + " -q"});
  EXPECT_EQ(r.status, 0) << r.err;
  for (const std::string out : {"fifo.h5", "sub.h5"}) {
    const RunResult diff = run_tool("tec-diff", {d / out, d / "ref.h5"});
    EXPECT_EQ(diff.status, 0) << out << ": " << diff.out << diff.err;
  }
}

TEST(CliHostile, FullDiskEndsIn74WithOneLineAndTheOldOutput) {
  TempDir d;
  const std::string t = prepared(d);
  const std::string s = d / "s.ply";
  struct Case {
    std::string tool;
    std::vector<std::string> args;
  };
  const std::string out = d / "out";
  const std::vector<Case> cases = {
      {"tec-synth", {"-n", "20000", "-o", out + ".ply"}},
      {"tec-laplace", {s, "-o", out + ".h5"}},
      {"tec-laplace", {s, "--eigs", "10", "-o", out + ".h5"}},
      {"tec-eigs", {t, "-k", "10", "-o", out + ".h5"}},
      {"tec-convert", {s, "-o", out + ".h5"}},
      {"tec-cover", {t, "--start", "0,0,-0.05", "--steps", "50", "-o", out + ".h5"}},
      {"tec-target", {d / "l.h5", "--red-full", "-o", out + ".h5"}},
  };
  // A file-size limit (SIGXFSZ ignored, so writes fail with EFBIG) stands in for a full disk:
  // no privileges needed, and the same failing write(2) the tools meet on a full disk.
  for (const Case& c : cases) {
    const std::string target = c.args.back();
    tec::io::write_file_atomic(target, "old");
    std::string cmd = "trap '' XFSZ; ulimit -f 40; exec " + tool_path(c.tool);
    for (const auto& a : c.args) cmd += " '" + a + "'";
    const RunResult r = shell(cmd + " -q");
    EXPECT_EQ(r.status, 74) << c.tool << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.tool << ": " << r.err;
    EXPECT_NE(r.err.find(target), std::string::npos) << c.tool << ": " << r.err;
    EXPECT_EQ(r.err.find(".tmp."), std::string::npos) << "names the temporary: " << r.err;
    EXPECT_EQ(r.err.find("time ="), std::string::npos) << "HDF5's driver text: " << r.err;
    EXPECT_EQ(slurp(target), "old") << c.tool;
    EXPECT_FALSE(has_temporary(d)) << c.tool;
    std::filesystem::remove(target);
  }
  // A real full file system when this process may mount one (root outside a container).
  const std::string mnt = d / "small";
  std::filesystem::create_directory(mnt);
  if (::geteuid() == 0 && shell("mount -t tmpfs -o size=64k tmpfs '" + mnt + "' 2>/dev/null").status == 0) {
    const RunResult r = run_bounded("tec-laplace", {s, "-o", mnt + "/l.h5", "-q"});
    shell("umount '" + mnt + "'");
    EXPECT_EQ(r.status, 74) << r.err;  // was: HDF5's multi-line error, then signal 11
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  }
}

TEST(CliHostile, SigkillMidWriteKeepsTheOldOutput) {
  TempDir d;
  const std::string out = d / "big.ply";
  tec::io::write_file_atomic(out, "old contents");
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string tool = tool_path("tec-synth");
    execl(tool.c_str(), tool.c_str(), "-o", out.c_str(), "-n", "8000000", "--ascii", "-q", static_cast<char*>(nullptr));
    _exit(127);
  }
  // Up to 2 minutes for the temporary to appear: a sanitizer build under a parallel ctest
  // takes ~30 s to generate the points before it writes.
  bool seen = false;
  for (int i = 0; i < 240000 && !seen; ++i) {
    seen = has_temporary(d);
    if (!seen) std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  kill(pid, SIGKILL);
  int st = 0;
  waitpid(pid, &st, 0);
  ASSERT_TRUE(seen);
  EXPECT_TRUE(WIFSIGNALED(st));
  // SIGKILL cannot be caught: the temporary stays (documented), the output is the old one.
  EXPECT_EQ(slurp(out), "old contents");
}

TEST(CliHostile, AbsurdCountsAreRefusedUpFront) {
  TempDir d;
  const std::string t = prepared(d);
  RunResult r = run_bounded("tec-cover", {t, "--start", "0,0,-0.05", "--steps", "2147483648", "-o", d / "c.h5"}, 30);
  EXPECT_EQ(r.status, 64) << r.err;
  EXPECT_NE(r.err.find("--steps 2147483648 is more than 10⁹"), std::string::npos) << r.err;
  // 10⁹ steps with a snapshot each: petabytes, more than any disk has free.
  r = run_bounded("tec-cover", {t, "--start", "0,0,-0.05", "--steps", "1000000000", "--snapshot-every", "1", "-o", d / "c.h5"}, 30);
  EXPECT_EQ(r.status, 73) << r.err;
  EXPECT_NE(r.err.find("the run would write about"), std::string::npos) << r.err;
  r = run_bounded("tec-laplace", {d / "s.ply", "--voxel", "1e-300", "-k", "3", "-o", d / "v.h5"}, 30);
  EXPECT_EQ(r.status, 64) << r.err;
  EXPECT_NE(r.err.find("--voxel 1e-300 is too small"), std::string::npos) << r.err;
  r = run_tool("tec-synth", {"--radius", "inf", "-o", d / "inf.ply"});
  EXPECT_EQ(r.status, 64) << r.err;
  EXPECT_NE(r.err.find("--radius must be positive and finite"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(d / "c.h5"));
  EXPECT_FALSE(has_temporary(d));
}

TEST(CliHostile, ConfigFilesAreCheckedLikeTheCommandLine) {
  TempDir d;
  tec::io::write_file_atomic(d / "typo.toml", "points = 50\nshpae = \"disk\"\n");
  RunResult r = run_tool("tec-synth", {"--config", d / "typo.toml", "-o", d / "o.ply"});
  EXPECT_EQ(r.status, 64) << r.err;
  expect_one_line(r, "tec-synth", d / "typo.toml", "unknown key 'shpae'");
  tec::io::write_file_atomic(d / "syntax.toml", "# a run\npoints = 50 60\n");
  r = run_tool("tec-synth", {"--config", d / "syntax.toml", "-o", d / "o.ply"});
  EXPECT_EQ(r.status, 65) << r.err;
  expect_one_line(r, "tec-synth", d / "syntax.toml", "line 2: points = 50 60: one value per key");
  tec::io::write_file_atomic(d / "noeq.toml", "points 50\n");
  r = run_tool("tec-synth", {"--config", d / "noeq.toml", "-o", d / "o.ply"});
  EXPECT_EQ(r.status, 65) << r.err;
  expect_one_line(r, "tec-synth", d / "noeq.toml", "line 1: expected key = value");
  r = run_tool("tec-synth", {"--config", d / "none.toml", "-o", d / "o.ply"});
  EXPECT_EQ(r.status, 66) << r.err;
  // What --print-config writes reads back (sections, quoted strings, arrays).
  const RunResult pc = run_tool("tec-synth", {"-n", "77", "--shape", "disk", "-o", d / "x.ply", "--print-config"});
  ASSERT_EQ(pc.status, 0);
  tec::io::write_file_atomic(d / "ok.toml", pc.out);
  r = run_tool("tec-synth", {"--config", d / "ok.toml", "-o", d / "o.ply", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["points"], 77);
  EXPECT_FALSE(std::filesystem::exists(d / "o.ply.tmp"));
}

TEST(CliHostile, SummaryToAFullStdoutFailsAndLongNamesWork) {
  TempDir d;
  RunResult r = shell(tool_path("tec-synth") + " -n 50 -o " + (d / "o.ply") + " --json > /dev/full");
  EXPECT_EQ(r.status, 74) << r.err;  // was 0: the failed write of the summary was ignored
  EXPECT_NE(r.err.find("<stdout>: write error"), std::string::npos) << r.err;
  // 250 characters: "<name>.tmp.<pid>" passes the 255-byte limit, so a short temporary is used.
  const std::string name = std::string(246, 'a') + ".ply";
  r = run_tool("tec-synth", {"-n", "50", "-o", d / name, "-q"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(d / name));
  EXPECT_FALSE(has_temporary(d));
}

TEST(CliHostile, RepeatedStartDoesNotSwallowTheInput) {
  TempDir d;
  const std::string t = prepared(d);
  // `--start X,Y,Z INPUT`: the input used to be taken as a second start ("input is required").
  const RunResult r = run_tool("tec-cover", {"--start", "0,0,-0.05", t, "--steps", "5", "-o", d / "c.h5", "-q"});
  EXPECT_EQ(r.status, 0) << r.err;
  const RunResult two = run_tool("tec-cover", {"--start", "0,0,-0.05", "--start", "0.02,0,-0.04", t, "--steps", "5", "-o", d / "c2.h5", "--json", "-q"});
  ASSERT_EQ(two.status, 0) << two.err;
  EXPECT_EQ(json::parse(two.out)["agents"], 2) << two.out;
}

TEST(CliHostile, OutOfMemoryNamesTheInput) {
  TempDir d;
  const std::string s = d / "s.ply";
  ASSERT_EQ(run_tool("tec-synth", {"-o", s, "-n", "200000", "-q"}).status, 0);
  // An address-space limit makes the Laplacian's allocations fail (std::bad_alloc).
  const RunResult r = shell("ulimit -v 400000; exec " + tool_path("tec-laplace") + " '" + s + "' -o '" + (d / "l.h5") + "' --threads 1 -q");
  if (r.status == 0) GTEST_SKIP() << "fit in 400 MB of address space";
  // AddressSanitizer reserves terabytes of address space for its shadow: it cannot start there.
  if (r.err.find("Sanitizer") != std::string::npos) GTEST_SKIP() << "a sanitizer build";
  EXPECT_EQ(r.status, 70) << r.err;
  expect_one_line(r, "tec-laplace", s, "out of memory");
  EXPECT_FALSE(std::filesystem::exists(d / "l.h5"));
  EXPECT_FALSE(has_temporary(d));
}

TEST(CliHostile, FuzzFindingsInThirdPartyReadersAreStoppedBeforeThem) {
  TempDir d;
  struct Case {
    std::string file, what;
  };
  // Found by fuzz/fuzz_pcd and fuzz_text: PCL 1.13 segfaulted on a header it cannot parse;
  // assimp 5.2's OFF importer aborted (triangulation assert), asked for 13 GB, or grew past
  // 8 GB on files of a few dozen bytes. tec checks the header and the counts first.
  const std::vector<Case> cases = {
      {"pcd-null-header.pcd", "not a PCD file: no DATA line"},
      {"off-triangulate-assert.off", "not a valid OFF file"},
      {"off-13gb-counts.off", "not a valid OFF file: count '49695372008'"},
      {"off-2gb-climb.off", "not a valid OFF file"},
  };
  for (const Case& c : cases) {
    const RunResult r = run_bounded("tec-convert", {kHostile + c.file, "-o", d / "x.ply"}, 60);
    EXPECT_EQ(r.status, 65) << c.file << ": " << r.err;
    expect_one_line(r, "tec-convert", kHostile + c.file, c.what);
  }
  // A PCD with a header that promises more than the file holds.
  tec::io::write_file_atomic(d / "short.pcd", "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1000000\nHEIGHT 1\nPOINTS 1000000\nDATA binary\nabc");
  RunResult r = run_bounded("tec-info", {d / "short.pcd"});
  EXPECT_EQ(r.status, 65) << r.err;
  expect_one_line(r, "tec-info", d / "short.pcd", "declares 1000000 points but the file holds 3 bytes");
  // A number beyond a double in a JSON summary (fuzz_json): was an uncaught exception, exit 70.
  tec::io::write_file_atomic(d / "big.json", "{\"x\": 1e400}");
  r = run_tool("tec-collect", {d / "big.json", "--json"});
  EXPECT_EQ(r.status, 65) << r.err;
  expect_one_line(r, "tec-collect", d / "big.json", "not valid JSON: number overflow");
  EXPECT_FALSE(has_temporary(d));
}
