#include "diagrams/run_length_limits.h"

#include <gtest/gtest.h>

#include "diagrams/config_error.h"
#include "tests/error_message_assertions.h"

namespace idlearn {
namespace {

TEST(RunLengthLimitsTest, TicksMustBeAtLeastTheMinimumAndAtMostTheLimit) {
  EXPECT_EQ(CheckRunTicks(5.0, 0.01, 1, "f.yaml"), 500);
  EXPECT_EQ(CheckRunTicks(1e6, 0.01, 1, "f.yaml"), kMaxRunTicks);  // exactly the limit
  EXPECT_THROWS_MESSAGE(CheckRunTicks(1e6 + 1.0, 0.01, 1, "f.yaml"), ConfigError, "f.yaml", "'duration_sec'",
                        "'control_period_sec'", "limit of 100000000 ticks");
  EXPECT_THROWS_MESSAGE(CheckRunTicks(0.004, 0.01, 1, "f.yaml"), ConfigError,
                        "key 'duration_sec' (0.004) must be at least one control period (control_period_sec = 0.01)");
  EXPECT_THROWS_MESSAGE(CheckRunTicks(0.0014, 0.001, 2, "k.yaml"), ConfigError, "'duration_sec'",
                        "at least 2 control periods");
}

TEST(RunLengthLimitsTest, ARequestedLogMustFitTheLogBudget) {
  // 17 values a row at 18 bytes each: 1 GiB holds 3508 thousand rows.
  EXPECT_NO_THROW(CheckCsvLogSize(true, 3500000, 17, "f.yaml"));
  EXPECT_THROWS_MESSAGE(CheckCsvLogSize(true, 3600000, 17, "f.yaml"), ConfigError, "f.yaml", "key 'log_csv'",
                        "limit of 1 GiB");
  EXPECT_NO_THROW(CheckCsvLogSize(false, kMaxRunTicks, 64, "f.yaml"));  // no log: no limit but the ticks'
}

}  // namespace
}  // namespace idlearn
