// The KUKA scenario's model.dynamics key: newton_euler by default, simbody on request, a bad name refused at
// load, and the two implementations giving the same run to rounding.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "diagrams/cli/kuka_command.h"
#include "diagrams/cli/scenario_document.h"
#include "diagrams/config_error.h"
#include "diagrams/kuka/kuka_config_schema.h"
#include "diagrams/kuka/kuka_scenario.h"
#include "tests/error_message_assertions.h"

namespace idlearn {
namespace {

KukaConfig LoadKuka(const std::string& text) {
  const KukaScenarioFile file = LoadKukaScenarioFile(ReadScenarioDocument(text, "k.yaml", {}), "k.yaml");
  return ExpandSweep(KukaConfigSchema(), file).at(0);
}

TEST(ModelDynamicsKeyTest, NewtonEulerByDefaultSimbodyOnRequestAndBadNamesRefused) {
  EXPECT_EQ(LoadKuka("scenario: kuka\n").model_dynamics, ModelDynamics::kNewtonEuler);
  EXPECT_EQ(LoadKuka("scenario: kuka\nmodel:\n  dynamics: simbody\n").model_dynamics, ModelDynamics::kSimbody);
  EXPECT_TRUE(testing::ThrowsWithMessage<ConfigError>([] { LoadKuka("scenario: kuka\nmodel:\n  dynamics: rnea\n"); },
                                                      {"model.dynamics", "'rnea'", "newton_euler, simbody"}));
  EXPECT_EQ(ParseModelDynamics(ModelDynamicsName(ModelDynamics::kSimbody)), ModelDynamics::kSimbody);
  EXPECT_EQ(ParseModelDynamics(ModelDynamicsName(ModelDynamics::kNewtonEuler)), ModelDynamics::kNewtonEuler);
}

TEST(ModelDynamicsKeyTest, BothImplementationsGiveTheSameRunToRounding) {
  KukaConfig config = LoadKuka("scenario: kuka\nduration_sec: 1.0\nvariant: GP+CONST\n");
  const KukaRunResult newton_euler = KukaScenario(config).Run();
  config.model_dynamics = ModelDynamics::kSimbody;
  const KukaRunResult simbody = KukaScenario(config).Run();
  ASSERT_TRUE(newton_euler.status.ok());
  ASSERT_TRUE(simbody.status.ok());
  // The torques differ by about 1e-15 relative; a second of closed loop with online learning carries that
  // on, but far below the metrics' own digits.
  EXPECT_NEAR(newton_euler.tracking_error_acceleration, simbody.tracking_error_acceleration,
              1e-6 * simbody.tracking_error_acceleration);
  EXPECT_NEAR(newton_euler.tracking_error_position, simbody.tracking_error_position,
              1e-6 * simbody.tracking_error_position);
  EXPECT_NE(newton_euler.tracking_error_acceleration, 0.0);
}

}  // namespace
}  // namespace idlearn
