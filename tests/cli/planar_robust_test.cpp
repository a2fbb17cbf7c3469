// The provided scenario planar_robust: Table I's grid with the Kalman estimator, a 10-point GP window,
// kappa 0.15 and the GP input weights (q 3, qdd 0.3). One cell of its grid (noise 1e-3 m, learning rate
// 0.5, seed 1), where the paper's method gains nothing from the GP: GP+CONST at most 0.66 of CONST's
// error, and CONST itself below planar_table1's CONST in the same cell.

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "diagrams/cli/embedded_scenarios.h"
#include "diagrams/planar/planar_scenario.h"
#include "tests/cli/planar_file_loading.h"

namespace idlearn {
namespace {

/// The base config of the embedded scenario `name` with `overrides`.
PlanarConfig Embedded(const std::string& name, const std::vector<std::string>& overrides) {
  const EmbeddedScenario* scenario = FindEmbeddedScenario(name);
  EXPECT_NE(scenario, nullptr) << name;
  return testing::LoadPlanar(scenario->yaml, name + ".yaml", overrides).base;
}

struct Cell {
  double constant = 0.0;  // CONST's mean position error [m]
  double gp = 0.0;        // GP+CONST's
  double ratio() const { return gp / constant; }
};

Cell RunCell(const std::string& name, const std::vector<std::string>& overrides) {
  std::vector<std::string> with_const = overrides, with_gp = overrides;
  with_const.push_back("variant=CONST");
  with_gp.push_back("variant=GP+CONST");
  const PlanarRunResult constant = PlanarScenario(Embedded(name, with_const)).Run();
  const PlanarRunResult gp = PlanarScenario(Embedded(name, with_gp)).Run();
  EXPECT_TRUE(constant.status.ok() && gp.status.ok());
  const Cell cell{constant.tracking_error_position, gp.tracking_error_position};
  std::printf("%s: CONST %.6g m, GP+CONST %.6g m, ratio %.3f\n", name.c_str(), cell.constant, cell.gp, cell.ratio());
  return cell;
}

TEST(PlanarRobustTest, IsTableOnesGridWithTheRobustOptionsOn) {
  const PlanarConfig config = Embedded("planar_robust", {});
  EXPECT_EQ(config.control_period_sec, 0.01);
  EXPECT_EQ(config.estimator.kind, MotionEstimatorChoice::Kind::kKalman);
  EXPECT_EQ(config.gp.window_size, 10);
  EXPECT_EQ(config.gp.min_points, 10);
  EXPECT_EQ(config.gp.prediction_smoothing, 0.15);
  EXPECT_EQ(config.gp.input_weights.q, 3.0);
  EXPECT_EQ(config.gp.input_weights.qdot, 1.0);
  EXPECT_EQ(config.gp.input_weights.qdd, 0.3);
  const PlanarConfig paper = Embedded("planar_table1", {});  // the paper's method: every option off
  EXPECT_EQ(paper.estimator.kind, MotionEstimatorChoice::Kind::kFiniteDifference);
  EXPECT_EQ(paper.gp.input_weights.q, 1.0);
  EXPECT_EQ(paper.gp.input_weights.qdd, 1.0);
}

TEST(PlanarRobustTest, AtNoiseOneMillimetreTheGpHelpsWhereThePapersMethodGainsNothing) {
  const std::vector<std::string> cell = {"noise_std=1e-3", "learning_rate=0.5", "seed=1"};
  const Cell robust = RunCell("planar_robust", cell);
  const Cell paper = RunCell("planar_table1", cell);
  EXPECT_LE(robust.ratio(), 0.66);
  EXPECT_GT(paper.ratio(), 0.9);
  EXPECT_LT(robust.constant, paper.constant);
}

}  // namespace
}  // namespace idlearn
