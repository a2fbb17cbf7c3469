#include "diagrams/cli/planar_report.h"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

#include "diagrams/cli/report_cells.h"
#include "diagrams/cli/run_record_reader.h"
#include "diagrams/cli/sweep_settings.h"
#include "diagrams/cli/sweep_summary.h"
#include "diagrams/cli/unfinished_runs.h"
#include "diagrams/planar/planar_config_schema.h"

namespace idlearn {
namespace {

/// The paper's Table I (position tracking error; noise level -> {no GP, GP}).
const std::map<double, std::pair<double, double>> kPaperTableOne = {
    {1e-2, {0.058, 0.058}}, {1e-3, {0.056, 0.037}}, {1e-4, {0.057, 0.018}}, {1e-5, {0.057, 0.018}}};

}  // namespace

std::string SummaryJson(const PlanarScenarioFile& file, const SweepResults<PlanarRunResult>& results) {
  nlohmann::ordered_json root;
  root["scenario"] = file.name;
  AddScenarioKind(root, "planar");
  root["wall_seconds"] = results.wall_seconds;
  nlohmann::ordered_json config;
  for (const auto& [key, value] : PlanarConfigSchema().Flatten(file.base)) config[key] = value;
  root["config"] = config;
  AddSweepSection(root, file.sweep, results);
  nlohmann::ordered_json runs = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < results.runs.size(); ++i) {
    const PlanarRunResult& r = results.runs[i];
    nlohmann::ordered_json run = RunRecord(results.run_indices.at(i));
    run["variant"] = VariantName(r.config.variant);
    run["learning_rate"] = r.config.learning_rate;
    run["noise_std"] = r.config.noise_std;
    run["seed"] = r.config.seed;
    AddRunStatus(run, r);
    run["tracking_error_position"] = r.tracking_error_position;
    run["tracking_error_position_by_decile"] = ArrayOf(r.tracking_error_position_by_decile);
    run["tracking_error_acceleration"] = r.tracking_error_acceleration;
    run["max_abs_position_error"] = r.max_abs_position_error;
    run["mean_abs_offset"] = r.mean_abs_offset;
    run["mean_abs_gp_feedforward"] = r.mean_abs_gp_feedforward;
    run["rejected_samples"] = r.rejected_samples;
    run["gate_replaced_samples"] = r.gate_replaced_samples;
    run["gate_relocks"] = r.gate_relocks;
    run["untrusted_samples"] = r.untrusted_samples;
    run["jitter_recoveries"] = r.jitter_recoveries;
    run["accepted_hyperparameter_updates"] = r.accepted_hyperparameter_updates;
    run["rejected_hyperparameter_updates"] = r.rejected_hyperparameter_updates;
    AddGpFlags(run, r);
    run["integrator_steps"] = r.integrator_steps;
    AddRunTiming(run, r);
    runs.push_back(run);
  }
  root["runs"] = runs;
  return root.dump(2) + "\n";
}

PlanarRunResult PlanarRunFromRecord(const nlohmann::ordered_json& record, const PlanarConfig& config,
                                    const std::string& where) {
  const RunRecordReader run(record, where);
  PlanarRunResult r;
  r.config = config;
  run.ReadStatus(r);
  r.tracking_error_position = run.Real("tracking_error_position");
  r.tracking_error_position_by_decile = run.Array<10>("tracking_error_position_by_decile");
  r.tracking_error_acceleration = run.Real("tracking_error_acceleration");
  r.max_abs_position_error = run.Real("max_abs_position_error");
  r.mean_abs_offset = run.Real("mean_abs_offset");
  r.mean_abs_gp_feedforward = run.Real("mean_abs_gp_feedforward");
  r.rejected_samples = run.Integer("rejected_samples");
  r.gate_replaced_samples = run.Integer("gate_replaced_samples");
  r.gate_relocks = run.Integer("gate_relocks");
  r.untrusted_samples = run.Integer("untrusted_samples");
  r.jitter_recoveries = run.Integer("jitter_recoveries");
  r.accepted_hyperparameter_updates = run.Integer("accepted_hyperparameter_updates");
  r.rejected_hyperparameter_updates = run.Integer("rejected_hyperparameter_updates");
  run.ReadGpFlags(r);
  r.integrator_steps = run.Integer("integrator_steps");
  run.ReadTiming(r);
  return r;
}

