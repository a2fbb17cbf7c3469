// scripts/slurm_sweep.sh on a private one-node Slurm cluster (tests/cli/slurm_one_node_cluster.sh):
// the job array runs the shards, the dependent job merges them, and the merge equals the unsharded run.
// Skipped, saying why, only where the cluster's daemons cannot start (no Slurm or munge installed, not root).

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include "tests/cli/idlearn_program_fixture.h"
#include "tests/cli/wall_time_free_outputs.h"

namespace idlearn {
namespace {

namespace fs = std::filesystem;
using testing::Invocation;
using testing::ReadFile;

class SlurmSweepTest : public testing::IdlearnProgramTest {
 protected:
  void SetUp() override {
    IdlearnProgramTest::SetUp();
    cluster_ = scratch_ / "cluster";
    script_ = fs::path(IDLEARN_SOURCE_DIR) / "tests" / "cli" / "slurm_one_node_cluster.sh";
    const fs::path reason = scratch_ / "cluster_start.txt";
    const std::string start =
        "bash '" + script_.string() + "' start '" + cluster_.string() + "' >/dev/null 2>'" + reason.string() + "'";
    const int status = std::system(start.c_str());
    started_ = true;
    if (WIFEXITED(status) && WEXITSTATUS(status) == 3) GTEST_SKIP() << ReadFile(reason);
    ASSERT_EQ(status, 0) << ReadFile(reason);
  }
  void TearDown() override {
    if (started_) std::system(("bash '" + script_.string() + "' stop '" + cluster_.string() + "'").c_str());
    IdlearnProgramTest::TearDown();
  }
  /// Runs `command` from the scratch directory with the cluster's SLURM_CONF; its exit code.
  int Shell(const std::string& command) {
    const std::string line = "cd '" + scratch_.string() + "' && export SLURM_CONF='" +
                             (cluster_ / "slurm.conf").string() + "' && { " + command + "; } >>'" +
                             (scratch_ / "shell.txt").string() + "' 2>&1";
    return WEXITSTATUS(std::system(line.c_str()));
  }

  fs::path cluster_, script_;
  bool started_ = false;
};

TEST_F(SlurmSweepTest, JobArrayRunsTheShardsAndTheDependentJobMergesThem) {
  const std::string sweep = "--set duration_sec=0.2 --set 'sweep.seed=[1,2,3]' --set log_csv=true";
  ASSERT_EQ(Shell("'" + binary_.string() + "' run planar_single " + sweep + " --quiet --out whole"), 0)
      << ReadFile(scratch_ / "shell.txt");
  const fs::path out = scratch_ / "sweep";
  const fs::path script = fs::path(IDLEARN_SOURCE_DIR) / "scripts" / "slurm_sweep.sh";
  ASSERT_EQ(Shell("IDLEARN='" + binary_.string() + "' IDLEARN_SWEEP_OUT='" + out.string() + "' bash '" +
                  script.string() + "' planar_single 2 " + sweep),
            0)
      << ReadFile(scratch_ / "shell.txt");
  // Wait until the queue is empty (the merge job ends last), at most 120 s.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (std::chrono::steady_clock::now() < deadline) {
    if (Shell("queue=$(squeue -h) && test -z \"$queue\"") == 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  ASSERT_TRUE(fs::exists(out / "summary.json"))
      << ReadFile(scratch_ / "shell.txt") << ReadFile(out / "slurm-merge.out") << ReadFile(out / "slurm-shard-1.out");
  for (const char* shard : {"shard-1-of-2", "shard-2-of-2"}) EXPECT_TRUE(fs::exists(out / shard / "summary.json"));
  EXPECT_NE(ReadFile(out / "slurm-merge.out").find("Merged 2 shards (3 runs)"), std::string::npos)
      << ReadFile(out / "slurm-merge.out");
  EXPECT_EQ(testing::SummaryWithoutWallTimes(out).dump(2),
            testing::SummaryWithoutWallTimes(scratch_ / "whole").dump(2));
  EXPECT_EQ(ReadFile(out / "table.md"), ReadFile(scratch_ / "whole" / "table.md"));
  EXPECT_TRUE(fs::exists(out / "run0002_GP_CONST_lr0.1_noise0.0001_seed3.csv"));
}

using SlurmScriptTest = testing::IdlearnProgramTest;

TEST_F(SlurmScriptTest, RefusesABadShardCountAndOutInTheExtraArguments) {
  const std::string script = "cd '" + scratch_.string() + "' && bash '" +
                             (fs::path(IDLEARN_SOURCE_DIR) / "scripts" / "slurm_sweep.sh").string() + "' ";
  const std::string log = " >>'" + (scratch_ / "log.txt").string() + "' 2>&1";
  for (const char* arguments : {"planar_single 0", "planar_single two", "planar_single 2 --out elsewhere",
                                "planar_single 2 --shard=1/2", "planar_single"}) {
    const int status = std::system((script + arguments + log).c_str());
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << arguments << ": " << ReadFile(scratch_ / "log.txt");
  }
  const std::string messages = ReadFile(scratch_ / "log.txt");
  EXPECT_NE(messages.find("N 'two' is not an integer >= 1"), std::string::npos) << messages;
  EXPECT_NE(messages.find("'--out' is set by this script"), std::string::npos) << messages;
  EXPECT_FALSE(fs::exists(scratch_ / "out"));
}

}  // namespace
}  // namespace idlearn
