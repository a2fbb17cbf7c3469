#include "diagrams/cli/planar_report.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "diagrams/planar/planar_config.h"
#include "diagrams/planar/planar_scenario.h"
#include "tests/cli/planar_file_loading.h"

namespace idlearn {
namespace {

const std::vector<double> kNoises = {1e-2, 1e-3, 1e-4, 1e-5};
const std::vector<double> kRates = {0.1, 0.5, 0.9};
const std::vector<std::int64_t> kSeeds = {1, 2};

/// The paper's Table I (position tracking error: noise level, no GP, GP).
struct PaperRow {
  double noise;
  const char* no_gp;
  const char* gp;
  const char* ratio;  // GP / no GP with 2 decimals
};
const PaperRow kPaperTable[] = {{1e-2, "0.058", "0.058", "1.00"},
                                {1e-3, "0.056", "0.037", "0.66"},
                                {1e-4, "0.057", "0.018", "0.32"},
                                {1e-5, "0.057", "0.018", "0.32"}};

std::string Fixed(double v, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", digits, v);
  return buffer;
}

/// Synthetic, distinct metrics of one run (no simulation).
double SyntheticError(ControllerVariant v, double noise, double rate, std::int64_t seed) {
  const double base = v == ControllerVariant::kGpConst ? 0.0213 : 0.0517;
  return base + 0.0123 * rate + 0.00071 * static_cast<double>(seed) + 2.7 * noise +
         1e-6 * std::sqrt(1.0 + rate * 7.0 + static_cast<double>(seed));
}
double SyntheticOffset(ControllerVariant v, double noise, double rate, std::int64_t seed) {
  const double base = v == ControllerVariant::kGpConst ? 1.37 : 4.11;
  return base * (1.0 + rate) + 0.013 * static_cast<double>(seed) + 100.0 * noise;
}

PlanarRunResult MakeResult(ControllerVariant v, double noise, double rate, std::int64_t seed) {
  PlanarRunResult r;
  r.config.variant = v;
  r.config.noise_std = noise;
  r.config.learning_rate = rate;
  r.config.seed = seed;
  r.tracking_error_position = SyntheticError(v, noise, rate, seed);
  r.mean_abs_offset = SyntheticOffset(v, noise, rate, seed);
  r.mean_abs_gp_feedforward = v == ControllerVariant::kGpConst ? 2.5 + rate : 0.0;
  return r;
}

std::vector<PlanarRunResult> SyntheticSweep() {
  std::vector<PlanarRunResult> results;
  for (ControllerVariant v : {ControllerVariant::kConst, ControllerVariant::kGpConst}) {
    for (double noise : kNoises) {
      for (double rate : kRates) {
        for (std::int64_t seed : kSeeds) results.push_back(MakeResult(v, noise, rate, seed));
      }
    }
  }
  return results;
}

std::string Trim(const std::string& s) {
  const auto first = s.find_first_not_of(' ');
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(' ') - first + 1);
}

/// Cells of the data rows of the first table after the heading that starts with `heading`.
std::vector<std::vector<std::string>> TableRows(const std::string& markdown, const std::string& heading) {
  std::istringstream in(markdown);
  std::string line;
  bool in_section = false, in_body = false;
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line)) {
    if (!in_section) {
      in_section = line.rfind(heading, 0) == 0;
      continue;
    }
    if (line.rfind("|---", 0) == 0) {
      in_body = true;
      continue;
    }
    if (!in_body) continue;
    if (line.empty() || line[0] != '|') break;
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream cells_in(line.substr(1));
    while (std::getline(cells_in, cell, '|')) cells.push_back(Trim(cell));
    rows.push_back(cells);
  }
  return rows;
}

