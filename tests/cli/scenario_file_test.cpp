#include "diagrams/cli/scenario_file.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "diagrams/cli/embedded_scenarios.h"
#include "diagrams/config_error.h"
#include "diagrams/config_schema.h"
#include "diagrams/planar/planar_config.h"
#include "diagrams/planar/planar_scenario.h"
#include "tests/cli/planar_file_loading.h"
#include "tests/error_message_assertions.h"

namespace idlearn {
namespace {

/// Passes if loading `yaml` with `overrides` throws ConfigError whose message contains every one of `parts`.
::testing::AssertionResult FailsWith(const std::string& yaml, const std::vector<std::string>& overrides,
                                     std::initializer_list<::idlearn::testing::MessagePart> parts) {
  return ::idlearn::testing::ThrowsWithMessage<ConfigError>([&] { testing::LoadPlanar(yaml, "test.yaml", overrides); },
                                                            parts);
}

/// Passes if overriding `key_value` on an empty file fails naming `parts`.
::testing::AssertionResult OverrideFailsWith(const std::string& key_value,
                                             std::initializer_list<::idlearn::testing::MessagePart> parts) {
  return FailsWith("", {key_value}, parts);
}

const std::string& Table1() { return FindEmbeddedScenario("planar_table1")->yaml; }

/// The values of sweep axis `key` of `file` (empty if it has no such axis).
std::vector<std::string> Axis(const PlanarScenarioFile& file, const std::string& key) {
  for (const SweepAxis& axis : file.sweep) {
    if (axis.key == key) return axis.values;
  }
  return {};
}

/// Every key a planar scenario file accepts: file-level keys and the planar schema's.
std::vector<std::string> ValidConfigKeys() {
  std::vector<std::string> keys = FileLevelKeys();
  for (const std::string& key : PlanarConfigSchema().KeyNames()) keys.push_back(key);
  return keys;
}

TEST(ConfigLoaderTest, UnknownKeyIsNamedAndTheValidKeysListed) {
  EXPECT_TRUE(FailsWith("nosuchkey: 1\n", {},
                        {"test.yaml", "'nosuchkey'", "gp.window_size", "sweep.<key>", "sweep.duration_sec"}));
  EXPECT_TRUE(OverrideFailsWith("nosuchkey=1", {"--set", "'nosuchkey'", "gp.window_size", "learning_rate"}));
  // Nested keys are reported with their full dotted name.
  EXPECT_TRUE(FailsWith("gp:\n  windowsize: 3\n", {}, {"'gp.windowsize'", "gp.window_size"}));
  // The message lists every valid key.
  for (const std::string& key : ValidConfigKeys()) {
    EXPECT_THROWS_MESSAGE(testing::LoadPlanar("bogus: 1\n", "test.yaml"), ConfigError, "'bogus'", key);
  }
  EXPECT_TRUE(OverrideFailsWith("sweep.kappa=[0.1]", {"sweep.kappa", "sweep.noise_std", "sweep.gp.kappa"}));
  // The scenario kind is checked by the application; a planar file may name it.
  EXPECT_NO_THROW(testing::LoadPlanar("scenario: planar\n", "test.yaml"));
}

TEST(ConfigLoaderTest, ValidKeysIncludeFileSweepAndScenarioKeys) {
  const std::vector<std::string> keys = ValidConfigKeys();
  for (const char* key : {"name", "scenario", "threads", "duration_sec", "gp.window_size", "gp.kappa", "gp.epsilon",
                          "learning_rate", "noise_std", "offset.smoothing", "plant.friction.static"}) {
    EXPECT_NE(std::find(keys.begin(), keys.end(), key), keys.end()) << key;
  }
  // Every key of the schema is described for --help, with its range and default.
  const std::string help = DescribePlanarKeys();
  for (const std::string& key : PlanarConfigSchema().KeyNames()) EXPECT_NE(help.find(key), std::string::npos) << key;
  EXPECT_NE(help.find("gp.window_size"), std::string::npos);
  EXPECT_NE(help.find("integer in [2, 1000], default 50"), std::string::npos);
}

TEST(ConfigLoaderTest, OutOfRangeValuesNameTheKeyAndTheRange) {
  EXPECT_TRUE(OverrideFailsWith("gp.window_size=1", {"gp.window_size", "integer in [2, 1000]"}));
  EXPECT_TRUE(OverrideFailsWith("gp.window_size=2.5", {"gp.window_size", "integer in [2, 1000]"}));
  EXPECT_TRUE(OverrideFailsWith("gp.window_size=1001", {"gp.window_size", "integer in [2, 1000]"}));
  EXPECT_TRUE(OverrideFailsWith("gp.epsilon=0", {"gp.epsilon", "(0, 1]"}));
  EXPECT_TRUE(OverrideFailsWith("gp.epsilon=1.5", {"gp.epsilon", "(0, 1]"}));
  EXPECT_TRUE(OverrideFailsWith("gp.kappa=0", {"gp.kappa", "(0, 1]"}));
  EXPECT_TRUE(OverrideFailsWith("noise_std=-1", {"noise_std", "[0, inf)"}));
  EXPECT_TRUE(OverrideFailsWith("learning_rate=-0.1", {"learning_rate", "[0, inf)"}));
  EXPECT_TRUE(OverrideFailsWith("learning_rate=.nan", {"learning_rate", "[0, inf)"}));
  EXPECT_TRUE(OverrideFailsWith("learning_rate=.inf", {"learning_rate", "[0, inf)"}));
  EXPECT_TRUE(OverrideFailsWith("duration_sec=0", {"duration_sec", "(0, inf)"}));
  EXPECT_TRUE(OverrideFailsWith("seed=-1", {"seed", "integer in [0, "}));
  EXPECT_TRUE(OverrideFailsWith("threads=300", {"threads", "[0, 256]"}));
  // The same checks apply to values in the file, naming the file.
  EXPECT_TRUE(FailsWith("gp:\n  kappa: 1.01\n", {}, {"test.yaml", "gp.kappa", "(0, 1]"}));
  // Boundary values inside the ranges are accepted.
  const PlanarScenarioFile file = testing::LoadPlanar(
      "", "test.yaml",
      {"gp.window_size=2", "gp.min_points=2", "gp.epsilon=1", "gp.kappa=1", "noise_std=0", "learning_rate=0"});
  EXPECT_EQ(file.base.gp.window_size, 2);
  EXPECT_EQ(file.base.gp.hyperparameters.smoothing, 1.0);
  EXPECT_EQ(file.base.gp.prediction_smoothing, 1.0);
  EXPECT_EQ(file.base.noise_std, 0.0);
}

TEST(ConfigLoaderTest, WrongTypesAreRejected) {
  EXPECT_TRUE(OverrideFailsWith("gp.window_size=abc", {"gp.window_size", "expected an integer in [2, 1000]", "abc"}));
  EXPECT_TRUE(OverrideFailsWith("learning_rate=[0.1, 0.2]", {"learning_rate", "single value"}));
  EXPECT_TRUE(OverrideFailsWith("plant.friction.enabled=maybe", {"plant.friction.enabled", "true or false"}));
  EXPECT_TRUE(OverrideFailsWith("variant=FAST", {"variant", "FAST", "NONE, CONST, GP+CONST"}));
  EXPECT_TRUE(OverrideFailsWith("integrator.kind=euler", {"integrator.kind", "arkode, cvode_adams, cvode_bdf"}));
  EXPECT_TRUE(OverrideFailsWith("noise_std", {"noise_std", "key=value"}));
  EXPECT_TRUE(FailsWith("name: [a, b]\n", {}, {"name"}));
  EXPECT_TRUE(FailsWith("- 1\n- 2\n", {}, {"test.yaml", "map"}));
  EXPECT_TRUE(FailsWith("gp: {window_size: [\n", {}, {"test.yaml", "YAML"}));
}

TEST(ConfigLoaderTest, StringsWhereNumbersAreExpectedNameTheKeyTheTextAndTheExpectedValue) {
  EXPECT_TRUE(OverrideFailsWith("gp.window_size=abc",
                                {"--set", "key 'gp.window_size'", "expected an integer in [2, 1000], got 'abc'"}));
  EXPECT_TRUE(FailsWith("gp:\n  window_size: 12abc\n", {},
                        {"test.yaml", "key 'gp.window_size'", "expected an integer in [2, 1000], got '12abc'"}));
  EXPECT_TRUE(FailsWith("seed: 1.5\n", {}, {"test.yaml", "key 'seed'", "expected an integer in [0, ", "got '1.5'"}));
  EXPECT_TRUE(
      FailsWith("duration_sec: 1e400\n", {},
                {"key 'duration_sec'", "expected a number in (0, inf), got '1e400'", "too large for a double"}));
  EXPECT_TRUE(FailsWith("duration_sec: 1e-400\n", {}, {"key 'duration_sec'", "'1e-400'", "too close to 0"}));
  EXPECT_TRUE(
      FailsWith("duration_sec: 0x10\n", {},
                {"key 'duration_sec'", "expected a number in (0, inf), got '0x10'", "write the number in decimal"}));
  EXPECT_TRUE(FailsWith("learning_rate: [0.1]\n", {},
                        {"key 'learning_rate'", "expected a single value (a number in [0, inf)), got the list [0.1]"}));
  EXPECT_TRUE(FailsWith("sweep:\n  learning_rate: [0.1, abc]\n", {},
                        {"key 'sweep.learning_rate' entry 1", "expected a number in [0, inf), got 'abc'"}));
  EXPECT_TRUE(OverrideFailsWith("sweep.learning_rate=[0.1, abc]",
                                {"--set", "'sweep.learning_rate' entry 1", "a number in [0, inf)", "'abc'"}));
  EXPECT_TRUE(FailsWith("seed: 99999999999999999999\n", {}, {"key 'seed'", "an integer in [0, "}));
  // Integers are read exactly, also written as whole reals.
  EXPECT_EQ(testing::LoadPlanar("seed: 2147483647\n", "test.yaml").base.seed, 2147483647);
  EXPECT_EQ(testing::LoadPlanar("gp: {window_size: 1e2}\n", "test.yaml").base.gp.window_size, 100);
}

TEST(ConfigLoaderTest, AQuotedValueIsTextNeverANumberOrABoolean) {
  // YAML reads "0.1" as a string: a key that takes a number refuses it rather than guess.
  EXPECT_TRUE(
      FailsWith("learning_rate: \"0.1\"\n", {},
                {"test.yaml", "key 'learning_rate'", "expected a number in [0, inf)", "quoted string \"0.1\""}));
  EXPECT_TRUE(FailsWith("gp: {window_size: '20'}\n", {}, {"key 'gp.window_size'", "an integer in", "\"20\""}));
  EXPECT_TRUE(FailsWith("log_csv: \"true\"\n", {}, {"key 'log_csv'", "expected true or false", "quoted"}));
  EXPECT_TRUE(FailsWith("threads: \"2\"\n", {}, {"key 'threads'", "an integer in [0, 256]", "quoted"}));
  EXPECT_TRUE(FailsWith("sweep: {seed: [1, \"2\"]}\n", {}, {"key 'sweep.seed' entry 1", "quoted string \"2\""}));
  EXPECT_TRUE(OverrideFailsWith("learning_rate='0.1'", {"--set", "key 'learning_rate'", "quoted"}));
  // Keys that take text or a name accept quotes, and the same value unquoted reads the same.
  const PlanarScenarioFile quoted =
      testing::LoadPlanar("name: \"2024\"\nvariant: \"CONST\"\nlearning_rate: 0.1\n", "test.yaml");
  EXPECT_EQ(quoted.name, "2024");
  EXPECT_EQ(quoted.base.variant, ControllerVariant::kConst);
  EXPECT_EQ(quoted.base.learning_rate, 0.1);
  EXPECT_EQ(testing::LoadPlanar("name: \"\xc3\x9c"
                                "berpr\xc3\xbc"
                                "fung\"\n",
                                "test.yaml")
                .name,
            "\xc3\x9c"
            "berpr\xc3\xbc"
            "fung");
}

TEST(ConfigLoaderTest, OverridesWinOverTheFile) {
  const std::string yaml = "learning_rate: 0.3\ngp:\n  window_size: 20\n  min_points: 10\nvariant: CONST\n";
  const PlanarScenarioFile plain = testing::LoadPlanar(yaml, "test.yaml");
  EXPECT_EQ(plain.base.learning_rate, 0.3);
  EXPECT_EQ(plain.base.gp.window_size, 20);
  EXPECT_EQ(plain.base.variant, ControllerVariant::kConst);
  const PlanarScenarioFile overridden =
      testing::LoadPlanar(yaml, "test.yaml", {"learning_rate=0.8", "gp.window_size=30", "variant=GP+CONST"});
  EXPECT_EQ(overridden.base.learning_rate, 0.8);
  EXPECT_EQ(overridden.base.gp.window_size, 30);
  EXPECT_EQ(overridden.base.gp.min_points, 10);  // untouched keys keep the file's value
  EXPECT_EQ(overridden.base.variant, ControllerVariant::kGpConst);
  // A sweep axis set by --set replaces the file's list.
  const PlanarScenarioFile table = testing::LoadPlanar(Table1(), "planar_table1", {"sweep.seed=[7]"});
  EXPECT_EQ(Axis(table, "seed"), std::vector<std::string>{"7"});
  EXPECT_EQ(Axis(table, "noise_std").size(), 4u);
  ASSERT_EQ(table.sweep.size(), 4u);
  EXPECT_EQ(table.sweep.back().key, "seed");  // a replaced axis keeps its place (the innermost loop)
  // Cross-key checks see the overridden values.
  EXPECT_TRUE(FailsWith(yaml, {"gp.min_points=25"}, {"gp.min_points", "gp.window_size"}));
}

TEST(ConfigLoaderTest, SweepEntriesAreValidatedOneByOne) {
  EXPECT_TRUE(OverrideFailsWith("sweep.noise_std=[1e-3,-1]", {"sweep.noise_std", "entry 1", "-1", "[0, inf)"}));
  EXPECT_TRUE(OverrideFailsWith("sweep.learning_rate=[-0.5, 0.5]", {"sweep.learning_rate", "entry 0", "[0, inf)"}));
  EXPECT_TRUE(OverrideFailsWith("sweep.variant=[CONST, BOGUS]", {"sweep.variant", "entry 1", "BOGUS"}));
  EXPECT_TRUE(OverrideFailsWith("sweep.seed=[1, 2.5]", {"sweep.seed", "entry 1", "integer"}));
  EXPECT_TRUE(OverrideFailsWith("sweep.seed=[]", {"sweep.seed", "non-empty"}));
  EXPECT_TRUE(FailsWith("sweep:\n  noise_std: [1.0e-3, 2.0e-3, -5]\n", {}, {"sweep.noise_std", "entry 2"}));
  const PlanarScenarioFile file = testing::LoadPlanar("", "test.yaml", {"sweep.noise_std=[1e-3, 0]", "sweep.seed=3"});
  EXPECT_EQ(Axis(file, "noise_std"), (std::vector<std::string>{"1e-3", "0"}));
  EXPECT_EQ(Axis(file, "seed"), std::vector<std::string>{"3"});  // a scalar is a one-entry list
  // Any key is a sweep axis; its entries are checked against that key's range, and every run of the
  // sweep passes the cross-key checks.
  EXPECT_EQ(testing::PlanarRuns(testing::LoadPlanar("", "test.yaml", {"sweep.gp.kappa=[0.1, 0.2, 0.3]"})).size(), 3u);
  EXPECT_TRUE(OverrideFailsWith("sweep.gp.kappa=[0.1, 2]", {"sweep.gp.kappa", "entry 1", "(0, 1]"}));
  EXPECT_TRUE(FailsWith("gp: {window_size: 50, min_points: 40}\nsweep: {gp.window_size: [60, 30]}\n", {},
                        {"sweep run 1", "gp.min_points", "gp.window_size"}));
}

TEST(ConfigLoaderTest, ExpandSweepIsTheCartesianProductFirstAxisOutermost) {
  PlanarScenarioFile file;
  file.base.policy_kp = 3.0;  // carried into every run
  file.sweep = {{"variant", {"CONST", "GP+CONST"}},
                {"noise_std", {"1e-2", "1e-3"}},
                {"learning_rate", {"0.1", "0.2", "0.3"}},
                {"seed", {"5", "6"}}};
  const std::vector<ControllerVariant> variants = {ControllerVariant::kConst, ControllerVariant::kGpConst};
  const std::vector<double> noises = {1e-2, 1e-3}, rates = {0.1, 0.2, 0.3};
  const std::vector<std::int64_t> seeds = {5, 6};
  const std::vector<PlanarConfig> runs = testing::PlanarRuns(file);
  ASSERT_EQ(runs.size(), 2u * 2u * 3u * 2u);
  for (int v = 0; v < 2; ++v) {
    for (int n = 0; n < 2; ++n) {
      for (int r = 0; r < 3; ++r) {
        for (int s = 0; s < 2; ++s) {
          const PlanarConfig& run = runs[((v * 2 + n) * 3 + r) * 2 + s];
          EXPECT_EQ(run.variant, variants[v]);
          EXPECT_EQ(run.noise_std, noises[n]);
          EXPECT_EQ(run.learning_rate, rates[r]);
          EXPECT_EQ(run.seed, seeds[s]);
          EXPECT_EQ(run.policy_kp, 3.0);
        }
      }
    }
  }
  // A key that is not swept keeps the base value.
  PlanarScenarioFile single;
  single.base.learning_rate = 0.42;
  single.base.seed = 9;
  single.sweep = {{"noise_std", {"1e-4", "1e-5"}}};
  const std::vector<PlanarConfig> two = testing::PlanarRuns(single);
  ASSERT_EQ(two.size(), 2u);
  for (const PlanarConfig& run : two) {
    EXPECT_EQ(run.learning_rate, 0.42);
    EXPECT_EQ(run.seed, 9);
    EXPECT_EQ(run.variant, single.base.variant);
  }
  EXPECT_EQ(two[0].noise_std, 1e-4);
  EXPECT_EQ(two[1].noise_std, 1e-5);
  EXPECT_EQ(testing::PlanarRuns(PlanarScenarioFile{}).size(), 1u);
}

TEST(ConfigLoaderTest, EveryEmbeddedPlanarScenarioLoadsAndBuilds) {
  const auto& scenarios = EmbeddedScenarios();
  ASSERT_FALSE(scenarios.empty());
  for (std::size_t i = 0; i + 1 < scenarios.size(); ++i) EXPECT_LT(scenarios[i].name, scenarios[i + 1].name);
  for (const EmbeddedScenario& scenario : scenarios) {
    SCOPED_TRACE(scenario.name);
    EXPECT_EQ(FindEmbeddedScenario(scenario.name), &scenario);
    if (scenario.name.rfind("planar", 0) != 0) continue;  // other kinds: embedded_scenarios_test.cpp
    PlanarScenarioFile file;
    ASSERT_NO_THROW(file = testing::LoadPlanar(scenario.yaml, scenario.name));
    const std::vector<PlanarConfig> runs = testing::PlanarRuns(file);
    ASSERT_FALSE(runs.empty());
    EXPECT_NO_THROW(PlanarScenario{runs.front()});
  }
  EXPECT_EQ(FindEmbeddedScenario("no_such_scenario"), nullptr);
}

TEST(ConfigLoaderTest, PlanarTable1HasThePapersSetup) {
  const PlanarScenarioFile file = testing::LoadPlanar(Table1(), "planar_table1");
  EXPECT_EQ(file.name, "planar_table1");
  const PlanarConfig& c = file.base;
  EXPECT_EQ(c.duration_sec, 5.0);
  EXPECT_EQ(c.control_period_sec, 0.01);
  EXPECT_EQ(c.model_mass_kg, 2.5);
  EXPECT_EQ(c.plant.mass_kg, 5.0);
  EXPECT_TRUE(c.plant.enable_friction);
  EXPECT_EQ(c.plant.friction.static_friction, 1.5);
  EXPECT_EQ(c.gp.window_size, 50);
  EXPECT_EQ(c.gp.prediction_smoothing, 0.1);
  EXPECT_EQ(c.gp.hyperparameters.smoothing, 0.5);
  EXPECT_EQ(c.gp.initial.noise_std, 10.0);
  EXPECT_EQ(c.gp.hyperparameters.upper.length_scale, 1e3);
  ASSERT_EQ(file.sweep.size(), 4u);
  EXPECT_EQ(file.sweep[0].key, "variant");  // the order of Table I's runs: variant, noise, rate, seed
  EXPECT_EQ(file.sweep[1].key, "noise_std");
  EXPECT_EQ(file.sweep[2].key, "learning_rate");
  EXPECT_EQ(file.sweep[3].key, "seed");
  EXPECT_EQ(Axis(file, "variant"), (std::vector<std::string>{"CONST", "GP+CONST"}));
  EXPECT_EQ(Axis(file, "noise_std"), (std::vector<std::string>{"1.0e-2", "1.0e-3", "1.0e-4", "1.0e-5"}));
  EXPECT_EQ(Axis(file, "learning_rate").size(), 9u);
  EXPECT_EQ(Axis(file, "seed"), (std::vector<std::string>{"1", "2", "3"}));
  EXPECT_EQ(testing::PlanarRuns(file).size(), 2u * 4u * 9u * 3u);
}

TEST(ConfigLoaderTest, CrossKeyChecksNameBothKeys) {
  EXPECT_TRUE(OverrideFailsWith("gp.min_points=60", {"gp.min_points", "gp.window_size"}));
  EXPECT_TRUE(FailsWith("plant:\n  friction:\n    coulomb: 2.0\n    static: 1.0\n", {},
                        {"plant.friction.static", "plant.friction.coulomb"}));
  EXPECT_TRUE(OverrideFailsWith("gp.initial.length_scale=2000", {"gp.initial.length_scale", "gp.upper"}));
  EXPECT_TRUE(FailsWith("gp:\n  lower: {noise_std: 5.0}\n  upper: {noise_std: 1.0}\n", {},
                        {"gp.lower.noise_std", "gp.upper.noise_std"}));
}

TEST(ConfigLoaderTest, FlattenedConfigLoadsBackToTheSameConfig) {
  const PlanarScenarioFile original =
      testing::LoadPlanar(Table1(), "planar_table1",
                          {"gp.kappa=0.25", "noise_std=3e-5", "variant=CONST", "seed=12", "learning_rate=0.123456789",
                           "gp.initial.length_scale=1.2345678901234567", "log_csv=true"});
  std::vector<std::string> overrides;
  for (const auto& [key, value] : PlanarConfigSchema().Flatten(original.base)) overrides.push_back(key + "=" + value);
  const PlanarScenarioFile reloaded = testing::LoadPlanar("", "empty", overrides);
  EXPECT_EQ(PlanarConfigSchema().Flatten(reloaded.base), PlanarConfigSchema().Flatten(original.base));
  EXPECT_EQ(reloaded.base.gp.prediction_smoothing, 0.25);
  EXPECT_EQ(reloaded.base.noise_std, 3e-5);
  EXPECT_EQ(reloaded.base.variant, ControllerVariant::kConst);
  EXPECT_EQ(reloaded.base.seed, 12);
  // Values keep every digit.
  EXPECT_EQ(reloaded.base.learning_rate, 0.123456789);
  EXPECT_EQ(reloaded.base.gp.initial.length_scale, 1.2345678901234567);
  EXPECT_TRUE(reloaded.base.log_csv);
}

}  // namespace
}  // namespace idlearn