namespace {

/// Table I, the Fig. 2 data and the mean |w| tables of `results`.
std::string SettingTables(const std::vector<const PlanarRunResult*>& results) {
  std::string out;
  std::set<double> noises, rates;
  std::map<std::pair<double, int>, FinishedMean> error, offset;  // (noise, variant) -> mean over rates and seeds
  std::map<std::pair<double, int>, FinishedMean> error_by_rate, offset_by_rate;  // (rate, variant), noise <= 1e-3
  for (const PlanarRunResult* run : results) {
    const PlanarRunResult& r = *run;
    const int v = static_cast<int>(r.config.variant);
    const bool ok = r.status.ok();
    noises.insert(r.config.noise_std);
    rates.insert(r.config.learning_rate);
    error[{r.config.noise_std, v}].Add(r.tracking_error_position, ok);
    offset[{r.config.noise_std, v}].Add(r.mean_abs_offset, ok);
    if (r.config.noise_std <= 1e-3 * (1 + 1e-9)) {
      error_by_rate[{r.config.learning_rate, v}].Add(r.tracking_error_position, ok);
      offset_by_rate[{r.config.learning_rate, v}].Add(r.mean_abs_offset, ok);
    }
  }
  const int kConst = static_cast<int>(ControllerVariant::kConst);
  const int kGp = static_cast<int>(ControllerVariant::kGpConst);

  out += "## Table I: position tracking error [m], mean over learning rates and seeds\n\n";
  out += "| noise level | CONST (ours) | GP+CONST (ours) | ratio GP/CONST | paper: no GP | paper: GP | paper ratio |\n";
  out += "|---|---|---|---|---|---|---|\n";
  for (auto it = noises.rbegin(); it != noises.rend(); ++it) {
    const double noise = *it;
    const FinishedMean& c_cell = error[{noise, kConst}];
    const FinishedMean& g_cell = error[{noise, kGp}];
    const double c = c_cell.value();
    const double g = g_cell.value();
    std::string paper_c = "-", paper_g = "-", paper_ratio = "-";
    for (const auto& [level, values] : kPaperTableOne) {
      if (std::abs(level - noise) <= 1e-9 * level) {
        paper_c = NumberCell(values.first, 3);
        paper_g = NumberCell(values.second, 3);
        paper_ratio = NumberCell(values.second / values.first, 2);
      }
    }
    out += fmt::format("| {:g} | {} | {} | {} | {} | {} | {} |\n", noise, MeanCell(c_cell, 4), MeanCell(g_cell, 4),
                       NumberCell(g / c, 3), paper_c, paper_g, paper_ratio);
  }

  out += "\n## Fig. 2 data: per learning rate, mean over noise levels <= 1e-3 and seeds\n\n";
  out +=
      "| learning rate | error CONST [m] | error GP+CONST [m] | mean abs w CONST [N] | mean abs w GP+CONST [N] | drop "
      "of mean abs w |\n";
  out += "|---|---|---|---|---|---|\n";
  for (double rate : rates) {
    const double wc = offset_by_rate[{rate, kConst}].value();
    const double wg = offset_by_rate[{rate, kGp}].value();
    out += fmt::format("| {:g} | {} | {} | {} | {} | {} |\n", rate, MeanCell(error_by_rate[{rate, kConst}], 4),
                       MeanCell(error_by_rate[{rate, kGp}], 4), MeanCell(offset_by_rate[{rate, kConst}], 4),
                       MeanCell(offset_by_rate[{rate, kGp}], 4),
                       std::isfinite(wc) && std::isfinite(wg) ? fmt::format("{:.1f}%", 100.0 * (1.0 - wg / wc)) : "-");
  }

  // Mean |w| per learning rate at each noise level (the Fig. 2 claim, level by level).
  std::map<std::pair<double, double>, std::array<FinishedMean, 3>> offset_by_rate_noise;
  for (const PlanarRunResult* run : results) {
    const PlanarRunResult& r = *run;
    offset_by_rate_noise[{r.config.learning_rate, r.config.noise_std}][static_cast<int>(r.config.variant)].Add(
        r.mean_abs_offset, r.status.ok());
  }
  out += "\n## Mean abs w [N] per learning rate and noise level: CONST / GP+CONST (drop)\n\n| learning rate |";
  for (auto it = noises.rbegin(); it != noises.rend(); ++it) out += fmt::format(" noise {:g} |", *it);
  out += "\n|---|";
  for (std::size_t i = 0; i < noises.size(); ++i) out += "---|";
  out += "\n";
  for (double rate : rates) {
    out += fmt::format("| {:g} |", rate);
    for (auto it = noises.rbegin(); it != noises.rend(); ++it) {
      const auto& cell = offset_by_rate_noise[{rate, *it}];
      const double wc = cell[kConst].value();
      const double wg = cell[kGp].value();
      out +=
          fmt::format(" {} / {} ({}) |", MeanCell(cell[kConst], 3), MeanCell(cell[kGp], 3),
                      std::isfinite(wc) && std::isfinite(wg) ? fmt::format("{:.1f}%", 100.0 * (1.0 - wg / wc)) : "-");
    }
    out += "\n";
  }

  out += "\n## Mean abs w [N] per noise level\n\n| noise level | CONST | GP+CONST |\n|---|---|---|\n";
  for (auto it = noises.rbegin(); it != noises.rend(); ++it) {
    out +=
        fmt::format("| {:g} | {} | {} |\n", *it, MeanCell(offset[{*it, kConst}], 4), MeanCell(offset[{*it, kGp}], 4));
  }
  return out;
}

}  // namespace

std::string TableMarkdown(const PlanarScenarioFile& file, const std::vector<PlanarRunResult>& results) {
  std::string out = fmt::format("# {}\n\n", file.name) + FinishedRunsNote(results);
  // One set of tables per setting of the swept keys the tables do not lay out (none: a single set).
  const std::vector<SweepSetting> settings =
      GroupRunsBySetting(PlanarConfigSchema(), file.sweep, {"variant", "noise_std", "learning_rate", "seed"}, results);
  for (std::size_t s = 0; s < settings.size(); ++s) {
    std::vector<const PlanarRunResult*> runs;
    for (std::size_t i : settings[s].runs) runs.push_back(&results[i]);
    if (!settings[s].label.empty()) out += fmt::format("{}## Setting: {}\n\n", s > 0 ? "\n" : "", settings[s].label);
    out += SettingTables(runs);
  }
  return out;
}

}  // namespace idlearn
