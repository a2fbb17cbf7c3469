#include "solvers/message_number.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace idlearn {
namespace {

TEST(MessageNumberTest, SixSignificantDigitsAsPrintfWritesThem) {
  EXPECT_EQ(MessageNumber(0.001), "0.001");
  EXPECT_EQ(MessageNumber(1e-5), "1e-05");
  EXPECT_EQ(MessageNumber(50.0), "50");
  EXPECT_EQ(MessageNumber(-2.5), "-2.5");
  EXPECT_EQ(MessageNumber(1e300), "1e+300");
  EXPECT_EQ(MessageNumber(M_PI), "3.14159");
  EXPECT_EQ(MessageNumber(123456789.0), "1.23457e+08");
}

TEST(MessageNumberTest, NonFiniteValuesAreNamed) {
  EXPECT_EQ(MessageNumber(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(MessageNumber(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(MessageNumber(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(MessageNumber(-std::numeric_limits<double>::max()), "-1.79769e+308");
}

}  // namespace
}  // namespace idlearn