namespace idlearn {
namespace {

/// A kind with a list-valued key, as the KUKA study's payload position.
struct ListConfig {
  double mass_kg = 1.0;
  Eigen::Vector3d com_m = Eigen::Vector3d::Zero();
};

const ConfigSchema<ListConfig>& ListSchema() {
  static const ConfigSchema<ListConfig> schema = [] {
    ConfigSchema<ListConfig> s;
    s.Real("payload.mass_kg", ConfigRange::NonNegative(), "payload mass [kg]",
           [](ListConfig& c) -> double& { return c.mass_kg; })
        .RealList("payload.com_m", 3, ConfigRange{-1.0, 1.0}, "payload COM [m]",
                  [](ListConfig& c) -> Eigen::Ref<Eigen::VectorXd> { return c.com_m; });
    return s;
  }();
  return schema;
}

ScenarioFile<ListConfig> LoadList(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  return ApplyScenarioDocument(ListSchema(), ReadScenarioDocument(yaml, "list.yaml", overrides), "list.yaml");
}

TEST(ConfigLoaderTest, AListKeyTakesExactlyItsNumberOfValuesAndIsNoSweepAxis) {
  const auto file = LoadList("payload: {mass_kg: 2.0, com_m: [0.0, 0.01, 0.05]}\n");
  EXPECT_EQ(file.base.com_m, Eigen::Vector3d(0.0, 0.01, 0.05));
  EXPECT_EQ(LoadList("", {"payload.com_m=[0.1, 0.2, 0.3]"}).base.com_m, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_THROWS_MESSAGE(LoadList("payload: {com_m: [0.0, 0.01]}\n"), ConfigError, "list.yaml", "payload.com_m",
                        "a list of 3 numbers", "got 2");
  EXPECT_THROWS_MESSAGE(LoadList("payload: {com_m: 0.5}\n"), ConfigError, "payload.com_m", "single value");
  EXPECT_THROWS_MESSAGE(LoadList("payload: {com_m: [0.0, \"0.01\", 0.05]}\n"), ConfigError, "payload.com_m", "entry 1",
                        "a list of 3 numbers in [-1, 1]", "quoted string \"0.01\"");
  EXPECT_THROWS_MESSAGE(LoadList("payload: {com_m: [0.0, 1e999, 0.05]}\n"), ConfigError, "payload.com_m", "entry 1",
                        "expected a number in [-1, 1], got '1e999'");
  EXPECT_THROWS_MESSAGE(LoadList("", {"payload.com_m=[0, 0, 5]"}), ConfigError, "--set", "entry 2", "[-1, 1]");
  EXPECT_THROWS_MESSAGE(LoadList("", {"sweep.payload.com_m=[0, 1]"}), ConfigError, "unknown sweep axis",
                        "sweep.payload.mass_kg", testing::Lacks("sweep.payload.com_m,"));
  // The flattened value reads back.
  std::vector<std::string> overrides;
  for (const auto& [key, value] : ListSchema().Flatten(file.base)) overrides.push_back(key + "=" + value);
  EXPECT_EQ(LoadList("", overrides).base.com_m, file.base.com_m);
}

}  // namespace
}  // namespace idlearn