TEST(ResultsReportTest, SummaryJsonHasOneRecordPerRunWithItsValues) {
  PlanarScenarioFile file;
  file.name = "report_test";
  file.base.learning_rate = 0.3;
  std::vector<PlanarRunResult> results;
  const ControllerVariant variants[] = {ControllerVariant::kNone, ControllerVariant::kConst,
                                        ControllerVariant::kGpConst};
  for (int i = 0; i < 3; ++i) {
    PlanarRunResult r;
    r.config.variant = variants[i];
    r.config.learning_rate = 0.1 + 0.2 * i;
    r.config.noise_std = 1.2345678901234567e-5 * (i + 1);
    r.config.seed = i == 2 ? 2147483647 : 17 + i;
    r.tracking_error_position = 0.012345678901234567 * (i + 1);
    r.mean_abs_offset = 3.0 / 7.0 + i;
    r.mean_abs_gp_feedforward = i == 2 ? 1.0 / 3.0 : 0.0;
    r.rejected_samples = 5 * i;
    r.wall_seconds = 0.0625 + i;
    r.ticks = 500;
    results.push_back(r);
  }
  const std::string text = SummaryJson(file, WholeSweep(results, 12.5));
  nlohmann::json root;
  ASSERT_NO_THROW(root = nlohmann::json::parse(text)) << text;
  EXPECT_EQ(root.at("scenario"), "report_test");
  EXPECT_EQ(root.at("wall_seconds").get<double>(), 12.5);
  ASSERT_TRUE(root.at("config").is_object());
  for (const auto& [key, value] : PlanarConfigSchema().Flatten(file.base)) {
    ASSERT_TRUE(root["config"].contains(key)) << key;
    EXPECT_EQ(root["config"][key].get<std::string>(), value) << key;
  }
  const nlohmann::json& runs = root.at("runs");
  ASSERT_TRUE(runs.is_array());
  ASSERT_EQ(runs.size(), results.size());
  const char* names[] = {"NONE", "CONST", "GP+CONST"};
  for (std::size_t i = 0; i < results.size(); ++i) {
    SCOPED_TRACE("run " + std::to_string(i));
    const nlohmann::json& run = runs[i];
    const PlanarRunResult& r = results[i];
    for (const char* field : {"variant", "learning_rate", "noise_std", "seed", "tracking_error_position",
                              "mean_abs_offset", "mean_abs_gp_feedforward", "rejected_samples", "wall_seconds"}) {
      EXPECT_TRUE(run.contains(field)) << field;
    }
    EXPECT_EQ(run.at("variant").get<std::string>(), names[i]);
    // Doubles must read back exactly (the summary is the data of the study).
    EXPECT_EQ(run.at("learning_rate").get<double>(), r.config.learning_rate);
    EXPECT_EQ(run.at("noise_std").get<double>(), r.config.noise_std);
    ASSERT_TRUE(run.at("seed").is_number_integer());
    EXPECT_EQ(run.at("seed").get<std::int64_t>(), r.config.seed);
    EXPECT_EQ(run.at("tracking_error_position").get<double>(), r.tracking_error_position);
    EXPECT_EQ(run.at("mean_abs_offset").get<double>(), r.mean_abs_offset);
    EXPECT_EQ(run.at("mean_abs_gp_feedforward").get<double>(), r.mean_abs_gp_feedforward);
    ASSERT_TRUE(run.at("rejected_samples").is_number_integer());
    EXPECT_EQ(run.at("rejected_samples").get<std::int64_t>(), r.rejected_samples);
    EXPECT_EQ(run.at("wall_seconds").get<double>(), r.wall_seconds);
    EXPECT_EQ(run.at("ticks").get<std::int64_t>(), 500);
  }
}

TEST(ResultsReportTest, SummaryJsonOfNoRunsAndOfNonFiniteMetricsStillParses) {
  PlanarScenarioFile file;
  nlohmann::json root;
  ASSERT_NO_THROW(root = nlohmann::json::parse(SummaryJson(file, WholeSweep(std::vector<PlanarRunResult>{}, 0.0))));
  EXPECT_TRUE(root.at("runs").is_array());
  EXPECT_TRUE(root.at("runs").empty());
  PlanarRunResult diverged;
  diverged.tracking_error_position = std::numeric_limits<double>::quiet_NaN();
  diverged.max_abs_position_error = std::numeric_limits<double>::infinity();
  const std::string text = SummaryJson(file, WholeSweep(std::vector<PlanarRunResult>{diverged}, 1.0));
  ASSERT_NO_THROW(root = nlohmann::json::parse(text)) << text;
  EXPECT_EQ(root.at("runs").size(), 1u);
}

