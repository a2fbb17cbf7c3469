// The gp.target key of the planar and KUKA scenario files: the paper's measured-acceleration target by
// default, the desired-acceleration target on request, other names refused at load naming the choices.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "diagrams/config_error.h"
#include "tests/cli/gp_params_loading.h"
#include "tests/error_message_assertions.h"

namespace idlearn {
namespace {

using Target = GaussianProcessErrorModel::Target;

Target PlanarTarget(const std::vector<std::string>& overrides) { return testing::PlanarGp(overrides).target; }
Target KukaTarget(const std::vector<std::string>& overrides) { return testing::KukaGp(overrides).target; }

TEST(GpTargetKeyTest, MeasuredAccelerationByDefaultDesiredOnRequestOtherNamesRefused) {
  EXPECT_EQ(PlanarTarget({}), Target::kMeasuredAcceleration);
  EXPECT_EQ(KukaTarget({}), Target::kMeasuredAcceleration);
  EXPECT_EQ(PlanarTarget({"gp.target=desired_acceleration"}), Target::kDesiredAcceleration);
  EXPECT_EQ(KukaTarget({"gp.target=desired_acceleration"}), Target::kDesiredAcceleration);
  EXPECT_EQ(PlanarTarget({"gp.target=measured_acceleration"}), Target::kMeasuredAcceleration);
  EXPECT_TRUE(testing::ThrowsWithMessage<ConfigError>(
      [] { PlanarTarget({"gp.target=w_plus_psi"}); },
      {"gp.target", "'w_plus_psi'", "measured_acceleration, desired_acceleration"}));
}

}  // namespace
}  // namespace idlearn
