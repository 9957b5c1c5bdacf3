// tec-cover as a user meets it: the pipeline, streamed output, determinism, the closed loop.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../unit/test_util.hpp"
#include "run.hpp"
#include "tec/io/atomic.hpp"
#include "tec/io/bytes.hpp"
#include "tec/io/cloud_io.hpp"
#include "tec/io/h5.hpp"
#include "tec/core/strings.hpp"

using nlohmann::json;

namespace {

// A cup with a red X: Laplacian, 60 eigenpairs and the target, in one file.
std::string prepared(const TempDir& d) {
  EXPECT_EQ(run_tool("tec-synth", {"-o", d / "s.ply", "-n", "2000", "--shape", "cylinder", "--radius", "0.04", "--height",
                                   "0.1", "--target", "x"}).status, 0);
  const RunResult lap = run_tool("tec-laplace", {d / "s.ply", "-o", d / "l.h5", "--eigs", "60"});
  EXPECT_EQ(lap.status, 0) << lap.err;
  EXPECT_EQ(run_tool("tec-target", {d / "l.h5", "-o", d / "t.h5", "--red-full"}).status, 0);
  return d / "t.h5";
}

}  // namespace

TEST(CliCover, StreamsTheTrajectoryAndIsDeterministic) {
  TempDir d;
  const std::string in = prepared(d);
  std::ofstream(d / "starts.csv") << "x,y,z\n0.04,0,0.05\n-0.04,0,0.02\n0,0.04,0.08\n";
  const std::vector<std::string> args = {in, "--starts", d / "starts.csv", "--start-index", "0,2", "--steps", "300",
                                         "--snapshot-every", "100", "--json"};
  std::vector<std::string> a = args;
  a.insert(a.end(), {"-o", "c.h5", "--ply", "c.ply"});
  std::filesystem::create_directories(d / "x");
  std::filesystem::create_directories(d / "y");
  const RunResult ra = run_tool("tec-cover", a, "", d / "x");
  ASSERT_EQ(ra.status, 0) << ra.err;
  ASSERT_EQ(run_tool("tec-cover", a, "", d / "y").status, 0);
  EXPECT_TRUE(tec::io::read_all(d / "x/c.h5") == tec::io::read_all(d / "y/c.h5"));  // byte-identical
  EXPECT_TRUE(tec::io::read_all(d / "x/c.ply") == tec::io::read_all(d / "y/c.ply"));
  std::filesystem::rename(d / "x/c.h5", d / "a.h5");
  std::filesystem::rename(d / "x/c.ply", d / "a.ply");
  const json j = json::parse(ra.out);
  EXPECT_EQ(j["steps"], 300);
  EXPECT_EQ(j["agents"], 2);
  EXPECT_LT(j["epsilon"].get<double>(), j["epsilon0"].get<double>());
  const tec::h5::File f = tec::h5::File::open(d / "a.h5");
  EXPECT_EQ(f.info("/cover/x").shape, (std::vector<std::uint64_t>{300, 2, 3}));
  EXPECT_EQ(f.info("/cover/normal").shape, (std::vector<std::uint64_t>{300, 2, 3}));
  EXPECT_EQ(f.info("/cover/fit_radius").shape, (std::vector<std::uint64_t>{300, 2}));
  EXPECT_EQ(f.info("/cover/snapshots/c").shape, (std::vector<std::uint64_t>{3, 2000}));
  for (const char* path : {"/points", "/laplacian/C", "/eigs/vectors", "/target/p", "/cover/epsilon", "/cover/c", "/cover/u",
                           "/cover/s", "/cover/remaining"})
    EXPECT_TRUE(f.has(path)) << path;
  const Eigen::VectorXd eps = f.read_vector("/cover/epsilon"), en = f.read_vector("/cover/epsilon_normalized");
  EXPECT_DOUBLE_EQ(en[0], 1.0);
  EXPECT_DOUBLE_EQ(eps[299], j["epsilon"].get<double>());
  const Eigen::VectorXd c = f.read_vector("/cover/c");
  EXPECT_NEAR(c.sum(), 1, 1e-12);
  // Unit normals; the projected points lie on the cylinder of radius 0.04.
  std::vector<std::uint64_t> shape;
  const std::vector<double> x = f.read_flat("/cover/projected", shape);  // (300, 2, 3)
  ASSERT_EQ(x.size(), 1800u);
  for (std::size_t q = 0; q < 600; ++q) EXPECT_NEAR(std::hypot(x[3 * q], x[3 * q + 1]), 0.04, 0.002) << q;
  const tec::Cloud v = tec::io::read_cloud(d / "a.ply");
  for (const char* name : {"coverage", "potential", "source", "target"}) EXPECT_NE(v.field(name), nullptr) << name;
}