TEST(ResultsReportTest, TableOneRowsHoldTheMeansOverRatesAndSeedsAndThePapersValues) {
  PlanarScenarioFile file;
  file.name = "table_test";
  const std::string markdown = TableMarkdown(file, SyntheticSweep());
  EXPECT_EQ(markdown.rfind("# table_test", 0), 0u);
  const auto rows = TableRows(markdown, "## Table I");
  ASSERT_EQ(rows.size(), kNoises.size()) << markdown;
  // Rows from the highest noise level down, as in the paper.
  for (std::size_t i = 0; i < kNoises.size(); ++i) {
    const double noise = kNoises[i];
    SCOPED_TRACE("noise " + std::to_string(noise));
    double sum_const = 0.0, sum_gp = 0.0;
    int n = 0;
    for (double rate : kRates) {
      for (std::int64_t seed : kSeeds) {
        sum_const += SyntheticError(ControllerVariant::kConst, noise, rate, seed);
        sum_gp += SyntheticError(ControllerVariant::kGpConst, noise, rate, seed);
        ++n;
      }
    }
    const double mean_const = sum_const / n, mean_gp = sum_gp / n;
    const auto& row = rows[i];
    ASSERT_GE(row.size(), 7u);
    EXPECT_DOUBLE_EQ(std::stod(row[0]), noise);
    EXPECT_EQ(row[1], Fixed(mean_const, 4));
    EXPECT_EQ(row[2], Fixed(mean_gp, 4));
    EXPECT_EQ(row[3], Fixed(mean_gp / mean_const, 3));
    const PaperRow& paper = kPaperTable[i];
    ASSERT_DOUBLE_EQ(paper.noise, noise);
    EXPECT_EQ(row[4], paper.no_gp);
    EXPECT_EQ(row[5], paper.gp);
    EXPECT_EQ(row[6], paper.ratio);
    // The whole line, as a reader sees it.
    const std::string line = "| " + Fixed(mean_const, 4) + " | " + Fixed(mean_gp, 4) + " | " +
                             Fixed(mean_gp / mean_const, 3) + " | " + paper.no_gp + " | " + paper.gp + " | " +
                             paper.ratio + " |";
    EXPECT_NE(markdown.find(line), std::string::npos) << line;
  }
}

TEST(ResultsReportTest, FigTwoRowsAverageOverNoiseUpToOneInAThousand) {
  PlanarScenarioFile file;
  const std::string markdown = TableMarkdown(file, SyntheticSweep());
  const auto rows = TableRows(markdown, "## Fig. 2");
  ASSERT_EQ(rows.size(), kRates.size()) << markdown;
  for (std::size_t i = 0; i < kRates.size(); ++i) {
    const double rate = kRates[i];
    SCOPED_TRACE("rate " + std::to_string(rate));
    double e_const = 0.0, e_gp = 0.0, w_const = 0.0, w_gp = 0.0;
    int n = 0;
    for (double noise : {1e-3, 1e-4, 1e-5}) {  // the paper excludes the highest level
      for (std::int64_t seed : kSeeds) {
        e_const += SyntheticError(ControllerVariant::kConst, noise, rate, seed);
        e_gp += SyntheticError(ControllerVariant::kGpConst, noise, rate, seed);
        w_const += SyntheticOffset(ControllerVariant::kConst, noise, rate, seed);
        w_gp += SyntheticOffset(ControllerVariant::kGpConst, noise, rate, seed);
        ++n;
      }
    }
    const auto& row = rows[i];
    ASSERT_GE(row.size(), 6u);
    EXPECT_DOUBLE_EQ(std::stod(row[0]), rate);
    EXPECT_EQ(row[1], Fixed(e_const / n, 4));
    EXPECT_EQ(row[2], Fixed(e_gp / n, 4));
    EXPECT_EQ(row[3], Fixed(w_const / n, 4));
    EXPECT_EQ(row[4], Fixed(w_gp / n, 4));
    EXPECT_EQ(row[5], Fixed(100.0 * (1.0 - w_gp / w_const), 1) + "%");
  }
}

TEST(ResultsReportTest, NoiseLevelOutsideThePaperAndMissingVariantShowDashes) {
  PlanarScenarioFile file;
  std::vector<PlanarRunResult> results = {MakeResult(ControllerVariant::kConst, 3e-3, 0.5, 1),
                                          MakeResult(ControllerVariant::kConst, 3e-3, 0.5, 2)};
  const auto rows = TableRows(TableMarkdown(file, results), "## Table I");
  ASSERT_EQ(rows.size(), 1u);
  ASSERT_GE(rows[0].size(), 7u);
  const double mean = 0.5 * (results[0].tracking_error_position + results[1].tracking_error_position);
  EXPECT_EQ(rows[0][1], Fixed(mean, 4));
  for (int c = 2; c <= 6; ++c) EXPECT_EQ(rows[0][c], "-") << "column " << c;
}

}  // namespace
}  // namespace idlearn
