// The learning_rate_schedule.* keys of the planar and KUKA scenario files: values reach the config, the
// schedule is off by default and off changes nothing, and bad values are refused at load (exit 2) naming the
// key and the allowed range.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "diagrams/cli/kuka_command.h"
#include "diagrams/cli/scenario_document.h"
#include "diagrams/cli/scenario_file.h"
#include "diagrams/config_error.h"
#include "diagrams/kuka/kuka_config_schema.h"
#include "diagrams/kuka/kuka_scenario.h"
#include "diagrams/planar/planar_scenario.h"
#include "tests/cli/idlearn_program_fixture.h"
#include "tests/cli/planar_file_loading.h"
#include "tests/error_message_assertions.h"

namespace idlearn {
namespace {

PlanarConfig FirstPlanarRun(const std::vector<std::string>& overrides) {
  return testing::PlanarRuns(testing::LoadPlanar("scenario: planar\n", "test.yaml", overrides)).at(0);
}

KukaConfig FirstKukaRun(const std::vector<std::string>& overrides) {
  const KukaScenarioFile file =
      LoadKukaScenarioFile(ReadScenarioDocument("scenario: kuka\n", "k.yaml", overrides), "k.yaml");
  return ExpandSweep(KukaConfigSchema(), file).at(0);
}

TEST(LearningRateScheduleKeysTest, ValuesReachTheConfigAndTheScheduleIsOffByDefault) {
  const PlanarConfig planar = FirstPlanarRun({});
  EXPECT_FALSE(planar.learning_rate_schedule.enabled);
  EXPECT_EQ(planar.learning_rate_schedule.params.min, 0.1);  // Table I's grid of rates
  EXPECT_EQ(planar.learning_rate_schedule.params.max, 0.9);
  const KukaConfig kuka = FirstKukaRun({});
  EXPECT_FALSE(kuka.learning_rate_schedule.enabled);
  EXPECT_EQ(kuka.learning_rate_schedule.params.min, 0.01);  // Tables II/III's grid of rates
  EXPECT_EQ(kuka.learning_rate_schedule.params.max, 0.2);
  const PlanarConfig set = FirstPlanarRun(
      {"learning_rate_schedule.enabled=true", "learning_rate_schedule.min=0.2", "learning_rate_schedule.max=0.7",
       "learning_rate_schedule.fall_time_sec=2", "learning_rate_schedule.fast_time_sec=0.1",
       "learning_rate_schedule.slow_time_sec=3", "learning_rate_schedule.rise_ratio=6",
       "learning_rate_schedule.variance_threshold=0.25", "learning_rate_schedule.initial=0.3"});
  const LearningRateSchedule::Params& p = set.learning_rate_schedule.params;
  EXPECT_TRUE(set.learning_rate_schedule.enabled);
  EXPECT_EQ(p.min, 0.2);
  EXPECT_EQ(p.max, 0.7);
  EXPECT_EQ(p.fall_time_sec, 2.0);
  EXPECT_EQ(p.fast_time_sec, 0.1);
  EXPECT_EQ(p.slow_time_sec, 3.0);
  EXPECT_EQ(p.rise_ratio, 6.0);
  EXPECT_EQ(p.variance_threshold, 0.25);
  EXPECT_EQ(p.initial, 0.3);
  EXPECT_EQ(planar.learning_rate_schedule.params.initial, 0.0);  // 0: start at max
  EXPECT_EQ(FirstKukaRun({"learning_rate_schedule.enabled=true", "learning_rate_schedule.max=0.3"})
                .learning_rate_schedule.params.max,
            0.3);
}

TEST(LearningRateScheduleKeysTest, BadValuesAreRefusedNamingTheKeyAndTheRange) {
  const auto refused = [](const std::vector<std::string>& overrides,
                          std::initializer_list<testing::MessagePart> parts) {
    return testing::ThrowsWithMessage<ConfigError>([&] { FirstPlanarRun(overrides); }, parts);
  };
  EXPECT_TRUE(refused({"learning_rate_schedule.min=0"}, {"learning_rate_schedule.min", "(0, inf)"}));
  EXPECT_TRUE(refused({"learning_rate_schedule.max=-1"}, {"learning_rate_schedule.max", "(0, inf)"}));
  EXPECT_TRUE(
      refused({"learning_rate_schedule.fall_time_sec=0"}, {"learning_rate_schedule.fall_time_sec", "(0, inf)"}));
  EXPECT_TRUE(refused({"learning_rate_schedule.fast_time_sec=.inf"}, {"learning_rate_schedule.fast_time_sec"}));
  EXPECT_TRUE(refused({"learning_rate_schedule.rise_ratio=0.5"}, {"learning_rate_schedule.rise_ratio", "[1, inf)"}));
  EXPECT_TRUE(refused({"learning_rate_schedule.variance_threshold=0"},
                      {"learning_rate_schedule.variance_threshold", "(0, 1]"}));
  EXPECT_TRUE(refused({"learning_rate_schedule.variance_threshold=1.5"},
                      {"learning_rate_schedule.variance_threshold", "(0, 1]"}));
  EXPECT_TRUE(refused({"learning_rate_schedule.min=0.5", "learning_rate_schedule.max=0.2"},
                      {"learning_rate_schedule.min", "(0.5)", "<= learning_rate_schedule.max (0.2)"}));
  EXPECT_TRUE(refused({"learning_rate_schedule.fast_time_sec=2"},  // above the default slow 1 s
                      {"learning_rate_schedule.slow_time_sec", "(1)", "> learning_rate_schedule.fast_time_sec (2)"}));
  EXPECT_TRUE(refused({"learning_rate_schedule.initial=-1"}, {"learning_rate_schedule.initial", "[0, inf)"}));
  EXPECT_TRUE(refused({"learning_rate_schedule.initial=0.05"},  // below the default min 0.1
                      {"learning_rate_schedule.initial", "(0.05)",
                       "[learning_rate_schedule.min, "
                       "learning_rate_schedule.max] = [0.1, 0.9]"}));
  EXPECT_TRUE(refused({"learning_rate_schedule.initial=2"}, {"learning_rate_schedule.initial", "(2)"}));
  // Checked when off too: a sweep that turns the schedule on cannot fail in a run.
  EXPECT_TRUE(refused({"learning_rate_schedule.enabled=false", "learning_rate_schedule.min=1"},
                      {"learning_rate_schedule.min", "(1)", "learning_rate_schedule.max (0.9)"}));
  EXPECT_TRUE(testing::ThrowsWithMessage<ConfigError>(
      [] { FirstKukaRun({"learning_rate_schedule.max=0.001"}); },
      {"learning_rate_schedule.min", "(0.01)", "learning_rate_schedule.max (0.001)"}));
}

TEST(LearningRateScheduleKeysTest, OffChangesNothingAndOnChangesTheOffset) {
  PlanarConfig config = FirstPlanarRun({"duration_sec=1", "variant=GP+CONST"});
  const PlanarRunResult plain = PlanarScenario(config).Run();
  config.learning_rate_schedule.params.max = 0.7;  // every schedule key but enabled is ignored when off
  config.learning_rate_schedule.params.fall_time_sec = 0.1;
  const PlanarRunResult off = PlanarScenario(config).Run();
  EXPECT_EQ(off.tracking_error_position, plain.tracking_error_position);
  EXPECT_EQ(off.mean_abs_offset, plain.mean_abs_offset);
  EXPECT_EQ(off.mean_abs_gp_feedforward, plain.mean_abs_gp_feedforward);
  config.learning_rate_schedule.enabled = true;
  const PlanarRunResult on = PlanarScenario(config).Run();
  ASSERT_TRUE(on.status.ok());
  EXPECT_NE(on.mean_abs_offset, plain.mean_abs_offset);
  // The schedule reads no noise: the GP is fed the same measurements and its first prediction (after the
  // window fills at 0.5 s) differs only through the changed offset.
  EXPECT_GT(on.mean_abs_gp_feedforward, 0.0);

  KukaConfig kuka = FirstKukaRun({"duration_sec=0.2"});
  const KukaRunResult kuka_plain = KukaScenario(kuka).Run();
  kuka.learning_rate_schedule.params.fall_time_sec = 0.01;
  const KukaRunResult kuka_off = KukaScenario(kuka).Run();
  EXPECT_EQ(kuka_off.tracking_error_acceleration, kuka_plain.tracking_error_acceleration);
  EXPECT_EQ(kuka_off.mean_abs_offset, kuka_plain.mean_abs_offset);
  kuka.learning_rate_schedule.enabled = true;
  const KukaRunResult kuka_on = KukaScenario(kuka).Run();
  ASSERT_TRUE(kuka_on.status.ok());
  EXPECT_NE(kuka_on.mean_abs_offset, kuka_plain.mean_abs_offset);
}

using LearningRateScheduleProgramTest = testing::IdlearnProgramTest;

TEST_F(LearningRateScheduleProgramTest, ABadValueExitsWithTwoAndHelpListsEveryKey) {
  const testing::Invocation bad =
      Invoke({"run", "planar_single", "--set", "learning_rate_schedule.rise_ratio=0.9", "--out", "o"});
  EXPECT_EQ(bad.exit_code, 2) << bad.err;
  EXPECT_NE(bad.err.find("learning_rate_schedule.rise_ratio"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("[1, inf)"), std::string::npos) << bad.err;
  const testing::Invocation help = Invoke({"run", "--help"});
  EXPECT_EQ(help.exit_code, 0) << help.err;
  for (const char* key : {"enabled", "min", "max", "fall_time_sec", "fast_time_sec", "slow_time_sec", "rise_ratio",
                          "variance_threshold", "initial"}) {
    EXPECT_NE(help.out.find(std::string("learning_rate_schedule.") + key), std::string::npos) << key;
  }
}

}  // namespace
}  // namespace idlearn
