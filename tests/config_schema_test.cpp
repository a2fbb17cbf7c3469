#include "diagrams/config_schema.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <string>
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