TEST(CliCover, NaiveIncrementalAndImplicitAgree) {
  TempDir d;
  const std::string in = prepared(d);
  const std::vector<std::string> base = {in, "--start", "0.04,0,0.05", "--steps", "200", "--json"};
  auto with = [&](std::vector<std::string> extra, const std::string& out) {
    std::vector<std::string> v = base;
    v.insert(v.end(), extra.begin(), extra.end());
    v.insert(v.end(), {"-o", d / out});
    const RunResult r = run_tool("tec-cover", v);
    EXPECT_EQ(r.status, 0) << r.err;
    return json::parse(r.out);
  };
  const json inc = with({"--refresh-every", "50"}, "i.h5"), naive = with({"--naive"}, "n.h5");
  EXPECT_LT(inc["max_incremental_drift"].get<double>(), 1e-12);
  EXPECT_TRUE(inc["incremental"].get<bool>());
  EXPECT_FALSE(naive["incremental"].get<bool>());
  // Same trajectory to rounding.
  std::vector<std::uint64_t> shape;
  const std::vector<double> a = tec::h5::File::open(d / "i.h5").read_flat("/cover/x", shape),
                            b = tec::h5::File::open(d / "n.h5").read_flat("/cover/x", shape);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t q = 0; q < a.size(); ++q) EXPECT_NEAR(a[q], b[q], 1e-9) << q;
  // Backward Euler against the spectral heat of the same τ (the paper's one diffusion time): the
  // first pull is the same gradient to first order in τ (the runs then part, as any two
  // dynamics do), and after 200 steps the two have covered as much, within 6 % of ε₀.
  const json imp = with({"--heat", "implicit"}, "m.h5"), spec = with({"--controller", "diffusion"}, "sp.h5");
  EXPECT_EQ(imp["settings"]["controller"], "diffusion");
  const std::vector<double> vi = tec::h5::File::open(d / "m.h5").read_flat("/cover/v", shape),
                            vs = tec::h5::File::open(d / "sp.h5").read_flat("/cover/v", shape);
  const Eigen::Vector3d first_i(vi[3], vi[4], vi[5]), first_s(vs[3], vs[4], vs[5]);  // the velocity after the first move
  EXPECT_GT(first_i.normalized().dot(first_s.normalized()), 0.999);
  EXPECT_NEAR(imp["epsilon_normalized"].get<double>(), spec["epsilon_normalized"].get<double>(), 0.06);
  const json until = with({"--until-epsilon", std::to_string(0.9 * inc["epsilon0"].get<double>())}, "u.h5");
  EXPECT_LT(until["steps"].get<long>(), 200);  // stopped once ε fell below the bound
  EXPECT_LE(until["epsilon"].get<double>(), 0.9 * inc["epsilon0"].get<double>());
  const json mem = with({"--preset", "notebook", "--modes", "0"}, "nb.h5");  // all 60 the file has
  EXPECT_EQ(mem["steps"], 200);  // --steps given wins over the preset's 500
}

