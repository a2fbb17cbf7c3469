#include "diagrams/cli/kuka_report.h"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <tuple>

#include "diagrams/cli/report_cells.h"
#include "diagrams/cli/run_record_reader.h"
#include "diagrams/cli/sweep_settings.h"
#include "diagrams/cli/sweep_summary.h"
#include "diagrams/cli/unfinished_runs.h"
#include "diagrams/kuka/kuka_config_schema.h"

namespace idlearn {
namespace {

/// The paper's simulated columns (policies I-IV) of Table II (acceleration tracking error) and Table III
/// (mean online offsets), by learning rate and {CONST, +GP}.
struct PaperRow {
  std::array<double, 4> table2_const, table2_gp, table3_const, table3_gp;
};
const std::map<double, PaperRow> kPaperTables = {
    {0.20, {{1.76, 1.77, 2.58, 3.66}, {1.85, 2.09, 2.60, 3.49}, {1.96, 1.57, 1.53, 1.10}, {0.13, 0.13, 0.14, 0.08}}},
    {0.05, {{1.93, 1.36, 2.48, 3.29}, {1.77, 1.93, 2.41, 3.29}, {1.61, 1.51, 1.06, 0.64}, {0.07, 0.04, 0.05, 0.03}}},
    {0.01, {{2.87, 1.78, 2.82, 3.29}, {1.76, 1.96, 2.33, 3.18}, {0.65, 0.53, 0.44, 0.22}, {0.04, 0.02, 0.02, 0.01}}}};

const PaperRow* PaperRowFor(double rate) {
  for (const auto& [r, row] : kPaperTables) {
    if (std::abs(r - rate) <= 1e-9) return &row;
  }
  return nullptr;
}

/// One of Tables II/III: rows learning rate x variant, columns policies; ours, then the paper's.
std::string Table(const std::string& title, const std::vector<const KukaRunResult*>& results, bool offsets) {
  std::set<double, std::greater<double>> rates;
  std::map<std::tuple<double, int, int>, FinishedMean> cells;  // (rate, variant, policy)
  for (const KukaRunResult* run : results) {
    const KukaRunResult& r = *run;
    rates.insert(r.config.learning_rate);
    cells[{r.config.learning_rate, static_cast<int>(r.config.variant), r.config.policy}].Add(
        offsets ? r.mean_abs_offset : r.tracking_error_acceleration, r.status.ok());
  }
  std::string out =
      "## " + title + "\n\n| learning rate: variant | I | II | III | IV | mean | paper I | II | III | IV |\n";
  out += "|---|---|---|---|---|---|---|---|---|---|\n";
  for (double rate : rates) {
    for (ControllerVariant variant : {ControllerVariant::kConst, ControllerVariant::kGpConst}) {
      RunningMean mean;
      std::string row = fmt::format("| {:g}: {} |", rate, VariantName(variant));
      for (int policy = 1; policy <= 4; ++policy) {
        const auto it = cells.find({rate, static_cast<int>(variant), policy});
        const double v = it == cells.end() ? std::nan("") : it->second.value();
        if (std::isfinite(v)) mean.Add(v);
        row += " " + (it == cells.end() ? NumberCell(v, 3) : MeanCell(it->second, 3)) + " |";
      }
      row += " " + NumberCell(mean.value(), 3) + " |";
      const PaperRow* paper = PaperRowFor(rate);
      for (int policy = 0; policy < 4; ++policy) {
        double v = std::nan("");
        if (paper != nullptr) {
          const bool gp = variant == ControllerVariant::kGpConst;
          v = offsets ? (gp ? paper->table3_gp : paper->table3_const)[policy]
                      : (gp ? paper->table2_gp : paper->table2_const)[policy];
        }
        row += " " + NumberCell(v, 2) + " |";
      }
      out += row + "\n";
    }
  }
  return out;
}

/// A per-joint vector as a JSON array (empty when the quantity does not exist in the run).
nlohmann::ordered_json PerJoint(const Eigen::VectorXd& values) {
  nlohmann::ordered_json array = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < values.size(); ++i) array.push_back(values[i]);
  return array;
}

}  // namespace

std::string KukaSummaryJson(const KukaScenarioFile& file, const SweepResults<KukaRunResult>& results) {
  nlohmann::ordered_json root;
  root["scenario"] = file.name;
  AddScenarioKind(root, "kuka");
  root["wall_seconds"] = results.wall_seconds;
  nlohmann::ordered_json config;
  for (const auto& [key, value] : KukaConfigSchema().Flatten(file.base)) config[key] = value;
  root["config"] = config;
  nlohmann::ordered_json swept = nlohmann::ordered_json::array();
  for (const SweepAxis& axis : file.sweep) swept.push_back(axis.key);
  root["swept_keys"] = swept;
  AddSweepSection(root, file.sweep, results);
  nlohmann::ordered_json runs = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < results.runs.size(); ++i) {
    const KukaRunResult& r = results.runs[i];
    nlohmann::ordered_json run = RunRecord(results.run_indices.at(i));
    const auto values = KukaConfigSchema().Flatten(r.config);
    for (const SweepAxis& axis : file.sweep) {
      for (const auto& [key, value] : values) {
        if (key == axis.key) run[key] = value;
      }
    }
    run["policy"] = r.config.policy;
    run["variant"] = VariantName(r.config.variant);
    run["learning_rate"] = r.config.learning_rate;
    run["seed"] = r.config.seed;
    AddRunStatus(run, r);
    run["tracking_error_acceleration"] = r.tracking_error_acceleration;
    run["tracking_error_acceleration_per_joint"] = PerJoint(r.tracking_error_acceleration_per_joint);
    run["tracking_error_acceleration_measured"] = r.tracking_error_acceleration_measured;
    run["tracking_error_position"] = r.tracking_error_position;
    run["tracking_error_position_by_decile"] = ArrayOf(r.tracking_error_position_by_decile);
    run["mean_abs_offset"] = r.mean_abs_offset;
    run["mean_abs_offset_per_joint"] = PerJoint(r.mean_abs_offset_per_joint);
    run["mean_abs_gp_feedforward"] = r.mean_abs_gp_feedforward;
    run["mean_abs_gp_feedforward_per_joint"] = PerJoint(r.mean_abs_gp_feedforward_per_joint);
    run["max_abs_torque"] = r.max_abs_torque;
    run["policy_switches"] = r.policy_switches;
    run["timeouts"] = r.timeouts;
    run["joint_limit_violations"] = r.joint_limit_violations;
    run["rejected_samples"] = r.rejected_samples;
    run["gate_replaced_samples"] = r.gate_replaced_samples;
    run["gate_relocks"] = r.gate_relocks;
    run["untrusted_samples"] = r.untrusted_samples;
    run["accepted_hyperparameter_updates"] = r.accepted_hyperparameter_updates;
    run["rejected_hyperparameter_updates"] = r.rejected_hyperparameter_updates;
    AddGpFlags(run, r);
    run["real_time_factor"] = r.real_time_factor;
    AddRunTiming(run, r);
    runs.push_back(run);
  }
  root["runs"] = runs;
  return root.dump(2) + "\n";
}

