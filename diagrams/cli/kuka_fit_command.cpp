#include "diagrams/cli/kuka_fit_command.h"

#include <fmt/format.h>

#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <vector>

#include "diagrams/cli/output_folder.h"
#include "diagrams/cli/sweep_command.h"
#include "diagrams/kuka/kuka_excitation_experiment.h"
#include "diagrams/kuka/kuka_fit_config_schema.h"
#include "plants/urdf_chain_writer.h"

namespace idlearn {
namespace {

std::vector<double> ToVector(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

double Rms(const Eigen::VectorXd& v) { return v.size() == 0 ? 0.0 : std::sqrt(v.squaredNorm() / v.size()); }

}  // namespace

KukaFitScenarioFile LoadKukaFitScenarioFile(const ScenarioDocument& document, const std::string& source) {
  KukaFitScenarioFile file = ApplyScenarioDocument(KukaFitConfigSchema(), document, source);
  if (!file.sweep.empty()) {
    throw ConfigError(source + ": key 'sweep." + file.sweep.front().key +
                      "': a kuka_fit scenario is one experiment and one fit; sweeps are not supported");
  }
  return file;
}

int RunKukaFitDocument(const ScenarioDocument& document, const std::string& source, const RunOptions& options) {
  const KukaFitScenarioFile file = LoadKukaFitScenarioFile(document, source);
  if (options.shard) {
    throw ConfigError("--shard " + options.shard->ToString() + ": " + source +
                      " is a kuka_fit scenario, one experiment and one fit; only sweeps (planar, kuka) are sharded");
  }
  const std::string out_dir = options.out_dir.empty() ? DefaultOutputFolder(file.name) : options.out_dir;
  std::cerr << fmt::format("idlearn: scenario '{}': excitation {} s, then the rigid-body fit\n", file.name,
                           file.base.duration_sec);
  KukaFitRunResult result;
  try {
    result = RunKukaFit(file.base);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(source +
                             ": the rigid-body fit rejected the samples of the excitation experiment: " + e.what());
  }
  const std::string report = KukaFitReport(file, result);
  WriteOutputs(out_dir, {{"fitted_model.urdf", WriteUrdfChain(result.fit.fitted_chain, result.fit.fitted_chain.name)},
                         {"fit_summary.json", KukaFitSummaryJson(file, result)}});
  std::cout << report << fmt::format("\nOutputs: {}/fitted_model.urdf, {}/fit_summary.json\n", out_dir, out_dir);
  return 0;
}

std::string KukaFitDocumentDot(const ScenarioDocument& document, const std::string& source) {
  return KukaExcitationExperiment(LoadKukaFitScenarioFile(document, source).base).diagram().ToDot();
}

std::string DescribeKukaFitKeys() { return KukaFitConfigSchema().Describe(KukaFitConfig()); }

std::string KukaFitReport(const KukaFitScenarioFile& file, const KukaFitRunResult& result) {
  const RigidBodyFitResult& fit = result.fit;
  std::string out = fmt::format(
      "## Rigid-body fit: {}\n\nStarting model: KukaLwr4Chain with link masses and inertias x {:g}; the true arm has "
      "friction {} (not in the model).\nSamples: {} training, {} held out (the last {:g}).\n\n"
      "| joint | held-out RMSE fitted [N m] | held-out RMSE start [N m] | training RMSE fitted [N m] |\n"
      "|---|---|---|---|\n",
      file.name, file.base.model_mass_scale, file.base.disturbances.friction_enabled ? "on" : "off",
      fit.num_training_samples, fit.num_held_out_samples, file.base.held_out_fraction);
  for (int j = 0; j < static_cast<int>(fit.training_rmse.size()); ++j) {
    const bool held = fit.held_out_rmse.size() > j;
    out += fmt::format("| {} | {} | {} | {:.4f} |\n", j + 1, held ? fmt::format("{:.4f}", fit.held_out_rmse[j]) : "-",
                       held ? fmt::format("{:.4f}", fit.nominal_held_out_rmse[j]) : "-", fit.training_rmse[j]);
  }
  if (fit.held_out_rmse.size() > 0) {
    out += fmt::format("| all (RMS) | {:.4f} | {:.4f} | {:.4f} |\n", Rms(fit.held_out_rmse),
                       Rms(fit.nominal_held_out_rmse), Rms(fit.training_rmse));
  }
  out += fmt::format(
      "\n- iterations: {} in {} continuation stage(s); termination: {}\n- cost: {:.6g} -> {:.6g}\n"
      "- time: experiment {:.3f} s, fit {:.3f} s, total {:.3f} s\n",
      fit.iterations, fit.continuation_stages, fit.termination, fit.initial_cost, fit.final_cost,
      result.experiment_seconds, fit.wall_time_s, result.wall_seconds);
  return out;
}

std::string KukaFitSummaryJson(const KukaFitScenarioFile& file, const KukaFitRunResult& result) {
  const RigidBodyFitResult& fit = result.fit;
  nlohmann::json config = nlohmann::json::object();
  for (const auto& [key, value] : KukaFitConfigSchema().Flatten(file.base)) config[key] = value;
  nlohmann::json links = nlohmann::json::array();
  for (std::size_t i = 0; i < fit.link_inertias.size(); ++i) {
    const LinkInertia& link = fit.link_inertias[i];
    const Eigen::Matrix3d& I = link.inertia_com;
    links.push_back({{"joint", fit.fitted_chain.joints[i].name},
                     {"mass_kg", link.mass_kg},
                     {"start_mass_kg", result.start_chain.joints[i].link.mass_kg},
                     {"com_m", ToVector(link.com_m)},
                     {"inertia_com_kg_m2", {I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)}}});
  }
  const nlohmann::json summary = {
      {"name", file.name},
      {"scenario", "kuka_fit"},
      {"config", config},
      {"num_samples", result.num_samples},
      {"num_training_samples", fit.num_training_samples},
      {"num_held_out_samples", fit.num_held_out_samples},
      {"training_rmse_nm", ToVector(fit.training_rmse)},
      {"held_out_rmse_nm", ToVector(fit.held_out_rmse)},
      {"start_held_out_rmse_nm", ToVector(fit.nominal_held_out_rmse)},
      {"iterations", fit.iterations},
      {"continuation_stages", fit.continuation_stages},
      {"termination", fit.termination},
      {"converged", fit.converged},
      {"initial_cost", fit.initial_cost},
      {"final_cost", fit.final_cost},
      {"links", links},
      {"experiment_seconds", result.experiment_seconds},
      {"fit_seconds", fit.wall_time_s},
      {"wall_seconds", result.wall_seconds},
  };
  return summary.dump(2) + "\n";
}

}  // namespace idlearn
