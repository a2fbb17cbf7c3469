#include "diagrams/kuka/kuka_fit.h"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "diagrams/kuka/kuka_excitation_experiment.h"
#include "plants/kuka_lwr4_model.h"

namespace idlearn {

RigidBodyChain KukaFitStartChain(double mass_scale) {
  if (!(mass_scale > 0.0) || !std::isfinite(mass_scale)) {
    throw std::invalid_argument("KukaFitStartChain: mass_scale must be finite and > 0, got " +
                                std::to_string(mass_scale));
  }
  RigidBodyChain chain = KukaLwr4Chain();
  for (ChainJoint& joint : chain.joints) {
    joint.link.mass_kg *= mass_scale;
    joint.link.inertia_com *= mass_scale;
  }
  return chain;
}

RigidBodyFitSettings KukaFitSettings(const KukaFitConfig& config) {
  RigidBodyFitSettings settings;
  settings.prior_weight = config.prior_weight;
  settings.max_iterations = config.max_iterations;
  settings.held_out_fraction = config.held_out_fraction;
  return settings;
}

KukaFitRunResult RunKukaFit(const KukaFitConfig& config) {
  const auto start = std::chrono::steady_clock::now();
  KukaFitRunResult result;
  result.config = config;
  result.start_chain = KukaFitStartChain(config.model_mass_scale);
  const InverseDynamicsSamples samples = KukaExcitationExperiment(config).Run();
  result.num_samples = samples.num_samples();
  result.experiment_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.fit = FitRigidBodyParameters(result.start_chain, samples, KukaFitSettings(config));
  result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace idlearn
