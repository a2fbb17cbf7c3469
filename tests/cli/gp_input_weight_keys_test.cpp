// The gp.input_weight.* keys of the planar and KUKA scenario files: values reach the GP's parameters, the
// weights are 1 (the paper's GP) by default, and bad values are refused at load (exit 2) naming the key and
// the allowed range.

#include <gtest/gtest.h>

#include <initializer_list>
#include <string>
#include <vector>

#include "diagrams/cli/kuka_command.h"
#include "diagrams/cli/scenario_document.h"
#include "diagrams/cli/scenario_file.h"
#include "diagrams/config_error.h"
#include "diagrams/planar/planar_scenario.h"
#include "tests/cli/gp_params_loading.h"
#include "tests/cli/idlearn_program_fixture.h"
#include "tests/cli/planar_file_loading.h"
#include "tests/error_message_assertions.h"

namespace idlearn {
namespace {

using testing::KukaGp;
using testing::PlanarGp;

TEST(GpInputWeightKeysTest, ValuesReachTheGpAndTheDefaultIsThePapersGp) {
  const GaussianProcessErrorModel::InputWeights planar = PlanarGp({}).input_weights;
  EXPECT_EQ(planar.q, 1.0);
  EXPECT_EQ(planar.qdot, 1.0);
  EXPECT_EQ(planar.qdd, 1.0);
  const GaussianProcessErrorModel::InputWeights kuka = KukaGp({}).input_weights;
  EXPECT_EQ(kuka.q, 1.0);
  EXPECT_EQ(kuka.qdot, 1.0);
  EXPECT_EQ(kuka.qdd, 1.0);
  const GaussianProcessErrorModel::InputWeights set =
      PlanarGp({"gp.input_weight.q=2", "gp.input_weight.qdot=0.5", "gp.input_weight.qdd=1e-3"}).input_weights;
  EXPECT_EQ(set.q, 2.0);
  EXPECT_EQ(set.qdot, 0.5);
  EXPECT_EQ(set.qdd, 1e-3);
  EXPECT_EQ(KukaGp({"gp.input_weight.qdd=1e6"}).input_weights.qdd, 1e6);
}

TEST(GpInputWeightKeysTest, BadValuesAreRefusedNamingTheKeyAndTheRange) {
  for (const char* group : {"q", "qdot", "qdd"}) {
    const std::string key = std::string("gp.input_weight.") + group;
    for (const char* bad : {"0", "-1", "1.5e6", ".inf", ".nan"}) {
      EXPECT_TRUE(
          testing::ThrowsWithMessage<ConfigError>([&] { PlanarGp({key + "=" + bad}); }, {key.c_str(), "(0, 1e+06]"}))
          << key << "=" << bad;
      EXPECT_TRUE(
          testing::ThrowsWithMessage<ConfigError>([&] { KukaGp({key + "=" + bad}); }, {key.c_str(), "(0, 1e+06]"}))
          << key << "=" << bad;
    }
  }
}

TEST(GpInputWeightKeysTest, UnitWeightsChangeNothingAndOtherWeightsChangeTheGp) {
  PlanarConfig config =
      testing::LoadPlanar("scenario: planar\n", "test.yaml", {"duration_sec=1", "variant=GP+CONST"}).base;
  const PlanarRunResult plain = PlanarScenario(config).Run();
  config.gp.input_weights = {1.0, 1.0, 1.0};
  const PlanarRunResult ones = PlanarScenario(config).Run();
  EXPECT_EQ(ones.tracking_error_position, plain.tracking_error_position);
  EXPECT_EQ(ones.mean_abs_gp_feedforward, plain.mean_abs_gp_feedforward);
  config.gp.input_weights.qdd = 0.01;
  const PlanarRunResult weighted = PlanarScenario(config).Run();
  ASSERT_TRUE(weighted.status.ok());
  EXPECT_GT(plain.mean_abs_gp_feedforward, 0.0);
  EXPECT_NE(weighted.mean_abs_gp_feedforward, plain.mean_abs_gp_feedforward);
}

using GpInputWeightProgramTest = testing::IdlearnProgramTest;

TEST_F(GpInputWeightProgramTest, ABadValueExitsWithTwoAndHelpListsTheKeys) {
  const testing::Invocation bad = Invoke({"run", "planar_single", "--set", "gp.input_weight.qdd=0", "--out", "o"});
  EXPECT_EQ(bad.exit_code, 2) << bad.err;
  EXPECT_NE(bad.err.find("gp.input_weight.qdd"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("(0, 1e+06]"), std::string::npos) << bad.err;
  const testing::Invocation help = Invoke({"run", "--help"});
  EXPECT_EQ(help.exit_code, 0) << help.err;
  for (const char* group : {"q", "qdot", "qdd"}) {
    EXPECT_NE(help.out.find(std::string("gp.input_weight.") + group), std::string::npos) << group;
  }
}

}  // namespace
}  // namespace idlearn
