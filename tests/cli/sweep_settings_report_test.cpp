// table.md of a sweep over keys the report tables do not lay out (here gp.kappa beside the planar and KUKA
// grids): one set of tables per setting, each equal to the tables of that setting's runs alone, so that no
// cell averages over two settings; without such keys the tables are as before, with no setting heading.

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "diagrams/cli/kuka_report.h"
#include "diagrams/cli/planar_report.h"
#include "diagrams/cli/sweep_settings.h"
#include "diagrams/kuka/kuka_config_schema.h"
#include "diagrams/planar/planar_config_schema.h"

namespace idlearn {
namespace {

const std::vector<double> kKappas = {0.05, 0.2};

/// The text of `markdown` from `start` (excluded) to the next of `ends` (or the end).
std::string Section(const std::string& markdown, const std::string& start, const std::vector<std::string>& ends) {
  const std::size_t begin = markdown.find(start);
  if (begin == std::string::npos) return "<no '" + start + "'>";
  const std::size_t from = begin + start.size();
  std::size_t to = markdown.size();
  for (const std::string& end : ends) to = std::min(to, markdown.find(end, from));
  return markdown.substr(from, to - from);
}

std::vector<PlanarRunResult> PlanarRuns(double kappa) {
  std::vector<PlanarRunResult> runs;
  for (ControllerVariant v : {ControllerVariant::kConst, ControllerVariant::kGpConst}) {
    for (double noise : {1e-3, 1e-4}) {
      for (double rate : {0.1, 0.9}) {
        for (std::int64_t seed : {1, 2}) {
          PlanarRunResult r;
          r.config.variant = v;
          r.config.noise_std = noise;
          r.config.learning_rate = rate;
          r.config.seed = seed;
          r.config.gp.prediction_smoothing = kappa;
          r.tracking_error_position = 0.01 * static_cast<double>(seed) + rate + 3.0 * kappa + noise;
          r.mean_abs_offset = 1.0 + rate * 2.0 + 10.0 * kappa + (v == ControllerVariant::kGpConst ? 0.5 : 0.0);
          runs.push_back(r);
        }
      }
    }
  }
  return runs;
}

std::vector<KukaRunResult> KukaRuns(double kappa) {
  std::vector<KukaRunResult> runs;
  for (int policy = 1; policy <= 4; ++policy) {
    for (double rate : {0.2, 0.01}) {
      for (ControllerVariant v : {ControllerVariant::kConst, ControllerVariant::kGpConst}) {
        for (std::int64_t seed : {1, 2}) {
          KukaRunResult r;
          r.config.policy = policy;
          r.config.learning_rate = rate;
          r.config.variant = v;
          r.config.seed = seed;
          r.config.gp.prediction_smoothing = kappa;
          r.tracking_error_acceleration = 0.1 * policy + rate + 0.01 * static_cast<double>(seed) + 2.0 * kappa;
          r.mean_abs_offset = 0.3 + rate + 0.001 * static_cast<double>(seed) + kappa;
          runs.push_back(r);
        }
      }
    }
  }
  return runs;
}

std::vector<SweepAxis> Axes(std::vector<std::string> grid, bool with_kappa) {
  std::vector<SweepAxis> axes;
  for (const std::string& key : grid) axes.push_back({key, {"1"}});  // the values are not read by the reports
  if (with_kappa) axes.push_back({"gp.kappa", {"0.05", "0.2"}});
  return axes;
}

TEST(SweepSettingsReportTest, PlanarTablesComeOncePerSettingEachAsThatSettingsRunsAlone) {
  PlanarScenarioFile file;
  file.name = "settings";
  file.sweep = Axes({"variant", "noise_std", "learning_rate", "seed"}, true);
  std::vector<PlanarRunResult> all;
  for (double kappa : kKappas) {
    for (const PlanarRunResult& r : PlanarRuns(kappa)) all.push_back(r);
  }
  const std::string grouped = TableMarkdown(file, all);
  PlanarScenarioFile plain = file;
  plain.sweep.pop_back();
  for (double kappa : kKappas) {
    const std::string label = kappa == 0.05 ? "gp.kappa = 0.05" : "gp.kappa = 0.2";
    SCOPED_TRACE(label);
    const std::string alone = TableMarkdown(plain, PlanarRuns(kappa));
    EXPECT_EQ(alone.find("## Setting"), std::string::npos);
    const std::string expected = alone.substr(alone.find("## Table I"));
    const std::string section = Section(grouped, "## Setting: " + label + "\n\n", {"\n## Setting: "});
    EXPECT_EQ(section, expected) << grouped;
  }
  // The settings' Table I rows differ: averaging them would have hidden the kappa axis.
  EXPECT_NE(Section(grouped, "gp.kappa = 0.05", {"## Setting: gp.kappa = 0.2"}),
            Section(grouped, "gp.kappa = 0.2", {}));
}

TEST(SweepSettingsReportTest, KukaTablesComeOncePerSettingAndTheRunsTableNamesEachRunsSetting) {
  KukaScenarioFile file;
  file.name = "settings";
  file.sweep = Axes({"policy", "learning_rate", "variant", "seed"}, true);
  std::vector<KukaRunResult> all;
  for (double kappa : kKappas) {
    for (const KukaRunResult& r : KukaRuns(kappa)) all.push_back(r);
  }
  const std::string grouped = KukaTableMarkdown(file, all);
  KukaScenarioFile plain = file;
  plain.sweep.pop_back();
  for (double kappa : kKappas) {
    const std::string label = kappa == 0.05 ? "gp.kappa = 0.05" : "gp.kappa = 0.2";
    SCOPED_TRACE(label);
    const std::string alone = KukaTableMarkdown(plain, KukaRuns(kappa));
    const std::size_t tables = alone.find("## Table II");
    const std::string expected = alone.substr(tables, alone.find("\n## Runs") - tables);
    const std::string section = Section(grouped, "## Setting: " + label + "\n\n", {"\n## Setting: ", "\n## Runs"});
    EXPECT_EQ(section, expected) << grouped;
    // Every run of this setting is listed with its label in the first column.
    std::size_t listed = 0;
    for (std::size_t at = grouped.find("| " + label + " | "); at != std::string::npos;
         at = grouped.find("| " + label + " | ", at + 1)) {
      ++listed;
    }
    EXPECT_EQ(listed, KukaRuns(kappa).size());
  }
  EXPECT_NE(grouped.find("\n## Runs\n\n| setting | policy | variant |"), std::string::npos) << grouped;
  // Without the extra axis: no setting heading, and the runs table starts with the policy, as before.
  const std::string ungrouped = KukaTableMarkdown(plain, KukaRuns(0.05));
  EXPECT_EQ(ungrouped.find("Setting"), std::string::npos);
  EXPECT_NE(ungrouped.find("\n## Runs\n\n| policy | variant |"), std::string::npos);
  EXPECT_NE(ungrouped.find("\n|---|---|---|---|---|---|---|---|---|---|---|---|\n| 1 | CONST |"), std::string::npos)
      << ungrouped;
}

TEST(SweepSettingsReportTest, GroupsFollowFirstAppearanceAndNameEveryOtherKey) {
  std::vector<SweepAxis> sweep = {{"seed", {"1"}}, {"gp.kappa", {"0.2", "0.05"}}, {"gp.epsilon", {"0.5", "1"}}};
  std::vector<KukaRunResult> runs(4);
  runs[0].config.gp.prediction_smoothing = 0.2;
  runs[1].config.gp.prediction_smoothing = 0.05;
  runs[2].config.gp.prediction_smoothing = 0.2;
  runs[3].config.gp.prediction_smoothing = 0.2;
  runs[3].config.gp.hyperparameters.smoothing = 1.0;
  for (int i = 0; i < 3; ++i) runs[i].config.gp.hyperparameters.smoothing = 0.5;
  const std::vector<SweepSetting> settings =
      GroupRunsBySetting(KukaConfigSchema(), sweep, {"policy", "learning_rate", "variant", "seed"}, runs);
  ASSERT_EQ(settings.size(), 3u);
  EXPECT_EQ(settings[0].label, "gp.kappa = 0.2, gp.epsilon = 0.5");
  EXPECT_EQ(settings[0].runs, (std::vector<std::size_t>{0, 2}));
  EXPECT_EQ(settings[1].label, "gp.kappa = 0.05, gp.epsilon = 0.5");
  EXPECT_EQ(settings[2].label, "gp.kappa = 0.2, gp.epsilon = 1");
  EXPECT_EQ(settings[2].runs, (std::vector<std::size_t>{3}));
  // Only table axes: one unlabelled group of every run (also for no runs at all).
  const auto one = GroupRunsBySetting(KukaConfigSchema(), {{"seed", {"1"}}}, {"seed"}, runs);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].label, "");
  EXPECT_EQ(one[0].runs.size(), 4u);
  EXPECT_EQ(GroupRunsBySetting(KukaConfigSchema(), sweep, {"seed"}, std::vector<KukaRunResult>{}).size(), 1u);
}

}  // namespace
}  // namespace idlearn
