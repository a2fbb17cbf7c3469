// The estimator.* keys of the planar and KUKA scenario files: values reach the config, the defaults are the
// paper's finite differences, and bad values are refused at load naming the key and the allowed range.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "diagrams/cli/kuka_command.h"
#include "diagrams/cli/scenario_document.h"
#include "diagrams/cli/scenario_file.h"
#include "diagrams/config_error.h"
#include "diagrams/kuka/kuka_config_schema.h"
#include "diagrams/motion_estimator_choice.h"
#include "tests/cli/planar_file_loading.h"
#include "tests/error_message_assertions.h"

namespace idlearn {
namespace {

using Kind = MotionEstimatorChoice::Kind;

PlanarConfig FirstPlanarRun(const std::vector<std::string>& overrides) {
  return testing::PlanarRuns(testing::LoadPlanar("scenario: planar\n", "test.yaml", overrides)).at(0);
}

TEST(MotionEstimatorKeysTest, PlanarValuesReachTheConfigAndTheDefaultIsThePapers) {
  EXPECT_EQ(FirstPlanarRun({}).estimator.kind, Kind::kFiniteDifference);
  const PlanarConfig sg =
      FirstPlanarRun({"estimator.kind=savitzky_golay", "estimator.window_size=21", "estimator.polynomial_order=3"});
  EXPECT_EQ(sg.estimator.kind, Kind::kSavitzkyGolay);
  EXPECT_EQ(sg.estimator.window_size, 21);
  EXPECT_EQ(sg.estimator.polynomial_order, 3);
  const PlanarConfig kalman =
      FirstPlanarRun({"estimator.kind=kalman", "estimator.measurement_std=2e-5", "estimator.jerk_psd=50"});
  EXPECT_EQ(kalman.estimator.kind, Kind::kKalman);
  EXPECT_EQ(kalman.estimator.measurement_std, 2e-5);
  EXPECT_EQ(kalman.estimator.jerk_psd, 50.0);
}

TEST(MotionEstimatorKeysTest, KukaFilesTakeTheKeysToo) {
  const KukaScenarioFile file = LoadKukaScenarioFile(
      ReadScenarioDocument("scenario: kuka\nestimator:\n  kind: kalman\n  jerk_psd: 7\n", "k.yaml", {}), "k.yaml");
  const KukaConfig config = ExpandSweep(KukaConfigSchema(), file).at(0);
  EXPECT_EQ(config.estimator.kind, Kind::kKalman);
  EXPECT_EQ(config.estimator.jerk_psd, 7.0);
}

TEST(MotionEstimatorKeysTest, BadValuesAreRefusedNamingTheKeyAndTheRange) {
  const auto refused = [](const std::vector<std::string>& overrides,
                          std::initializer_list<testing::MessagePart> parts) {
    return testing::ThrowsWithMessage<ConfigError>([&] { FirstPlanarRun(overrides); }, parts);
  };
  EXPECT_TRUE(refused({"estimator.kind=sg"}, {"estimator.kind", "'sg'", "finite_difference, savitzky_golay, kalman"}));
  EXPECT_TRUE(refused({"estimator.window_size=2"}, {"estimator.window_size", "[3, 200]"}));
  EXPECT_TRUE(refused({"estimator.window_size=201"}, {"estimator.window_size", "[3, 200]"}));
  EXPECT_TRUE(refused({"estimator.polynomial_order=1"}, {"estimator.polynomial_order", "[2, 199]"}));
  EXPECT_TRUE(refused({"estimator.measurement_std=0"}, {"estimator.measurement_std", "(0, inf)"}));
  EXPECT_TRUE(refused({"estimator.jerk_psd=.inf"}, {"estimator.jerk_psd"}));
  EXPECT_TRUE(refused({"estimator.kind=savitzky_golay", "estimator.window_size=5", "estimator.polynomial_order=5"},
                      {"estimator.polynomial_order", "(5)", "below estimator.window_size (5)"}));
  // A Kalman filter whose noise ratio has no finite Riccati solution is refused at load, not in the run.
  EXPECT_TRUE(refused({"estimator.kind=kalman", "estimator.measurement_std=1e-300"},
                      {"estimator.*", "estimator.kind kalman", "control_period_sec 0.01", "measurement_std"}));
  // The order only has to be below the window for the filter that uses it.
  EXPECT_EQ(FirstPlanarRun({"estimator.window_size=5", "estimator.polynomial_order=5"}).estimator.kind,
            Kind::kFiniteDifference);
}

}  // namespace
}  // namespace idlearn