KukaRunResult KukaRunFromRecord(const nlohmann::ordered_json& record, const KukaConfig& config,
                                const std::string& where) {
  const RunRecordReader run(record, where);
  KukaRunResult r;
  r.config = config;
  run.ReadStatus(r);
  r.tracking_error_acceleration = run.Real("tracking_error_acceleration");
  r.tracking_error_acceleration_per_joint = run.Vector("tracking_error_acceleration_per_joint");
  r.tracking_error_acceleration_measured = run.Real("tracking_error_acceleration_measured");
  r.tracking_error_position = run.Real("tracking_error_position");
  r.tracking_error_position_by_decile = run.Array<10>("tracking_error_position_by_decile");
  r.mean_abs_offset = run.Real("mean_abs_offset");
  r.mean_abs_offset_per_joint = run.Vector("mean_abs_offset_per_joint");
  r.mean_abs_gp_feedforward = run.Real("mean_abs_gp_feedforward");
  r.mean_abs_gp_feedforward_per_joint = run.Vector("mean_abs_gp_feedforward_per_joint");
  r.max_abs_torque = run.Real("max_abs_torque");
  r.policy_switches = run.Integer("policy_switches");
  r.timeouts = run.Integer("timeouts");
  r.joint_limit_violations = run.Integer("joint_limit_violations");
  r.rejected_samples = run.Integer("rejected_samples");
  r.gate_replaced_samples = run.Integer("gate_replaced_samples");
  r.gate_relocks = run.Integer("gate_relocks");
  r.untrusted_samples = run.Integer("untrusted_samples");
  r.accepted_hyperparameter_updates = run.Integer("accepted_hyperparameter_updates");
  r.rejected_hyperparameter_updates = run.Integer("rejected_hyperparameter_updates");
  run.ReadGpFlags(r);
  r.real_time_factor = run.Real("real_time_factor");
  run.ReadTiming(r);
  return r;
}

std::string KukaTableMarkdown(const KukaScenarioFile& file, const std::vector<KukaRunResult>& results) {
  std::string out = fmt::format("# {}\n\n", file.name) + FinishedRunsNote(results);
  // One pair of tables per setting of the swept keys the tables do not lay out (none: a single pair).
  const std::vector<SweepSetting> settings =
      GroupRunsBySetting(KukaConfigSchema(), file.sweep, {"policy", "learning_rate", "variant", "seed"}, results);
  const bool labelled = !settings.front().label.empty();
  std::vector<std::string> run_setting(results.size());
  for (std::size_t s = 0; s < settings.size(); ++s) {
    std::vector<const KukaRunResult*> runs;
    for (std::size_t i : settings[s].runs) {
      runs.push_back(&results[i]);
      run_setting[i] = settings[s].label;
    }
    if (labelled) out += fmt::format("{}## Setting: {}\n\n", s > 0 ? "\n" : "", settings[s].label);
    out += Table("Table II: acceleration tracking error [rad/s^2], mean over time, joints and seeds", runs, false);
    out += "\n";
    out += Table("Table III: mean abs offset w [N m], mean over time, joints and seeds", runs, true);
  }
  out += labelled ? "\n## Runs\n\n| setting | policy" : "\n## Runs\n\n| policy";
  out +=
      " | variant | learning rate | seed | acc. error | acc. error (measured) | mean abs w | mean abs Psi | switches | "
      "timeouts | limit violations | real-time factor |\n";
  out += labelled ? "|---|" : "|";
  out += "---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < results.size(); ++i) {
    const KukaRunResult& r = results[i];
    if (labelled) out += "| " + run_setting[i] + " ";
    out +=
        fmt::format("| {} | {} | {:g} | {} | {} | {} | {} | {} | {} | {} | {} | {:.2f} |\n", r.config.policy,
                    VariantName(r.config.variant), r.config.learning_rate,
                    r.status.ok() ? std::to_string(r.config.seed)
                                  : fmt::format("{} ({} at tick {})", r.config.seed, r.status.name(), r.status.tick),
                    NumberCell(r.tracking_error_acceleration, 3), NumberCell(r.tracking_error_acceleration_measured, 3),
                    NumberCell(r.mean_abs_offset, 3), NumberCell(r.mean_abs_gp_feedforward, 3), r.policy_switches,
                    r.timeouts, r.joint_limit_violations, r.real_time_factor);
  }
  return out;
}

}  // namespace idlearn
