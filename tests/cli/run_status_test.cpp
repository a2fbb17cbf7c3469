// Runs that diverge or fail inside a sweep: the other runs are kept, every record has its status, the exit
// code says that some runs did not finish, and `idlearn merge` keeps the status.

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "diagrams/cli/planar_command.h"
#include "diagrams/cli/sweep_command.h"
#include "diagrams/cli/unfinished_runs.h"
#include "diagrams/kuka/kuka_scenario.h"
#include "diagrams/planar/planar_config_schema.h"
#include "diagrams/planar/planar_scenario.h"
#include "tests/cli/idlearn_program_fixture.h"
#include "tests/cli/planar_file_loading.h"

namespace idlearn {
namespace {

using ::idlearn::testing::Invocation;
using ::idlearn::testing::ReadFile;
namespace fs = std::filesystem;

class RunStatusTest : public ::idlearn::testing::IdlearnProgramTest {
 protected:
  nlohmann::json Summary(const fs::path& folder) { return nlohmann::json::parse(ReadFile(folder / "summary.json")); }
};

TEST_F(RunStatusTest, ADivergingRunIsMarkedAndTheGoodRunOfTheSweepIsKept) {
  const fs::path out = scratch_ / "lr";
  const Invocation r = Invoke({"run", "planar_single", "--set", "duration_sec=1", "--set", "log_csv=false", "--set",
                               "sweep.learning_rate=[0.1,1e6]", "--quiet", "--out", out.string()});
  ASSERT_EQ(r.exit_code, kExitRunsDidNotFinish) << r.err;
  const nlohmann::json runs = Summary(out).at("runs");
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].at("status"), "ok");
  EXPECT_FALSE(runs[0].contains("status_reason"));
  EXPECT_TRUE(std::isfinite(runs[0].at("tracking_error_position").get<double>()));
  EXPECT_EQ(runs[1].at("status"), "diverged") << runs[1].dump();
  EXPECT_GT(runs[1].at("status_tick").get<std::int64_t>(), 0);
  EXPECT_LT(runs[1].at("status_tick").get<std::int64_t>(), 100);
  EXPECT_NEAR(runs[1].at("status_time_sec").get<double>(), 0.01 * runs[1].at("status_tick").get<double>(), 1e-12);
  EXPECT_NE(runs[1].at("status_reason").get<std::string>().find("divergence.max_abs_"), std::string::npos)
      << runs[1].at("status_reason");
  const std::string table = ReadFile(out / "table.md");
  EXPECT_NE(table.find("Means over the 1 of 2 runs that finished"), std::string::npos) << table;
  EXPECT_NE(table.find("## Runs that did not finish: 1 of 2 runs"), std::string::npos) << table;
  EXPECT_NE(table.find("| 1 | learning_rate=1e+06 | diverged |"), std::string::npos) << table;
  EXPECT_NE(r.err.find("1 of 2 runs did not finish: run 1 (learning_rate=1e+06) diverged at tick"), std::string::npos)
      << r.err;
}

TEST_F(RunStatusTest, ALearningRateOfTwentyDivergesInsteadOfReportingMetres) {
  const fs::path out = scratch_ / "lr20";
  const Invocation r = Invoke({"run", "planar_single", "--set", "learning_rate=20", "--set", "log_csv=false", "--quiet",
                               "--out", out.string()});
  ASSERT_EQ(r.exit_code, kExitRunsDidNotFinish) << r.err;
  const nlohmann::json run = Summary(out).at("runs").at(0);
  EXPECT_EQ(run.at("status"), "diverged") << run.dump();
  // It stopped before its error grew past the position bound (the diverging values are not in the metrics).
  EXPECT_LT(run.at("max_abs_position_error").get<double>(), 2e3);
}

