// The commands run with no command line: a RunContext that records what a command tells it
// (marks, warnings, the summary) stands in for cli::Tool, as another program's would.
#include <nlohmann/json.hpp>

#include "tec/cli/tool.hpp"
#include "tec/commands/context.hpp"
#include "tec/commands/cover.hpp"
#include "tec/commands/eigs.hpp"
#include "tec/io/cloud_io.hpp"
#include "tec/io/h5.hpp"
#include "test_util.hpp"

using namespace tec;

namespace {

class RecordingContext : public commands::RunContext {
 public:
  const std::string& name() const override { return name_; }
  std::uint64_t seed() const override { return 1; }
  bool quiet() const override { return true; }
  bool summary_on_stdout() const override { return false; }
  double progress_interval() const override { return 0; }
  commands::Progress progress() const override { return commands::Progress(commands::ProgressMode::off, name_); }
  nlohmann::json& summary() override { return summary_; }
  void warn(const std::string& file, const std::vector<std::string>& lines) const override {
    for (const std::string& l : lines) warnings.push_back(file + ": " + l);
  }
  std::string history_line() const override { return "recorded run of " + name_; }
  std::string provenance() const override { return R"({"tool": "tec-cover", "parameters": {"recorded": true}})"; }

  std::vector<std::string> marks;
  mutable std::vector<std::string> warnings;

 protected:
  void marked(const std::string& stage, double) override { marks.push_back(stage); }

 private:
  std::string name_ = "tec-cover";
  nlohmann::json summary_ = nlohmann::json::object();
};

const std::string kTarget = std::string(TEC_TESTDATA) + "/golden/target_bowl.h5";
const std::string kGolden = std::string(TEC_TESTDATA) + "/golden/cover_bowl.h5";

// The options of the golden case cover_bowl_h5 (tests/golden/cases.txt), as a command line gives them.
commands::CoverCommand golden_case(const std::string& out) {
  commands::CoverCommand c;
  c.input = kTarget;
  c.output = out;
  c.start = {"0,0,-0.05"};
  c.o.steps = 100;
  c.snapshot_every = 50;
  return c;
}

const auto none_given = [](const std::string&) { return false; };

}  // namespace

TEST(Commands, CoverRunsWithoutArgvAndAgreesWithTheTool) {
  TempDir d;
  RecordingContext ctx;
  commands::CoverCommand c = golden_case(d / "c.h5");
  commands::run_cover_command(c, ctx, none_given);
  // The stages the tool reports, in order, and a summary from the values in effect.
  EXPECT_EQ(ctx.marks, (std::vector<std::string>{"read", "cover", "write"}));
  const nlohmann::json& s = ctx.summary();
  EXPECT_EQ(s["output"], d / "c.h5");
  EXPECT_EQ(s["steps"], 100);
  EXPECT_EQ(s["settings"]["controller"], "multiscale");
  // What the tool computed from the same options (the golden file) is what the library did.
  const h5::File golden = h5::File::open(kGolden), got = h5::File::open(d / "c.h5");
  const Eigen::VectorXd want = golden.read_vector("/cover/epsilon"), have = got.read_vector("/cover/epsilon");
  ASSERT_EQ(have.size(), want.size());
  EXPECT_LT((have - want).cwiseAbs().maxCoeff(), 1e-12 * want.maxCoeff());
  EXPECT_DOUBLE_EQ(s["epsilon"].get<double>(), have[have.size() - 1]);
  // The context's provenance, not a command line's, is what the file records.
  const std::vector<std::string> history = io::read_history(got);
  ASSERT_FALSE(history.empty());
  EXPECT_EQ(history.back(), "recorded run of tec-cover");
  EXPECT_EQ(got.attr_string("/", "parameters").value_or(""), ctx.provenance());
}

TEST(Commands, CoverErrorsReachTheCallerAndLeaveNoOutput) {
  TempDir d;
  RecordingContext ctx;
  commands::CoverCommand c = golden_case(d / "c.h5");
  c.start = {"0,0,5"};  // 5 m from a 10 cm bowl
  expect_error([&] { commands::run_cover_command(c, ctx, none_given); }, Exit::data, "start 0 lies", "from the surface");
  EXPECT_TRUE(d.files().empty());
  c = golden_case(d / "c.h5");
  c.preset = "fast";
  expect_error([&] { commands::run_cover_command(c, ctx, none_given); }, Exit::usage, "--preset must be default");
  EXPECT_TRUE(d.files().empty());
}

