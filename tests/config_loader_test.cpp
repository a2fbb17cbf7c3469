#include "diagrams/config_loader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "diagrams/embedded_scenarios.h"
#include "diagrams/planar_scenario.h"
#include "diagrams/scenario_config.h"
#include "tests/error_message_assertions.h"

namespace idlearn {
namespace {

/// Passes if loading `yaml` with `overrides` throws ConfigError whose message contains every one of `parts`.
::testing::AssertionResult FailsWith(const std::string& yaml, const std::vector<std::string>& overrides,
                                     std::initializer_list<std::string> parts) {
  return ::idlearn::testing::ThrowsWithMessage<ConfigError>([&] { LoadScenarioFile(yaml, "test.yaml", overrides); },
                                                            parts);
}

/// Passes if overriding `key_value` on an empty file fails naming `parts`.
::testing::AssertionResult OverrideFailsWith(const std::string& key_value, std::initializer_list<std::string> parts) {
  return FailsWith("", {key_value}, parts);
}

const std::string& Table1() { return FindEmbeddedScenario("planar_table1")->yaml; }

TEST(ConfigLoaderTest, UnknownKeyIsNamedAndTheValidKeysListed) {
  EXPECT_TRUE(FailsWith("nosuchkey: 1\n", {}, {"test.yaml", "'nosuchkey'", "gp.window_size", "sweep.seed"}));
  EXPECT_TRUE(OverrideFailsWith("nosuchkey=1", {"--set", "'nosuchkey'", "gp.window_size", "learning_rate"}));
  // Nested keys are reported with their full dotted name.
  EXPECT_TRUE(FailsWith("gp:\n  windowsize: 3\n", {}, {"'gp.windowsize'", "gp.window_size"}));
  // The message lists every valid key.
  try {
    LoadScenarioFile("bogus: 1\n", "test.yaml");
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    for (const std::string& key : ValidConfigKeys()) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << key;
    }
  }
  EXPECT_TRUE(OverrideFailsWith("sweep.kappa=[0.1]", {"sweep.kappa", "sweep.noise_std"}));
}

TEST(ConfigLoaderTest, ValidKeysIncludeFileSweepAndScenarioKeys) {
  const std::vector<std::string> keys = ValidConfigKeys();
  for (const char* key : {"name", "threads", "duration_sec", "gp.window_size", "gp.kappa", "gp.epsilon",
                          "learning_rate", "noise_std", "offset.smoothing", "plant.friction.static", "sweep.variant",
                          "sweep.learning_rate", "sweep.noise_std", "sweep.seed"}) {
    EXPECT_NE(std::find(keys.begin(), keys.end(), key), keys.end()) << key;
  }
  // Every key is described for --help.
  const std::string help = DescribeConfigKeys();
  for (const std::string& key : keys) EXPECT_NE(help.find(key), std::string::npos) << key;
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
  const ScenarioFile file = LoadScenarioFile(
      "", "test.yaml",
      {"gp.window_size=2", "gp.min_points=2", "gp.epsilon=1", "gp.kappa=1", "noise_std=0", "learning_rate=0"});
  EXPECT_EQ(file.base.gp.window_size, 2);
  EXPECT_EQ(file.base.gp.hyperparameters.smoothing, 1.0);
  EXPECT_EQ(file.base.gp.prediction_smoothing, 1.0);
  EXPECT_EQ(file.base.noise_std, 0.0);
}

TEST(ConfigLoaderTest, WrongTypesAreRejected) {
  EXPECT_TRUE(OverrideFailsWith("gp.window_size=abc", {"gp.window_size", "expected a number", "abc"}));
  EXPECT_TRUE(OverrideFailsWith("learning_rate=[0.1, 0.2]", {"learning_rate", "single value"}));
  EXPECT_TRUE(OverrideFailsWith("plant.friction.enabled=maybe", {"plant.friction.enabled", "true or false"}));
  EXPECT_TRUE(OverrideFailsWith("variant=FAST", {"variant", "FAST", "NONE, CONST, GP+CONST"}));
  EXPECT_TRUE(OverrideFailsWith("integrator.kind=euler", {"integrator.kind", "arkode, cvode_adams, cvode_bdf"}));
  EXPECT_TRUE(OverrideFailsWith("noise_std", {"noise_std", "key=value"}));
  EXPECT_TRUE(FailsWith("name: [a, b]\n", {}, {"name"}));
  EXPECT_TRUE(FailsWith("- 1\n- 2\n", {}, {"test.yaml", "map"}));
  EXPECT_TRUE(FailsWith("gp: {window_size: [\n", {}, {"test.yaml", "YAML"}));
}

TEST(ConfigLoaderTest, OverridesWinOverTheFile) {
  const std::string yaml = "learning_rate: 0.3\ngp:\n  window_size: 20\n  min_points: 10\nvariant: CONST\n";
  const ScenarioFile plain = LoadScenarioFile(yaml, "test.yaml");
  EXPECT_EQ(plain.base.learning_rate, 0.3);
  EXPECT_EQ(plain.base.gp.window_size, 20);
  EXPECT_EQ(plain.base.variant, ControllerVariant::kConst);
  const ScenarioFile overridden = LoadScenarioFile(
      yaml, "test.yaml", {"learning_rate=0.7", "gp.window_size=30", "variant=GP+CONST", "learning_rate=0.8"});
  EXPECT_EQ(overridden.base.learning_rate, 0.8);  // the last override wins
  EXPECT_EQ(overridden.base.gp.window_size, 30);
  EXPECT_EQ(overridden.base.gp.min_points, 10);  // untouched keys keep the file's value
  EXPECT_EQ(overridden.base.variant, ControllerVariant::kGpConst);
  // A sweep axis set by --set replaces the file's list.
  const ScenarioFile table = LoadScenarioFile(Table1(), "planar_table1", {"sweep.seed=[7]"});
  EXPECT_EQ(table.sweep.seeds, std::vector<std::int64_t>{7});
  EXPECT_EQ(table.sweep.noise_stds.size(), 4u);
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
  const ScenarioFile file = LoadScenarioFile("", "test.yaml", {"sweep.noise_std=[1e-3, 0]", "sweep.seed=3"});
  EXPECT_EQ(file.sweep.noise_stds, (std::vector<double>{1e-3, 0.0}));
  EXPECT_EQ(file.sweep.seeds, std::vector<std::int64_t>{3});  // a scalar is a one-entry list
}

TEST(ConfigLoaderTest, ExpandSweepIsTheCartesianProductVariantNoiseRateSeed) {
  ScenarioFile file;
  file.base.policy_kp = 3.0;  // carried into every run
  file.sweep.variants = {ControllerVariant::kConst, ControllerVariant::kGpConst};
  file.sweep.noise_stds = {1e-2, 1e-3};
  file.sweep.learning_rates = {0.1, 0.2, 0.3};
  file.sweep.seeds = {5, 6};
  const std::vector<ScenarioConfig> runs = ExpandSweep(file);
  ASSERT_EQ(runs.size(), 2u * 2u * 3u * 2u);
  for (int v = 0; v < 2; ++v) {
    for (int n = 0; n < 2; ++n) {
      for (int r = 0; r < 3; ++r) {
        for (int s = 0; s < 2; ++s) {
          const ScenarioConfig& run = runs[((v * 2 + n) * 3 + r) * 2 + s];
          EXPECT_EQ(run.variant, file.sweep.variants[v]);
          EXPECT_EQ(run.noise_std, file.sweep.noise_stds[n]);
          EXPECT_EQ(run.learning_rate, file.sweep.learning_rates[r]);
          EXPECT_EQ(run.seed, file.sweep.seeds[s]);
          EXPECT_EQ(run.policy_kp, 3.0);
        }
      }
    }
  }
  // An empty axis keeps the base value.
  ScenarioFile single;
  single.base.learning_rate = 0.42;
  single.base.seed = 9;
  single.sweep.noise_stds = {1e-4, 1e-5};
  const std::vector<ScenarioConfig> two = ExpandSweep(single);
  ASSERT_EQ(two.size(), 2u);
  for (const ScenarioConfig& run : two) {
    EXPECT_EQ(run.learning_rate, 0.42);
    EXPECT_EQ(run.seed, 9);
    EXPECT_EQ(run.variant, single.base.variant);
  }
  EXPECT_EQ(two[0].noise_std, 1e-4);
  EXPECT_EQ(two[1].noise_std, 1e-5);
  EXPECT_EQ(ExpandSweep(ScenarioFile{}).size(), 1u);
}

TEST(ConfigLoaderTest, EveryEmbeddedScenarioLoadsAndBuilds) {
  const auto& scenarios = EmbeddedScenarios();
  ASSERT_FALSE(scenarios.empty());
  for (std::size_t i = 0; i + 1 < scenarios.size(); ++i) EXPECT_LT(scenarios[i].name, scenarios[i + 1].name);
  for (const EmbeddedScenario& scenario : scenarios) {
    SCOPED_TRACE(scenario.name);
    EXPECT_EQ(FindEmbeddedScenario(scenario.name), &scenario);
    ScenarioFile file;
    ASSERT_NO_THROW(file = LoadScenarioFile(scenario.yaml, scenario.name));
    const std::vector<ScenarioConfig> runs = ExpandSweep(file);
    ASSERT_FALSE(runs.empty());
    EXPECT_NO_THROW(PlanarScenario{runs.front()});
  }
  EXPECT_EQ(FindEmbeddedScenario("no_such_scenario"), nullptr);
}

TEST(ConfigLoaderTest, PlanarTable1HasThePapersSetup) {
  const ScenarioFile file = LoadScenarioFile(Table1(), "planar_table1");
  EXPECT_EQ(file.name, "planar_table1");
  const ScenarioConfig& c = file.base;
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
  EXPECT_EQ(file.sweep.variants,
            (std::vector<ControllerVariant>{ControllerVariant::kConst, ControllerVariant::kGpConst}));
  EXPECT_EQ(file.sweep.noise_stds, (std::vector<double>{1e-2, 1e-3, 1e-4, 1e-5}));
  EXPECT_EQ(file.sweep.learning_rates.size(), 9u);
  EXPECT_EQ(file.sweep.seeds, (std::vector<std::int64_t>{1, 2, 3}));
  EXPECT_EQ(ExpandSweep(file).size(), 2u * 4u * 9u * 3u);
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
  const ScenarioFile original =
      LoadScenarioFile(Table1(), "planar_table1",
                       {"gp.kappa=0.25", "noise_std=3e-5", "variant=CONST", "seed=12", "learning_rate=0.123456789",
                        "gp.initial.length_scale=1.2345678901234567", "log_csv=true"});
  std::vector<std::string> overrides;
  for (const auto& [key, value] : FlattenConfig(original.base)) overrides.push_back(key + "=" + value);
  const ScenarioFile reloaded = LoadScenarioFile("", "empty", overrides);
  EXPECT_EQ(FlattenConfig(reloaded.base), FlattenConfig(original.base));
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
