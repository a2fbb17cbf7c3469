#include "diagrams/config_schema.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "diagrams/config_values.h"
#include "tests/error_message_assertions.h"

namespace idlearn {
namespace {

/// A configuration with one key of each kind.
struct TestConfig {
  double rate = 0.5;
  std::int64_t count = 3;
  bool enabled = false;
  std::string mode = "fast";
  Eigen::Vector3d offset_m = Eigen::Vector3d(0.0, 0.0, 0.1);
  std::string path;
};

ConfigSchema<TestConfig> MakeSchema() {
  ConfigSchema<TestConfig> s;
  s.Real("rate", ConfigRange::UnitInterval(), "a rate", [](TestConfig& c) -> double& { return c.rate; })
      .Integer(
          "count", 1, 10, "a count", [](TestConfig& c, std::int64_t v) { c.count = v; },
          [](const TestConfig& c) { return c.count; })
      .Boolean("enabled", "a switch", [](TestConfig& c) -> bool& { return c.enabled; })
      .Choice(
          "mode", "fast, slow", "a mode",
          [](TestConfig& c, const std::string& v) {
            if (v != "fast" && v != "slow") throw std::invalid_argument(v);
            c.mode = v;
          },
          [](const TestConfig& c) { return c.mode; })
      .RealList("offset_m", 3, ConfigRange{-1.0, 1.0}, "a position [m]",
                [](TestConfig& c) -> Eigen::Ref<Eigen::VectorXd> { return c.offset_m; })
      .Text("path", "a file path", [](TestConfig& c) -> std::string& { return c.path; })
      .CrossCheck([](const TestConfig& c, const std::string& source) {
        if (c.enabled && c.count > 5) throw ConfigError(source + ": key 'count' must be <= 5 when 'enabled'");
      });
  return s;
}

TEST(ConfigValuesTest, RealsParseStrictlyAndFormatToTheSameValue) {
  double v = 0.0;
  for (const auto& [text, expected] : std::vector<std::pair<std::string, double>>{
           {"0.1", 0.1}, {"-2.5e-3", -2.5e-3}, {"+3", 3.0}, {".5", 0.5}, {"1e5", 1e5}, {"7", 7.0}}) {
    ASSERT_TRUE(ParseConfigReal(text, v)) << text;
    EXPECT_EQ(v, expected) << text;
    double back = 0.0;
    ASSERT_TRUE(ParseConfigReal(FormatConfigReal(v), back));
    EXPECT_EQ(back, v) << text;
  }
  ASSERT_TRUE(ParseConfigReal(".inf", v));
  EXPECT_TRUE(std::isinf(v) && v > 0);
  ASSERT_TRUE(ParseConfigReal("-.Inf", v));
  EXPECT_TRUE(std::isinf(v) && v < 0);
  ASSERT_TRUE(ParseConfigReal(".nan", v));
  EXPECT_TRUE(std::isnan(v));
  for (const char* bad : {"", "abc", "1.0x", "0x10", "--1", "1,5", " 1", "nan"}) {
    EXPECT_FALSE(ParseConfigReal(bad, v)) << "'" << bad << "'";
  }
  bool flag = false;
  EXPECT_TRUE(ParseConfigBool("True", flag) && flag);
  EXPECT_TRUE(ParseConfigBool("off", flag) && !flag);
  EXPECT_FALSE(ParseConfigBool("maybe", flag));
  EXPECT_EQ(ConfigRange::UnitInterval().ToString(), "(0, 1]");
  EXPECT_EQ(ConfigRange::NonNegative().ToString(), "[0, inf)");
  EXPECT_FALSE(ConfigRange::NonNegative().Contains(std::nan("")));
}

TEST(ConfigValuesTest, IntegersParseExactlyAndOnlyWholeNumbers) {
  std::int64_t v = 0;
  for (const auto& [text, expected] : std::vector<std::pair<std::string, std::int64_t>>{
           {"0", 0},
           {"-7", -7},
           {"+12", 12},
           {"9223372036854775807", INT64_MAX},
           {"-9223372036854775808", INT64_MIN},
           {"9007199254740993", 9007199254740993},  // 2^53 + 1: no double holds it
           {"1e3", 1000},
           {"10.0", 10},
           {"9007199254740992.0", 9007199254740992}}) {
    ASSERT_TRUE(ParseConfigInteger(text, v)) << text;
    EXPECT_EQ(v, expected) << text;
  }
  for (const char* bad : {"", "1.5", "abc", "12abc", "0x10", "9223372036854775808", "1e19", "9007199254740994.0",
                          ".inf", ".nan", "-", "+", " 1"}) {
    EXPECT_FALSE(ParseConfigInteger(bad, v)) << "'" << bad << "'";
  }
}

TEST(ConfigValuesTest, TheReasonANumberIsNotReadIsGivenWhereThereIsOne) {
  EXPECT_NE(ExplainNotAConfigReal("1e400").find("too large for a double"), std::string::npos);
  EXPECT_NE(ExplainNotAConfigReal("-1e400").find("too large for a double"), std::string::npos);
  EXPECT_NE(ExplainNotAConfigReal("1e-400").find("too close to 0"), std::string::npos);
  for (const char* other_base : {"0x10", "0o17", "0b101", "-0X1F"}) {
    EXPECT_NE(ExplainNotAConfigReal(other_base).find("decimal"), std::string::npos) << other_base;
  }
  EXPECT_NE(ExplainNotAConfigReal("inf").find(".inf"), std::string::npos);
  EXPECT_NE(ExplainNotAConfigReal("NaN").find(".nan"), std::string::npos);
  EXPECT_EQ(ExplainNotAConfigReal("abc"), "");
  EXPECT_EQ(ExplainNotAConfigReal("12abc"), "");
  double v = 0.0;
  EXPECT_TRUE(ParseConfigReal("1e-310", v));  // a subnormal is a double
  EXPECT_EQ(v, 1e-310);
  EXPECT_FALSE(ParseConfigReal("1e400", v));
}

TEST(ConfigSchemaTest, EveryKeySaysWhatItExpectsAndWhetherItTakesText) {
  const ConfigSchema<TestConfig> schema = MakeSchema();
  EXPECT_EQ(schema.Find("rate")->expected, "a number in (0, 1]");
  EXPECT_EQ(schema.Find("count")->expected, "an integer in [1, 10]");
  EXPECT_EQ(schema.Find("enabled")->expected, "true or false");
  EXPECT_EQ(schema.Find("mode")->expected, "one of fast, slow");
  EXPECT_EQ(schema.Find("offset_m")->expected, "a list of 3 numbers in [-1, 1]");
  EXPECT_EQ(schema.Find("path")->expected, "text");
  for (const char* key : {"rate", "count", "enabled", "offset_m"}) EXPECT_FALSE(schema.Find(key)->takes_text) << key;
  for (const char* key : {"mode", "path"}) EXPECT_TRUE(schema.Find(key)->takes_text) << key;
  TestConfig c;
  EXPECT_THROWS_MESSAGE(schema.Find("rate")->set(c, "1e400", "key 'rate'"), ConfigError, "key 'rate'",
                        "expected a number in (0, 1], got '1e400'", "too large");
  EXPECT_THROWS_MESSAGE(schema.Find("count")->set(c, "0x5", "key 'count'"), ConfigError,
                        "expected an integer in [1, 10], got '0x5'", "decimal");
  EXPECT_THROWS_MESSAGE(schema.Find("count")->set(c, "11", "key 'count'"), ConfigError,
                        "expected an integer in [1, 10], got '11'");
  EXPECT_THROWS_MESSAGE(schema.Find("offset_m")->set_list(c, {"0", "x", "0"}, "key 'offset_m'"), ConfigError, "entry 1",
                        "expected a number in [-1, 1], got 'x'");
  schema.Find("count")->set(c, "1e1", "key 'count'");
  EXPECT_EQ(c.count, 10);
}

TEST(ConfigSchemaTest, EachKindOfKeySetsChecksAndWritesBack) {
  const ConfigSchema<TestConfig> schema = MakeSchema();
  TestConfig c;
  schema.Find("rate")->set(c, "0.25", "here");
  schema.Find("count")->set(c, "7", "here");
  schema.Find("enabled")->set(c, "yes", "here");
  schema.Find("mode")->set(c, "slow", "here");
  schema.Find("offset_m")->set_list(c, {"0.5", "-0.25", "1"}, "here");
  schema.Find("path")->set(c, "out/a b.urdf", "here");
  EXPECT_EQ(c.rate, 0.25);
  EXPECT_EQ(c.count, 7);
  EXPECT_TRUE(c.enabled);
  EXPECT_EQ(c.mode, "slow");
  EXPECT_EQ(c.offset_m, Eigen::Vector3d(0.5, -0.25, 1.0));
  EXPECT_EQ(schema.Flatten(c), (std::vector<std::pair<std::string, std::string>>{{"rate", "0.25"},
                                                                                 {"count", "7"},
                                                                                 {"enabled", "true"},
                                                                                 {"mode", "slow"},
                                                                                 {"offset_m", "[0.5, -0.25, 1]"},
                                                                                 {"path", "out/a b.urdf"}}));
  TestConfig empty_path = c;
  schema.Find("path")->set(empty_path, "", "here");  // empty text is a value (e.g. "none")
  EXPECT_EQ(empty_path.path, "");
  EXPECT_EQ(schema.Find("path")->get(empty_path), "");
  EXPECT_EQ(schema.Find("offset_m")->list_size, 3u);
  EXPECT_EQ(schema.Find("rate")->list_size, 0u);
  EXPECT_EQ(schema.Find("nothing"), nullptr);
  const std::string help = schema.Describe(TestConfig());
  EXPECT_TRUE(testing::ContainsAll(
      help, {"rate", "(0, 1], default 0.5", "integer in [1, 10], default 3",
             "a list of 3 numbers in [-1, 1], default [0, 0, 0.1]", "a file path; text, default"}));
}

TEST(ConfigSchemaTest, BadValuesNameTheKeyAndTheAllowedValues) {
  const ConfigSchema<TestConfig> schema = MakeSchema();
  TestConfig c;
  EXPECT_THROWS_MESSAGE(schema.Find("rate")->set(c, "1.5", "f.yaml: key 'rate'"), ConfigError, "f.yaml: key 'rate'",
                        "1.5", "(0, 1]");
  EXPECT_THROWS_MESSAGE(schema.Find("rate")->set(c, "fast", "key 'rate'"), ConfigError, "expected a number", "fast");
  EXPECT_THROWS_MESSAGE(schema.Find("count")->set(c, "2.5", "key 'count'"), ConfigError, "integer in [1, 10]");
  EXPECT_THROWS_MESSAGE(schema.Find("enabled")->set(c, "2", "key 'enabled'"), ConfigError, "true or false");
  EXPECT_THROWS_MESSAGE(schema.Find("mode")->set(c, "medium", "key 'mode'"), ConfigError, "'medium'", "fast, slow");
  EXPECT_THROWS_MESSAGE(schema.Find("offset_m")->set_list(c, {"0.1", "0.2"}, "key 'offset_m'"), ConfigError,
                        "a list of 3 numbers", "got 2 values");
  EXPECT_THROWS_MESSAGE(schema.Find("offset_m")->set_list(c, {"0.1", "2", "0"}, "key 'offset_m'"), ConfigError,
                        "entry 1", "[-1, 1]");
  EXPECT_THROWS_MESSAGE(schema.Find("offset_m")->set(c, "0.1", "key 'offset_m'"), ConfigError, "a list of 3");
  EXPECT_EQ(c.offset_m, Eigen::Vector3d(0.0, 0.0, 0.1));  // a rejected list writes none of its values
  c.enabled = true;
  c.count = 6;
  EXPECT_THROWS_MESSAGE(schema.Validate(c, "f.yaml"), ConfigError, "f.yaml", "'count'", "'enabled'");
}

}  // namespace
}  // namespace idlearn