TEST_F(RunStatusTest, ACleanSweepIsAllOkWithExitCodeZero) {
  const fs::path out = scratch_ / "clean";
  // 2 s: the GP predicts once its window of 50 points has filled (0.5 s), so a shorter run is inert.
  const Invocation r = Invoke({"run", "planar_single", "--set", "duration_sec=2", "--set", "log_csv=false", "--set",
                               "sweep.seed=[1,2]", "--quiet", "--out", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json summary = Summary(out);
  for (const auto& run : summary.at("runs")) {
    EXPECT_EQ(run.at("status"), "ok");
    EXPECT_FALSE(run.contains("status_tick"));
    EXPECT_EQ(run.at("gp_no_accepted_updates"), false);
    EXPECT_EQ(run.at("gp_inert"), false);
  }
  const std::string table = ReadFile(out / "table.md");
  EXPECT_NE(table.find("Means over the 2 of 2 runs that finished"), std::string::npos);
  EXPECT_EQ(table.find("did not finish:"), std::string::npos);
  EXPECT_EQ(r.err.find("did not finish"), std::string::npos) << r.err;
}

TEST_F(RunStatusTest, MergeKeepsTheStatusOfEveryRun) {
  const std::vector<std::string> run = {"run",    "planar_single", "--set", "duration_sec=0.5",
                                        "--set",  "log_csv=false", "--set", "sweep.learning_rate=[0.1,1e6,0.2]",
                                        "--quiet"};
  for (const char* shard : {"1/2", "2/2"}) {
    std::vector<std::string> arguments = run;
    arguments.insert(arguments.end(), {"--shard", shard});
    const Invocation r = Invoke(arguments);
    EXPECT_EQ(r.exit_code, std::string(shard) == "2/2" ? kExitRunsDidNotFinish : 0) << shard << r.err;
  }
  const fs::path merged = scratch_ / "merged";
  const Invocation r = Invoke({"merge", (scratch_ / "out/planar_single/shard-1-of-2").string(),
                               (scratch_ / "out/planar_single/shard-2-of-2").string(), "--out", merged.string()});
  ASSERT_EQ(r.exit_code, kExitRunsDidNotFinish) << r.err << r.out;
  const nlohmann::json runs = Summary(merged).at("runs");
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_EQ(runs[0].at("status"), "ok");
  EXPECT_EQ(runs[1].at("status"), "diverged");
  EXPECT_TRUE(runs[1].contains("status_reason"));
  EXPECT_EQ(runs[2].at("status"), "ok");
  EXPECT_NE(ReadFile(merged / "table.md").find("## Runs that did not finish: 1 of 3 runs"), std::string::npos);
}

TEST(RunStatusSweepTest, ARunThatThrowsIsFailedWithItsMessageAndTheOthersAreKept) {
  const PlanarScenarioFile file = ::idlearn::testing::LoadPlanar(
      "name: t\nscenario: planar\nduration_sec: 0.2\nsweep:\n  learning_rate: [0.1, 0.2, 0.3]\n", "t.yaml");
  RunOptions options;
  options.quiet = true;
  options.threads = 2;
  const SweepResults<PlanarRunResult> results = RunScenarioSweep<PlanarRunResult>(
      PlanarConfigSchema(), file, options, [](const PlanarConfig& config, std::size_t index) {
        if (index == 1) throw std::runtime_error("ARKODE: ARK_TOO_MUCH_WORK at t = 0.1");
        return PlanarScenario(config).Run();
      });
  ASSERT_EQ(results.runs.size(), 3u);
  EXPECT_TRUE(results.runs[0].status.ok());
  EXPECT_EQ(results.runs[1].status.name(), "failed");
  EXPECT_EQ(results.runs[1].status.reason, "ARKODE: ARK_TOO_MUCH_WORK at t = 0.1");
  EXPECT_EQ(results.runs[1].config.learning_rate, 0.2);
  EXPECT_TRUE(results.runs[2].status.ok());
  EXPECT_EQ(results.runs[2].ticks, 20);
  EXPECT_EQ(SweepExitCode(results), kExitRunsDidNotFinish);
  const std::string section = UnfinishedRunsMarkdown(PlanarConfigSchema(), file.sweep, results);
  EXPECT_NE(section.find("| 1 | learning_rate=0.2 | failed | 0 | 0 | ARKODE: ARK_TOO_MUCH_WORK at t = 0.1 |"),
            std::string::npos)
      << section;
}

TEST(RunStatusSweepTest, AnIntegratorThatGivesUpInsideARunMarksItFailedAtItsTick) {
  // Bounds too wide to stop the run: the offset of eta = 100 drives the arm until the integrator gives up.
  KukaConfig config;
  config.duration_sec = 0.05;
  config.variant = ControllerVariant::kConst;
  config.learning_rate = 100.0;
  config.divergence.max_abs_position = config.divergence.max_abs_velocity = config.divergence.max_abs_torque = 1e308;
  const KukaRunResult result = KukaScenario(config).Run();
  EXPECT_EQ(result.status.name(), "failed");
  EXPECT_GT(result.status.tick, 0);
  EXPECT_LT(result.status.tick, 50);
  EXPECT_NEAR(result.status.time_sec, 0.001 * static_cast<double>(result.status.tick), 1e-12);
  EXPECT_NE(result.status.reason.find("ARK_TOO_MUCH_WORK"), std::string::npos) << result.status.reason;
}

}  // namespace
}  // namespace idlearn
