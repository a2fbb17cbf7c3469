#include "diagrams/cli/embedded_scenarios.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "diagrams/cli/kuka_command.h"
#include "diagrams/cli/kuka_fit_command.h"
#include "diagrams/cli/scenario_kind.h"
#include "diagrams/kuka/kuka_config_schema.h"
#include "diagrams/planar/planar_config.h"
#include "tests/cli/planar_file_loading.h"

namespace idlearn {
namespace {

std::filesystem::path ScenarioDirectory() {
  return std::filesystem::path(IDLEARN_SOURCE_DIR) / "diagrams" / "scenarios";
}

std::string ReadText(const std::filesystem::path& path) {
  std::ifstream stream(path, std::ios::binary);
  if (!stream) return "<cannot read " + path.string() + ">";
  return std::string(std::istreambuf_iterator<char>(stream), std::istreambuf_iterator<char>());
}

PlanarScenarioFile LoadEmbedded(const std::string& name) {
  const EmbeddedScenario* scenario = FindEmbeddedScenario(name);
  if (scenario == nullptr) throw std::runtime_error("no embedded scenario '" + name + "'");
  return testing::LoadPlanar(scenario->yaml, name + ".yaml");
}

TEST(EmbeddedScenariosTest, EveryScenarioLoadsAndIsNamedAfterItsFile) {
  const auto& scenarios = EmbeddedScenarios();
  ASSERT_FALSE(scenarios.empty());
  for (const EmbeddedScenario& scenario : scenarios) {
    SCOPED_TRACE(scenario.name);
    const std::string source = scenario.name + ".yaml";
    const ScenarioDocument document = ReadScenarioDocument(scenario.yaml, source);
    const std::string kind = ScenarioKindOf(document, source).name;
    if (kind == "planar") {
      PlanarScenarioFile file;
      EXPECT_NO_THROW(file = LoadPlanarScenarioFile(document, source));
      EXPECT_EQ(file.name, scenario.name);  // reports are labelled by the file's name
      EXPECT_FALSE(testing::PlanarRuns(file).empty());
    } else if (kind == "kuka_fit") {
      KukaFitScenarioFile file;
      EXPECT_NO_THROW(file = LoadKukaFitScenarioFile(document, source));
      EXPECT_EQ(file.name, scenario.name);
    } else {
      ASSERT_EQ(kind, "kuka");
      KukaScenarioFile file;
      EXPECT_NO_THROW(file = LoadKukaScenarioFile(document, source));
      EXPECT_EQ(file.name, scenario.name);
      EXPECT_FALSE(ExpandSweep(KukaConfigSchema(), file).empty());
    }
  }
}

TEST(EmbeddedScenariosTest, ListIsSortedAndFindReturnsTheListedEntry) {
  const auto& scenarios = EmbeddedScenarios();
  std::vector<std::string> names;
  for (const EmbeddedScenario& scenario : scenarios) names.push_back(scenario.name);
  EXPECT_TRUE(std::is_sorted(names.begin(), names.end()));
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size()) << "duplicate names";
  for (const EmbeddedScenario& scenario : scenarios) {
    EXPECT_EQ(FindEmbeddedScenario(scenario.name), &scenario) << scenario.name;
  }
  EXPECT_EQ(FindEmbeddedScenario("nope"), nullptr);
  EXPECT_EQ(FindEmbeddedScenario(""), nullptr);
  EXPECT_EQ(FindEmbeddedScenario("planar_table1.yaml"), nullptr);
  EXPECT_NE(FindEmbeddedScenario("planar_table1"), nullptr);
  EXPECT_NE(FindEmbeddedScenario("planar_fig1"), nullptr);
  EXPECT_NE(FindEmbeddedScenario("planar_single"), nullptr);
}

TEST(EmbeddedScenariosTest, EmbeddedTextEqualsTheSourceFiles) {
  std::set<std::string> on_disk;
  for (const auto& entry : std::filesystem::directory_iterator(ScenarioDirectory())) {
    if (entry.path().extension() == ".yaml") on_disk.insert(entry.path().stem().string());
  }
  std::set<std::string> embedded;
  for (const EmbeddedScenario& scenario : EmbeddedScenarios()) {
    embedded.insert(scenario.name);
    EXPECT_EQ(scenario.yaml, ReadText(ScenarioDirectory() / (scenario.name + ".yaml"))) << scenario.name;
  }
  EXPECT_EQ(embedded, on_disk);
}

TEST(EmbeddedScenariosTest, Table1ExpandsToThePapersSweep) {
  const PlanarScenarioFile file = LoadEmbedded("planar_table1");
  EXPECT_EQ(file.scenario, "planar");
  const std::vector<PlanarConfig> runs = testing::PlanarRuns(file);
  std::set<ControllerVariant> variants;
  std::set<double> noises, rates;
  std::set<std::int64_t> seeds;
  std::set<std::tuple<int, double, double, std::int64_t>> combinations;
  for (const PlanarConfig& run : runs) {
    variants.insert(run.variant);
    noises.insert(run.noise_std);
    rates.insert(run.learning_rate);
    seeds.insert(run.seed);
    combinations.insert({static_cast<int>(run.variant), run.noise_std, run.learning_rate, run.seed});
    EXPECT_EQ(run.gp.window_size, 50);  // Section IV-A: window size of 50
    EXPECT_DOUBLE_EQ(run.duration_sec, 5.0);
    EXPECT_DOUBLE_EQ(run.control_period_sec, 0.01);  // 100 Hz
    EXPECT_DOUBLE_EQ(run.model_mass_kg, 2.5);        // eq. 13
    EXPECT_DOUBLE_EQ(run.plant.mass_kg, 5.0);        // eq. 12
    EXPECT_TRUE(run.plant.enable_friction);
  }
  EXPECT_EQ(runs.size(), 216u);
  EXPECT_EQ(combinations.size(), runs.size()) << "a combination appears twice";
  EXPECT_EQ(variants, (std::set<ControllerVariant>{ControllerVariant::kConst, ControllerVariant::kGpConst}));
  EXPECT_EQ(noises, (std::set<double>{1e-2, 1e-3, 1e-4, 1e-5}));
  ASSERT_EQ(rates.size(), 9u);
  int k = 1;
  for (double rate : rates) EXPECT_NEAR(rate, 0.1 * k++, 1e-12);
  EXPECT_GE(seeds.size(), 3u);
  EXPECT_EQ(runs.size(), variants.size() * noises.size() * rates.size() * seeds.size());
}

TEST(EmbeddedScenariosTest, Table1BaseSpellsOutTheScenarioConfigDefaults) {
  // PlanarConfig's comment: "The planar study's defaults (diagrams/scenarios/planar_table1.yaml spells
  // them out)". Every key the file sets must equal the built-in default.
  const PlanarScenarioFile file = LoadEmbedded("planar_table1");
  const auto from_file = PlanarConfigSchema().Flatten(file.base);
  const auto defaults = PlanarConfigSchema().Flatten(PlanarConfig());
  ASSERT_EQ(from_file.size(), defaults.size());
  for (std::size_t i = 0; i < defaults.size(); ++i) {
    EXPECT_EQ(from_file[i], defaults[i]) << "key " << defaults[i].first;
  }
}

TEST(EmbeddedScenariosTest, Fig1AndSingleRunsAreConfiguredAsDocumented) {
  const PlanarScenarioFile fig1 = LoadEmbedded("planar_fig1");
  const auto fig1_runs = testing::PlanarRuns(fig1);
  ASSERT_EQ(fig1_runs.size(), 3u);
  std::set<ControllerVariant> variants;
  for (const PlanarConfig& run : fig1_runs) {
    variants.insert(run.variant);
    EXPECT_TRUE(run.log_csv);
    EXPECT_DOUBLE_EQ(run.noise_std, 1e-5);
    EXPECT_DOUBLE_EQ(run.learning_rate, 0.5);
  }
  EXPECT_EQ(variants.size(), 3u);
  EXPECT_EQ(variants.count(ControllerVariant::kNone), 1u);

  const auto single = testing::PlanarRuns(LoadEmbedded("planar_single"));
  ASSERT_EQ(single.size(), 1u);
  EXPECT_EQ(single[0].variant, ControllerVariant::kGpConst);
  EXPECT_DOUBLE_EQ(single[0].noise_std, 1e-4);
  EXPECT_DOUBLE_EQ(single[0].learning_rate, 0.1);
  EXPECT_TRUE(single[0].log_csv);
}

}  // namespace
}  // namespace idlearn