TEST(Commands, EigsSummaryIsTheSolversOwnReport) {
  TempDir d;
  RecordingContext ctx;
  commands::EigsCommand c;
  c.input = std::string(TEC_TESTDATA) + "/golden/laplace_bowl.h5";
  c.output = d / "e.h5";
  c.o.k = 12;
  commands::run_eigs_command(c, ctx);
  const h5::File f = h5::File::open(d / "e.h5");
  const Eigen::VectorXd values = f.read_vector("/eigs/values");
  ASSERT_EQ(values.size(), 12);
  EXPECT_EQ(ctx.summary()["k"], 12);
  EXPECT_EQ(ctx.summary()["zero_eigenvalues"], 1);
  EXPECT_DOUBLE_EQ(ctx.summary()["largest_eigenvalue"].get<double>(), values[11]);
  EXPECT_EQ(ctx.marks, (std::vector<std::string>{"read", "eigs", "write"}));
}

TEST(Threads, BusyCoresAreTheOtherRunningTasksAtMostTheLoad) {
  using tec::cli::busy_from_load;
  EXPECT_EQ(busy_from_load(3, 0.3, 2, 2), 0);  // a quiet machine: tools starting alongside do not count
  EXPECT_EQ(busy_from_load(1, 1.8, 2, 2), 0);  // only this process runs
  EXPECT_EQ(busy_from_load(2, 1.1, 2, 2), 1);  // one other task, a load of one
  EXPECT_EQ(busy_from_load(5, 0.9, 2, 2), 1);  // four others seen at once, but a minute's load of 0.9
  EXPECT_GE(busy_from_load(9, 8.0, 2, 2), 2);  // every core taken (the default then runs one thread)
  EXPECT_EQ(busy_from_load(9, 8.0, 4, 16), 2);  // a 4-core share of a 16-core machine: its share of the load
}

// The samples of /proc/loadavg's running count: a busy loop shows at every one, a task passing
// by (the tool before in a pipeline, make, a kernel worker) at one or two; the max of them
// made a quiet machine look busy in 4 runs of 5.
TEST(Threads, ATaskSeenInFewSamplesIsNotBusy) {
  using tec::cli::running_in_most;
  EXPECT_EQ(running_in_most({1, 2, 1, 1, 3}), 1);  // two passing tasks, at two samples
  EXPECT_EQ(running_in_most({2, 2, 3, 2, 2}), 2);  // a busy loop at every sample (one more once)
  EXPECT_EQ(running_in_most({2, 1, 2, 1, 2}), 2);  // a twin job running in three of five
  EXPECT_EQ(running_in_most({1, 2, 2, 1, 1}), 1);  // ... in two of five
  EXPECT_EQ(running_in_most({4}), 4);
  EXPECT_EQ(tec::cli::busy_from_load(running_in_most({1, 3, 1, 2, 1}), 1.6, 2, 2), 0);  // right after a 2-thread tool
}

TEST(Threads, TheEnvironmentWinsOverTheLoad) {
  ::setenv("OMP_NUM_THREADS", "3", 1);
  ::setenv("SLURM_CPUS_PER_TASK", "5", 1);
  tec::cli::ThreadChoice c = tec::cli::default_thread_choice();
  EXPECT_EQ(c.threads, 3);
  EXPECT_EQ(c.source, "OMP_NUM_THREADS");
  ::unsetenv("OMP_NUM_THREADS");
  c = tec::cli::default_thread_choice();
  EXPECT_EQ(c.threads, 5);
  EXPECT_EQ(c.source, "SLURM_CPUS_PER_TASK");
  ::unsetenv("SLURM_CPUS_PER_TASK");
  c = tec::cli::default_thread_choice();
  EXPECT_GE(c.threads, 1);
  EXPECT_TRUE(c.source == "all cores" || c.source.rfind("free cores", 0) == 0) << c.source;
}
