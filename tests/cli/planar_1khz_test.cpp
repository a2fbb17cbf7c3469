// The provided scenario planar_1khz: the planar study at 1 kHz with the Kalman estimator. One cell of its
// grid (noise 1e-5 m, learning rate 0.05 per tick, seed 1): GP+CONST at most half of CONST's error, while
// the same cell with the paper's finite differences (everything else equal) gains far less from the GP.

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "diagrams/cli/embedded_scenarios.h"
#include "diagrams/planar/planar_scenario.h"
#include "tests/cli/planar_file_loading.h"

namespace idlearn {
namespace {

/// The base config of planar_1khz with `overrides`.
PlanarConfig Planar1kHz(const std::vector<std::string>& overrides) {
  const EmbeddedScenario* scenario = FindEmbeddedScenario("planar_1khz");
  EXPECT_NE(scenario, nullptr);
  return testing::LoadPlanar(scenario->yaml, "planar_1khz.yaml", overrides).base;
}

double Ratio(const std::vector<std::string>& overrides) {
  std::vector<std::string> with_const = overrides, with_gp = overrides;
  with_const.push_back("variant=CONST");
  with_gp.push_back("variant=GP+CONST");
  const PlanarRunResult constant = PlanarScenario(Planar1kHz(with_const)).Run();
  const PlanarRunResult gp = PlanarScenario(Planar1kHz(with_gp)).Run();
  EXPECT_TRUE(constant.status.ok() && gp.status.ok());
  std::printf("%s: CONST %.6g m, GP+CONST %.6g m, ratio %.3f\n",
              overrides.empty() ? "planar_1khz" : overrides[0].c_str(), constant.tracking_error_position,
              gp.tracking_error_position, gp.tracking_error_position / constant.tracking_error_position);
  return gp.tracking_error_position / constant.tracking_error_position;
}

TEST(Planar1kHzTest, IsThePlanarStudyAtOneKilohertzWithTheKalmanEstimator) {
  const PlanarConfig config = Planar1kHz({});
  EXPECT_EQ(config.control_period_sec, 0.001);
  EXPECT_EQ(config.estimator.kind, MotionEstimatorChoice::Kind::kKalman);
  EXPECT_EQ(config.gp.prediction_smoothing, 0.02);
  EXPECT_EQ(config.learning_rate, 0.05);
}

TEST(Planar1kHzTest, TheGpHalvesTheErrorWhereWithFiniteDifferencesItDoesMuchLess) {
  const std::vector<std::string> cell = {"noise_std=1e-5", "learning_rate=0.05", "seed=1"};
  const double robust = Ratio(cell);
  std::vector<std::string> paper_estimator = cell;
  paper_estimator.insert(paper_estimator.begin(), "estimator.kind=finite_difference");
  const double finite_differences = Ratio(paper_estimator);
  EXPECT_LE(robust, 0.5);
  EXPECT_GT(finite_differences, 1.5 * robust);
}

}  // namespace
}  // namespace idlearn
