// `idlearn bench-tick`: one JSON line with the controller tick's timing and allocations (no timing assertion).

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "tests/cli/idlearn_program_fixture.h"

namespace idlearn::testing {
namespace {

class BenchTickCommandTest : public IdlearnProgramTest {
 protected:
  /// The single JSON line the command printed.
  static nlohmann::json ParseLine(const std::string& out) {
    EXPECT_EQ(out.find('\n'), out.size() - 1) << "expected one line, got:\n" << out;
    return nlohmann::json::parse(out);
  }
};

TEST_F(BenchTickCommandTest, KukaGpConstPrintsOneJsonLineWithEveryFieldAndNoAllocations) {
  const Invocation run = Invoke({"bench-tick", "kuka_single", "--ticks", "300"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json json = ParseLine(run.out);
  for (const char* field : {"median_us", "p99_us", "p999_us", "max_us", "allocations_per_tick", "ticks", "window_size",
                            "joints", "mode", "plant_integration_median_us", "build_optimized"}) {
    EXPECT_TRUE(json.contains(field)) << field << " missing in " << run.out;
  }
  EXPECT_EQ(json["ticks"], 300);
  EXPECT_EQ(json["joints"], 7);
  EXPECT_EQ(json["window_size"], 50);
  EXPECT_EQ(json["variant"], "GP+CONST");
  EXPECT_EQ(json["mode"], "paper");
  EXPECT_EQ(json["hyperparameter_period_ticks"], 1);
  EXPECT_EQ(json["worker_threads"], 1);
  EXPECT_EQ(json["allocations_per_tick"], 0.0);
  EXPECT_GT(json["median_us"].get<double>(), 0.0);
  EXPECT_LE(json["median_us"].get<double>(), json["p99_us"].get<double>());
  EXPECT_LE(json["p99_us"].get<double>(), json["p999_us"].get<double>());
  EXPECT_LE(json["p999_us"].get<double>(), json["max_us"].get<double>());
}

TEST_F(BenchTickCommandTest, SetOverridesReachTheDiagram) {
  const Invocation run =
      Invoke({"bench-tick", "kuka_single", "--set", "gp.window_size=30", "--set", "gp.min_points=30", "--ticks", "50"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json json = ParseLine(run.out);
  EXPECT_EQ(json["window_size"], 30);
  EXPECT_EQ(json["warm_up_ticks"], 130);
}

TEST_F(BenchTickCommandTest, AmortisedModeAndWorkerThreadsFromTheGpKeys) {
  const Invocation run = Invoke({"bench-tick", "kuka_single", "--set", "gp.hyperparameter_period_ticks=7", "--set",
                                 "gp.worker_threads=2", "--ticks", "200"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json json = ParseLine(run.out);
  EXPECT_EQ(json["mode"], "amortised");
  EXPECT_EQ(json["hyperparameter_period_ticks"], 7);
  EXPECT_EQ(json["worker_threads"], 2);
  EXPECT_EQ(json["allocations_per_tick"], 0.0);
}

TEST_F(BenchTickCommandTest, RunsPastTheScenarioDuration) {
  // 0.2 s of scenario, 0.5 s of ticks: the diagram goes on (the policy holds its last goal).
  const Invocation run = Invoke({"bench-tick", "kuka_single", "--set", "duration_sec=0.2", "--ticks", "350"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json json = ParseLine(run.out);
  EXPECT_EQ(json["ticks"], 350);
  EXPECT_NEAR(json["simulated_sec"].get<double>(), 0.5, 1e-9);  // 150 warm-up + 350 timed ticks at 1 ms
}

TEST_F(BenchTickCommandTest, PlanarScenarioAndVariantWithoutGp) {
  const Invocation planar = Invoke({"bench-tick", "planar_single", "--ticks", "100"});
  ASSERT_EQ(planar.exit_code, 0) << planar.err;
  const nlohmann::json json = ParseLine(planar.out);
  EXPECT_EQ(json["kind"], "planar");
  EXPECT_EQ(json["joints"], 2);
  EXPECT_EQ(json["allocations_per_tick"], 0.0);

  const Invocation none = Invoke({"bench-tick", "kuka_single", "--set", "variant=NONE", "--ticks", "20"});
  ASSERT_EQ(none.exit_code, 0) << none.err;
  const nlohmann::json no_gp = ParseLine(none.out);
  EXPECT_EQ(no_gp["mode"], "no_gp");
  EXPECT_TRUE(no_gp["window_size"].is_null());
}

TEST_F(BenchTickCommandTest, TicksOutOfRangeIsAUsageError) {
  for (const char* ticks : {"0", "-5", "10000001", "many"}) {
    const Invocation run = Invoke({"bench-tick", "kuka_single", "--ticks", ticks});
    EXPECT_EQ(run.exit_code, 2) << ticks;
    EXPECT_NE(run.err.find("--ticks"), std::string::npos) << run.err;
    EXPECT_TRUE(run.out.empty()) << run.out;
  }
  const Invocation zero = Invoke({"bench-tick", "kuka_single", "--ticks", "0"});
  EXPECT_NE(zero.err.find("10000000"), std::string::npos) << zero.err;
}

TEST_F(BenchTickCommandTest, OtherKindsAndUnknownScenariosAreRefused) {
  const Invocation fit = Invoke({"bench-tick", "kuka_fit", "--ticks", "10"});
  EXPECT_EQ(fit.exit_code, 2);
  EXPECT_NE(fit.err.find("kuka or planar"), std::string::npos) << fit.err;
  const Invocation unknown = Invoke({"bench-tick", "no_such_scenario", "--ticks", "10"});
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("no_such_scenario"), std::string::npos) << unknown.err;
}

}  // namespace
}  // namespace idlearn::testing