TEST(CliCover, ClosedLoopWithoutACamera) {
  TempDir d;
  const std::string in = prepared(d);
  const RunResult r = run_tool("tec-cover", {in, "--start", "0.04,0,0.05", "--steps", "400", "--dirt-removal", "0.3",
                                             "--pause", "200", "-o", d / "c.h5", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["remeasures"], 1);
  const tec::h5::File f = tec::h5::File::open(d / "c.h5");
  const Eigen::VectorXd left = f.read_vector("/cover/remaining"), raw = f.read_vector("/target/raw");
  EXPECT_LT(left.sum(), raw.sum());  // dirt was removed
  EXPECT_GE(left.minCoeff(), 0);
  // The remaining dirt becomes the next target.
  const RunResult next = run_tool("tec-target", {in, "--remaining", d / "c.h5", "-o", d / "next.h5", "--json"});
  ASSERT_EQ(next.status, 0) << next.err;
  EXPECT_NEAR(json::parse(next.out)["mass"].get<double>(), left.sum(), 1e-9 * left.sum());
}

TEST(CliCover, ClearErrors) {
  TempDir d;
  ASSERT_EQ(run_tool("tec-synth", {"-o", d / "s.ply", "-n", "500", "--target", "x"}).status, 0);
  ASSERT_EQ(run_tool("tec-laplace", {d / "s.ply", "-o", d / "l.h5"}).status, 0);
  const RunResult no_eigs = run_tool("tec-cover", {d / "l.h5", "--start", "0,0,0.05", "-o", d / "c.h5"});
  EXPECT_EQ(no_eigs.status, 65);
  EXPECT_NE(no_eigs.err.find("(make it with tec-eigs)"), std::string::npos) << no_eigs.err;
  ASSERT_EQ(run_tool("tec-eigs", {d / "l.h5", "-o", d / "e.h5", "-k", "20"}).status, 0);
  const RunResult no_target = run_tool("tec-cover", {d / "e.h5", "--start", "0,0,0.05", "-o", d / "c.h5"});
  EXPECT_EQ(no_target.status, 65);
  EXPECT_NE(no_target.err.find("/target/p"), std::string::npos) << no_target.err;
  ASSERT_EQ(run_tool("tec-target", {d / "e.h5", "-o", d / "t.h5", "--red-full"}).status, 0);
  const RunResult far = run_tool("tec-cover", {d / "t.h5", "--start", "0,0,3", "-o", d / "c.h5"});
  EXPECT_EQ(far.status, 65);
  EXPECT_NE(far.err.find("start 0 lies"), std::string::npos) << far.err;
  EXPECT_EQ(run_tool("tec-cover", {d / "t.h5", "-o", d / "c.h5"}).status, 64);  // no start
  EXPECT_EQ(run_tool("tec-cover", {d / "t.h5", "--start", "0,0", "-o", d / "c.h5"}).status, 64);
  EXPECT_EQ(run_tool("tec-cover", {d / "t.h5", "--start", "0,0,0.05", "--heat", "magic", "-o", d / "c.h5"}).status, 64);
  EXPECT_EQ(run_tool("tec-cover", {d / "t.h5", "--start", "0,0,0.05", "--modes", "50", "-o", d / "c.h5"}).status, 64);
  const RunResult warn = run_tool("tec-cover", {d / "t.h5", "--start", "0,0,0.07", "--radius", "0.008", "--steps", "2",
                                                "-o", d / "w.h5"});
  EXPECT_EQ(warn.status, 0) << warn.err;
  EXPECT_NE(warn.err.find("tec-cover: warning: "), std::string::npos);
  EXPECT_EQ(d.files(), (std::vector<std::string>{"e.h5", "l.h5", "s.ply", "t.h5", "w.h5"}));
}

TEST(CliCover, LeanOutputHoldsTheRunWithoutTheEigenbasis) {
  // A sweep on a large cloud: each run's output need not repeat the input's /eigs and /laplacian.
  TempDir d;
  const std::string in = prepared(d);
  const std::vector<std::string> args = {in, "--start", "0.04,0,0.05", "--steps", "100", "--modes", "40"};
  auto run = [&](const std::string& out, bool lean) {
    std::vector<std::string> v = args;
    if (lean) v.push_back("--lean");
    v.insert(v.end(), {"-o", d / out, "--json"});
    const RunResult r = run_tool("tec-cover", v);
    EXPECT_EQ(r.status, 0) << r.err;
    return r.status == 0 ? json::parse(r.out) : json::object();
  };
  const json full = run("full.h5", false), lean = run("lean.h5", true);
  EXPECT_EQ(full["epsilon"], lean["epsilon"]);  // the same run
  EXPECT_EQ(lean["modes"], 40);
  const std::string first = tec::io::read_all(d / "lean.h5");
  run("lean.h5", true);
  EXPECT_TRUE(first == tec::io::read_all(d / "lean.h5"));  // deterministic
  EXPECT_LT(std::filesystem::file_size(d / "lean.h5"), std::filesystem::file_size(d / "full.h5") / 3);
  const tec::h5::File f = tec::h5::File::open(d / "lean.h5");
  EXPECT_FALSE(f.has("/eigs"));
  EXPECT_FALSE(f.has("/laplacian/C"));
  for (const char* path : {"/points", "/colors", "/target/p", "/laplacian/M", "/cover/x", "/cover/c"}) EXPECT_TRUE(f.has(path)) << path;
  EXPECT_EQ(tec::io::read_history(f).size(), 4u);  // synth, laplace, target, cover
  // tec-eval replays the lean run to the same metric; tec-info reads its (T, agents, 3) datasets.
  const RunResult ef = run_tool("tec-eval", {d / "full.h5", "--json"}), el = run_tool("tec-eval", {d / "lean.h5", "--json"});
  ASSERT_EQ(ef.status, 0) << ef.err;
  ASSERT_EQ(el.status, 0) << el.err;
  EXPECT_EQ(json::parse(ef.out)["groups"][0]["final"], json::parse(el.out)["groups"][0]["final"]);
  const RunResult info = run_tool("tec-info", {d / "lean.h5", "--json"});
  ASSERT_EQ(info.status, 0) << info.err;
  // The lean output has no eigenbasis to continue from: a clear error.
  const RunResult again_cover = run_tool("tec-cover", {d / "lean.h5", "--start", "0.04,0,0.05", "--steps", "5", "-o", d / "x.h5"});
  EXPECT_EQ(again_cover.status, 65);
  EXPECT_NE(again_cover.err.find("make it with tec-laplace"), std::string::npos) << again_cover.err;
}

TEST(CliCover, SmcControllerRunsRepeatsByteForByteAndSaysSo) {
  TempDir d;
  const std::string in = prepared(d);
  const std::vector<std::string> args = {in, "--start", "0.04,0,0.05", "--steps", "150", "--controller", "smc", "--lean", "-o"};
  auto run = [&](const std::string& out) {
    std::vector<std::string> v = args;
    v.insert(v.end(), {d / out, "--json"});
    const RunResult r = run_tool("tec-cover", v);
    EXPECT_EQ(r.status, 0) << r.err;
    return r.status == 0 ? json::parse(r.out) : json::object();
  };
  const json a = run("s.h5");
  const std::string first = tec::io::read_all(d / "s.h5");
  run("s.h5");
  EXPECT_TRUE(first == tec::io::read_all(d / "s.h5"));
  EXPECT_EQ(a["controller"], "smc");
  EXPECT_GT(a["smc_metric"].get<double>(), 0);
  EXPECT_LT(a["epsilon"].get<double>(), a["epsilon0"].get<double>());
  EXPECT_EQ(tec::h5::File::open(d / "s.h5").attr("/cover", "controller"), "smc");
  EXPECT_FALSE(tec::h5::File::open(d / "s.h5").has_attr("/cover", "tag"));  // untagged: no attribute
  // A tag is stored with the run and named in the summary; it changes nothing else.
  std::vector<std::string> tagged = args;
  tagged.insert(tagged.end(), {d / "tagged.h5", "--tag", "smc-s1.5", "--json"});
  const RunResult t = run_tool("tec-cover", tagged);
  ASSERT_EQ(t.status, 0) << t.err;
  EXPECT_EQ(json::parse(t.out)["tag"], "smc-s1.5");
  EXPECT_EQ(tec::h5::File::open(d / "tagged.h5").attr("/cover", "tag"), "smc-s1.5");
  EXPECT_EQ(tec::h5::File::open(d / "tagged.h5").read_vector("/cover/epsilon"), tec::h5::File::open(d / "s.h5").read_vector("/cover/epsilon"));
  const RunResult bad = run_tool("tec-cover", {in, "--start", "0.04,0,0.05", "--controller", "greedyish", "-o", d / "x.h5"});
  EXPECT_EQ(bad.status, 64);
  EXPECT_NE(bad.err.find("--controller"), std::string::npos) << bad.err;
  const RunResult imp = run_tool("tec-cover", {in, "--start", "0.04,0,0.05", "--controller", "smc", "--heat", "implicit", "-o", d / "x.h5"});
  EXPECT_EQ(imp.status, 64) << imp.err;
  EXPECT_FALSE(std::filesystem::exists(d / "x.h5"));
}

TEST(CliCover, SeededBaselinesRepeatByteForByte) {
  TempDir d;
  const std::string in = prepared(d);
  const auto run = [&](const std::string& ctl, const std::string& seed, const std::string& out) {
    const RunResult r = run_tool("tec-cover", {in, "--start", "0.04,0,0.05", "--steps", "120", "--controller", ctl, "--seed", seed,
                                               "--lean", "-o", d / out});
    EXPECT_EQ(r.status, 0) << r.err;
    return tec::io::read_all(d / out);
  };
  for (const char* ctl : {"greedy", "random"}) {
    const std::string a = run(ctl, "5", "a.h5"), b = run(ctl, "5", "a.h5");  // one name: the history holds it
    EXPECT_TRUE(a == b) << ctl << ": the same seed, other bytes";
    EXPECT_EQ(tec::h5::File::open(d / "a.h5").attr("/cover", "controller"), ctl);
  }
  // Another seed moves the random walk elsewhere.
  const Eigen::VectorXd x5 = tec::h5::File::open(d / "a.h5").read_vector("/cover/epsilon");
  run("random", "6", "c.h5");
  EXPECT_FALSE(x5 == tec::h5::File::open(d / "c.h5").read_vector("/cover/epsilon"));
}

TEST(CliCover, PresetsLengthsAndTheSettingsInEffect) {
  TempDir d;
  const std::string in = prepared(d);
  auto run = [&](std::vector<std::string> extra, const std::string& out) {
    std::vector<std::string> v = {in, "--start", "0.04,0,0.05", "--steps", "150", "--json", "-o", d / out};
    v.insert(v.end(), extra.begin(), extra.end());
    return run_tool("tec-cover", v);
  };
  // The default: the multiscale controller, its ladder and shares in the summary, its datasets.
  const RunResult def = run({}, "def.h5");
  ASSERT_EQ(def.status, 0) << def.err;
  const json j = json::parse(def.out);
  EXPECT_EQ(j["controller"], "multiscale");
  EXPECT_EQ(j["settings"]["edge"], "slide");
  EXPECT_EQ(j["settings"]["preset"], "default");
  ASSERT_TRUE(j["settings"]["scale_taus"].is_array());
  EXPECT_GE(j["settings"]["scale_taus"].size(), 2u);
  EXPECT_DOUBLE_EQ(j["settings"]["scale_taus"][0].get<double>(), j["settings"]["tau_at_start"].get<double>());
  double shares = j["goal_share"].get<double>() + j["exact_share"].get<double>();
  for (const auto& v : j["scale_share"]) shares += v.get<double>();
  EXPECT_NEAR(shares, 1.0, 1e-12);  // every agent-step steered by exactly one of them
  for (const char* key : {"edge_stops", "edge_contacts", "edge_stop_share", "stalls", "stall_steps"}) EXPECT_TRUE(j.contains(key)) << key;
  const tec::h5::File f = tec::h5::File::open(d / "def.h5");
  for (const char* path : {"/cover/edge", "/cover/scale", "/cover/goal"})
    EXPECT_EQ(f.info(path).shape, (std::vector<std::uint64_t>{150, 1})) << path;
  // tec 0.1's defaults, by preset and by hand: the same run; no multiscale datasets.
  const RunResult old = run({"--preset", "tec-0.1"}, "old.h5"),
                  hand = run({"--controller", "diffusion", "--edge", "stop", "--kappa", "0.6"}, "hand.h5");
  ASSERT_EQ(old.status, 0) << old.err;
  ASSERT_EQ(hand.status, 0) << hand.err;
  std::vector<std::uint64_t> shape;
  EXPECT_EQ(tec::h5::File::open(d / "old.h5").read_flat("/cover/x", shape), tec::h5::File::open(d / "hand.h5").read_flat("/cover/x", shape));
  EXPECT_FALSE(tec::h5::File::open(d / "old.h5").has("/cover/scale"));
  EXPECT_EQ(json::parse(old.out)["settings"]["kappa"], 0.6);
  // Lengths in spacings and agent radii are the metres they stand for.
  const double h = j["h"].get<double>();
  const RunResult units = run({"--radius", "4h", "--v-max", "0.4r", "--a-max", "0.4r"}, "u.h5");
  ASSERT_EQ(units.status, 0) << units.err;
  const json ju = json::parse(units.out);
  EXPECT_DOUBLE_EQ(ju["settings"]["agent_radius"].get<double>(), 4 * h);
  EXPECT_DOUBLE_EQ(ju["settings"]["v_max"].get<double>(), 0.4 * (4 * h));
  const RunResult metres = run({"--radius", tec::format_double(4 * h), "--v-max", tec::format_double(0.4 * (4 * h)), "--a-max",
                                tec::format_double(0.4 * (4 * h))}, "m.h5");
  ASSERT_EQ(metres.status, 0) << metres.err;
  EXPECT_EQ(tec::h5::File::open(d / "u.h5").read_flat("/cover/x", shape), tec::h5::File::open(d / "m.h5").read_flat("/cover/x", shape));
  for (const std::vector<std::string>& bad : {std::vector<std::string>{"--radius", "7.5x"}, {"--radius", "-1"}, {"--v-max", "h"},
                                              {"--radius", "0.4r"}}) {
    const RunResult r = run(bad, "bad.h5");
    EXPECT_EQ(r.status, 64) << bad[0] << " " << bad[1];
    EXPECT_NE(r.err.find("want a positive length"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(d / "bad.h5"));
  }
  // The notebook preset's settings are the published loop's, in metres; the summary says so.
  const RunResult nb = run({"--preset", "notebook", "--voxel", "0.003", "--modes", "0"}, "nb.h5");
  ASSERT_EQ(nb.status, 0) << nb.err;
  const json jn = json::parse(nb.out)["settings"];
  EXPECT_EQ(jn["edge"], "none");
  EXPECT_EQ(jn["tangent"], "published");
  EXPECT_EQ(jn["gradient"], "published");
  EXPECT_EQ(jn["heat"], "memory");
  EXPECT_EQ(jn["drive"], "unit");
  EXPECT_DOUBLE_EQ(jn["agent_radius"].get<double>(), 0.0075);
  EXPECT_DOUBLE_EQ(jn["a_max"].get<double>(), 0.006);
  EXPECT_DOUBLE_EQ(jn["alpha_at_start"].get<double>(), 100);
  // tec 0.1's name for the defaults still runs them, and says so.
  const RunResult paper = run({"--preset", "paper"}, "p.h5");
  ASSERT_EQ(paper.status, 0) << paper.err;
  EXPECT_NE(paper.err.find("--preset paper is tec 0.1's name"), std::string::npos) << paper.err;
  EXPECT_EQ(json::parse(paper.out)["settings"]["preset"], "default");
  const RunResult unknown = run({"--controller", "magic"}, "bad.h5");
  EXPECT_EQ(unknown.status, 64);
  EXPECT_NE(unknown.err.find("want diffusion, smc, greedy, random, multiscale"), std::string::npos) << unknown.err;
  // A heat other than spectral: the default controller is the paper's.
  const RunResult implicit = run({"--heat", "implicit"}, "i.h5");
  ASSERT_EQ(implicit.status, 0) << implicit.err;
  EXPECT_EQ(json::parse(implicit.out)["controller"], "diffusion");
  EXPECT_EQ(run({"--heat", "implicit", "--controller", "multiscale"}, "bad.h5").status, 64);
}

TEST(CliCover, PrintConfigAndTheSummaryGiveThePresetsValuesSoARunReplays) {
  TempDir d;
  const std::string in = prepared(d);
  const std::vector<std::string> args = {in, "--start", "0.04,0,0.05", "--preset", "notebook", "--modes", "0", "--steps", "80"};
  std::vector<std::string> a = args;
  a.insert(a.end(), {"-o", d / "unused.h5", "--print-config"});
  const RunResult cfg = run_tool("tec-cover", a);
  ASSERT_EQ(cfg.status, 0) << cfg.err;
  // tec 0.1 printed the defaults here (heat spectral, footprint cga) though the preset ran others.
  for (const char* line : {"heat=\"memory\"", "footprint=\"rbf\"", "edge=\"none\"", "gradient=\"published\"", "radius=\"2.5h\"",
                           "a-max=\"2h\"", "alpha=100", "step-rule=\"published\""})
    EXPECT_NE(cfg.out.find(std::string("\n") + line + "\n"), std::string::npos) << line << " in\n" << cfg.out;
  std::ofstream(d / "run.toml") << cfg.out;
  std::vector<std::string> first = args;
  first.insert(first.end(), {"-o", d / "a.h5", "--json"});
  const RunResult ra = run_tool("tec-cover", first);
  ASSERT_EQ(ra.status, 0) << ra.err;
  const json params = json::parse(ra.out)["parameters"];
  EXPECT_EQ(params["heat"], "memory");
  EXPECT_EQ(params["drive"], "unit");
  // The recorded values alone, without the preset's name doing the work, replay the run.
  std::string replay = cfg.out;
  replay.replace(replay.find("preset=\"notebook\""), 17, "preset=\"default\"");
  std::ofstream(d / "replay.toml") << replay;
  const RunResult rb = run_tool("tec-cover", {in, "--config", d / "replay.toml", "-o", d / "b.h5"});
  ASSERT_EQ(rb.status, 0) << rb.err;
  // Only the published update's note: the recorded values are all in effect.
  EXPECT_EQ(rb.err, "tec-cover: warning: " + in + ": --step-rule published (the authors' update x + v dt + a dt^2/2): a step may "
                    "move up to --v-max + --a-max/2\n");
  std::vector<std::uint64_t> shape;
  EXPECT_EQ(tec::h5::File::open(d / "a.h5").read_flat("/cover/x", shape), tec::h5::File::open(d / "b.h5").read_flat("/cover/x", shape));
}

// Issue 33: lengths checked both ways. Larger than the cloud, or a footprint a tenth of a spacing,
// is an error (64) with no output; over half the cloud or under a spacing, a warning.
TEST(CliCover, ALengthInMillimetresIsCalledOutBeforeTheRun) {
  TempDir d;
  const std::string in = prepared(d);  // a cylinder 8 cm across, 10 cm tall
  const RunResult mm = run_tool("tec-cover", {in, "--start", "0.04,0,0.05", "--radius", "7.5", "--steps", "5", "-o", d / "a.h5", "--json"});
  EXPECT_EQ(mm.status, 64);
  EXPECT_EQ(mm.err, "tec-cover: error: " + in + ": --radius 7.5 m is more than the whole cloud (0.151 m across); lengths are in metres: "
                    "7.5 mm is --radius 0.0075\n");
  EXPECT_FALSE(std::filesystem::exists(d / "a.h5"));
  const RunResult tiny = run_tool("tec-cover", {in, "--start", "0.04,0,0.05", "--radius", "0.0001", "--steps", "5", "-o", d / "a.h5"});
  EXPECT_EQ(tiny.status, 64);
  EXPECT_NE(tiny.err.find("--radius 0.0001 m (0.1 mm) is 1/"), std::string::npos) << tiny.err;
  EXPECT_FALSE(std::filesystem::exists(d / "a.h5"));
  const RunResult large = run_tool("tec-cover", {in, "--start", "0.04,0,0.05", "--radius", "0.08", "--a-max", "0.00001", "--steps", "5",
                                                 "-o", d / "a.h5", "--json"});
  ASSERT_EQ(large.status, 0) << large.err;  // a warning, not a refusal: a large footprint is legal
  EXPECT_NE(large.err.find("warning: " + in + ": --radius 0.08 m (80 mm) is more than half the cloud"), std::string::npos) << large.err;
  EXPECT_NE(large.err.find("warning: " + in + ": --a-max 1e-05 m (0.01 mm) is 1/"), std::string::npos) << large.err;
  EXPECT_EQ(json::parse(large.out)["warnings"].size(), 2u);
  const RunResult fine = run_tool("tec-cover", {in, "--start", "0.04,0,0.05", "--radius", "0.0075", "--v-max", "0.5r", "--steps", "5",
                                                "-o", d / "b.h5", "-q"});
  ASSERT_EQ(fine.status, 0) << fine.err;
  EXPECT_EQ(fine.err, "");
  // A start off the surface warns with its distance.
  const RunResult off = run_tool("tec-cover", {in, "--start", "0.07,0,0.05", "--steps", "5", "-o", d / "c.h5"});
  ASSERT_EQ(off.status, 0) << off.err;
  EXPECT_NE(off.err.find("start 0 lies 0.03"), std::string::npos) << off.err;
}

// Issue 33: tec-eval's speeds are path over time, in m/s, whatever --dt; no step beyond --v-max.
TEST(CliCover, SpeedsArePathOverTimeAndStepsKeepToVMax) {
  TempDir d;
  const std::string in = prepared(d);
  const RunResult r = run_tool("tec-cover", {in, "--start", "0.04,0,0.05", "--steps", "200", "--v-max", "0.003", "--a-max", "0.003",
                                             "--dt", "0.5", "-o", d / "c.h5", "-q"});
  ASSERT_EQ(r.status, 0) << r.err;
  std::vector<std::uint64_t> shape;
  const std::vector<double> p = tec::h5::File::open(d / "c.h5").read_flat("/cover/projected", shape);
  const Eigen::VectorXd t = tec::h5::File::open(d / "c.h5").read_vector("/cover/t");
  EXPECT_DOUBLE_EQ(t[199], 199 * 0.5);  // seconds
  double path = 0, longest = 0;
  for (std::size_t k = 1; k < 200; ++k) {
    const double step = std::sqrt(std::pow(p[3 * k] - p[3 * k - 3], 2) + std::pow(p[3 * k + 1] - p[3 * k - 2], 2) +
                                  std::pow(p[3 * k + 2] - p[3 * k - 1], 2));
    path += step;
    longest = std::max(longest, step);
  }
  EXPECT_LE(longest, 0.003 * (1 + 1e-9));
  const RunResult e = run_tool("tec-eval", {d / "c.h5", "--json"});
  ASSERT_EQ(e.status, 0) << e.err;
  const json run = json::parse(e.out)["runs"][0];
  EXPECT_NEAR(run["path_length_m"].get<double>(), path, 1e-12);
  EXPECT_NEAR(run["mean_speed_m_s"].get<double>(), path / (199 * 0.5), 1e-12);
  EXPECT_NEAR(run["peak_speed_m_s"].get<double>(), longest / 0.5, 1e-12);
}

TEST(CliCover, TransitsBetweenPiecesAreFlaggedCountedAndOffKeepsToTheSurface) {
  TempDir d;
  // Two pieces 12 cm apart (a 10 cm tool does not span them), a disk target on each.
  ASSERT_EQ(run_tool("tec-synth", {"-o", d / "s.ply", "--shape", "square", "--size", "0.4", "-n", "4000", "--cut", "0.12"}).status, 0);
  const RunResult lap = run_tool("tec-laplace", {d / "s.ply", "-o", d / "l.h5", "--eigs", "60", "--tool-radius", "0.05", "--json"});
  ASSERT_EQ(lap.status, 0) << lap.err;
  EXPECT_EQ(json::parse(lap.out)["pieces"]["count"], 2);
  EXPECT_NE(lap.done.find(", 2 pieces for a tool of r_a 0.05 m (50 mm)"), std::string::npos) << lap.done;
  // A tool 13 cm wide spans the gap: one piece.
  EXPECT_EQ(json::parse(run_tool("tec-info", {d / "s.ply", "--tool-radius", "0.065", "--json"}).out)["pieces"]["count"], 1);
  ASSERT_EQ(run_tool("tec-target", {d / "l.h5", "-o", d / "t.h5", "--disk=-0.13,0,0,0.04", "--disk=0.13,0,0,0.04", "-q"}).status, 0);
  // tec-info reads the target's mass per piece: half on each.
  const RunResult info = run_tool("tec-info", {d / "t.h5", "--tool-radius", "0.05", "--json"});
  ASSERT_EQ(info.status, 0) << info.err;
  const json pieces = json::parse(info.out)["pieces"];  // named: a range-for over a temporary's member dangles
  ASSERT_EQ(pieces["list"].size(), 2u);
  for (const auto& piece : pieces["list"]) EXPECT_NEAR(piece["target_mass"].get<double>(), 0.5, 0.05);
  const auto cover = [&](const std::string& out, const std::string& transit) {
    return run_tool("tec-cover", {d / "t.h5", "--start=-0.15,0.1,0", "--radius", "0.05", "--steps", "800", "--transit", transit,
                                  "-o", d / out, "--json"});
  };
  const RunResult on = cover("on.h5", "on");
  ASSERT_EQ(on.status, 0) << on.err;
  const json s = json::parse(on.out);
  EXPECT_EQ(s["pieces"]["count"], 2);
  EXPECT_DOUBLE_EQ(s["pieces"]["join"].get<double>(), 0.1);
  EXPECT_EQ(s["parts"]["count"], 2);
  EXPECT_EQ(s["parts"]["reachable"], 2);
  const long transits = s["transits"]["count"].get<long>();
  EXPECT_GE(transits, 1);
  EXPECT_NE(on.done.find(std::to_string(transits) + (transits == 1 ? " transit" : " transits")), std::string::npos) << on.done;
  EXPECT_GE(s["transits"]["min_clearance_m"].get<double>(), 0.05 * (1 - 1e-9));
  EXPECT_EQ(s["settings"]["clearance"], 0.05);
  for (const auto& part : s["parts"]["list"]) EXPECT_LT(part["target_left"].get<double>(), part["target_mass"].get<double>());
  // Every step flagged; the flagged ones are the summary's, and the time the same in seconds.
  const tec::h5::File f = tec::h5::File::open(d / "on.h5");
  const Eigen::VectorXd flag = f.read_vector("/cover/transit");
  ASSERT_EQ(flag.size(), 800);
  EXPECT_EQ(long(flag.sum()), s["transits"]["steps"].get<long>());
  EXPECT_EQ(f.read_vector("/cover/piece").size(), f.read_vector("/cover/c").size());
  // Deterministic, and off keeps to the surface: the far piece holds all its target still.
  ASSERT_EQ(cover("again.h5", "on").status, 0);
  EXPECT_EQ(run_tool("tec-diff", {d / "on.h5", d / "again.h5", "-q", "--ignore", "timings"}).status, 0);
  const RunResult off = cover("off.h5", "off");
  ASSERT_EQ(off.status, 0) << off.err;
  const json so = json::parse(off.out);
  EXPECT_EQ(so["transits"]["count"], 0);
  int untouched = 0;
  for (const auto& part : so["parts"]["list"])
    untouched += part["target_left"].get<double>() == part["target_mass"].get<double>();
  EXPECT_EQ(untouched, 1);
  EXPECT_LT(s["epsilon"].get<double>(), so["epsilon"].get<double>());
  const RunResult bad = cover("x.h5", "sometimes");
  EXPECT_EQ(bad.status, 64);
  EXPECT_NE(bad.err.find("unknown --transit 'sometimes' (want on, off)"), std::string::npos) << bad.err;
}
