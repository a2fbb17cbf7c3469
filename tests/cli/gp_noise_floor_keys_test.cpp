// The gp.lower.noise_std_per_joint key of the planar and KUKA scenario files: one entry per joint reaching the
// GP's parameters, all 0 (the single bound gp.lower.noise_std) by default, and bad lists refused at load
// (exit 2) naming the key and what is allowed.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "diagrams/cli/kuka_command.h"
#include "diagrams/cli/scenario_document.h"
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

TEST(GpNoiseFloorKeysTest, OneEntryPerJointReachesTheGpAndTheDefaultIsTheSingleBound) {
  EXPECT_TRUE(PlanarGp({}).noise_floor_per_joint.isZero());
  EXPECT_TRUE(KukaGp({}).noise_floor_per_joint.isZero());
  const Eigen::VectorXd kuka =
      KukaGp({"gp.lower.noise_std_per_joint=[0.1, 0.1, 0.1, 0.1, 0.1, 0, 0]"}).noise_floor_per_joint;
  ASSERT_EQ(kuka.size(), 7);
  EXPECT_EQ(kuka[0], 0.1);
  EXPECT_EQ(kuka[4], 0.1);
  EXPECT_EQ(kuka[6], 0.0);
  const Eigen::VectorXd planar = PlanarGp({"gp.lower.noise_std_per_joint=[0.5, 0]"}).noise_floor_per_joint;
  ASSERT_EQ(planar.size(), 2);
  EXPECT_EQ(planar[0], 0.5);
}

TEST(GpNoiseFloorKeysTest, BadListsAreRefusedNamingTheKeyAndWhatIsAllowed) {
  const std::string key = "gp.lower.noise_std_per_joint";
  for (const char* bad : {"[0.1, 0.1]", "0.1", "[]"}) {
    EXPECT_TRUE(testing::ThrowsWithMessage<ConfigError>([&] { KukaGp({key + "=" + bad}); },
                                                        {key.c_str(), "a list of 7 numbers in [0, inf)"}))
        << bad;
  }
  for (const char* bad : {"[0.1, 0.1, 0.1, 0.1, 0.1, 0.1, -0.1]", "[0.1, 0.1, 0.1, 0.1, 0.1, 0.1, .nan]",
                          "[0.1, 0.1, 0.1, 0.1, 0.1, 0.1, .inf]"}) {
    EXPECT_TRUE(testing::ThrowsWithMessage<ConfigError>([&] { KukaGp({key + "=" + bad}); },
                                                        {key.c_str(), "entry 6", "[0, inf)"}))
        << bad;
  }
  EXPECT_TRUE(testing::ThrowsWithMessage<ConfigError>([&] { PlanarGp({key + "=[1, 1, 1, 1, 1, 1, 1]"}); },
                                                      {key.c_str(), "a list of 2 numbers"}));
  // Above the initial sigma_y (KUKA: 1 N m): the GP would start outside its bounds.
  EXPECT_TRUE(testing::ThrowsWithMessage<ConfigError>([&] { KukaGp({key + "=[0, 0, 2, 0, 0, 0, 0]"}); },
                                                      {key.c_str(), "entry 2", "gp.initial.noise_std"}));
}

TEST(GpNoiseFloorKeysTest, ARaisedFloorOnOneJointChangesThatJointsGpOnly) {
  PlanarConfig config =
      testing::LoadPlanar("scenario: planar\n", "test.yaml", {"duration_sec=1", "variant=GP+CONST"}).base;
  const PlanarRunResult plain = PlanarScenario(config).Run();
  config.gp.noise_floor_per_joint = Eigen::Vector2d(0.0, 0.0);
  const PlanarRunResult zeros = PlanarScenario(config).Run();
  EXPECT_EQ(zeros.tracking_error_position, plain.tracking_error_position);
  EXPECT_EQ(zeros.mean_abs_gp_feedforward, plain.mean_abs_gp_feedforward);
  config.gp.noise_floor_per_joint = Eigen::Vector2d(5.0, 0.0);
  const PlanarRunResult floored = PlanarScenario(config).Run();
  ASSERT_TRUE(floored.status.ok());
  EXPECT_NE(floored.mean_abs_gp_feedforward, plain.mean_abs_gp_feedforward);
}

using GpNoiseFloorProgramTest = testing::IdlearnProgramTest;

TEST_F(GpNoiseFloorProgramTest, ABadListExitsWithTwoAndHelpListsTheKey) {
  const testing::Invocation bad =
      Invoke({"run", "kuka_single", "--set", "gp.lower.noise_std_per_joint=[1, 2]", "--out", "o"});
  EXPECT_EQ(bad.exit_code, 2) << bad.err;
  EXPECT_NE(bad.err.find("gp.lower.noise_std_per_joint"), std::string::npos) << bad.err;
  const testing::Invocation help = Invoke({"run", "--help"});
  EXPECT_EQ(help.exit_code, 0) << help.err;
  EXPECT_NE(help.out.find("gp.lower.noise_std_per_joint"), std::string::npos);
}

}  // namespace
}  // namespace idlearn
