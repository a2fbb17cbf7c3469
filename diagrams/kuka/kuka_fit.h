#pragma once
/// @file
/// The KUKA rigid-body fit (scenario kind "kuka_fit"): the excitation experiment, then FitRigidBodyParameters.

#include "diagrams/kuka/kuka_fit_config.h"
#include "solvers/rigid_body_chain.h"
#include "solvers/rigid_body_parameter_fit.h"

namespace idlearn {

/// The outcome of one kuka_fit run.
struct KukaFitRunResult {
  KukaFitConfig config;
  RigidBodyChain start_chain;       ///< the model the fit started from (KukaFitStartChain)
  RigidBodyFitResult fit;           ///< fitted chain, RMSEs (held-out: fitted and starting model), iterations, ...
  int num_samples = 0;              ///< samples of the experiment (training + held out)
  double experiment_seconds = 0.0;  ///< wall time of the simulated experiment [s]
  double wall_seconds = 0.0;        ///< wall time of experiment and fit [s]
};

/// KukaLwr4Chain() with every link's mass and inertia about the COM multiplied by `mass_scale` (> 0; COM and
/// kinematics unchanged). Throws std::invalid_argument for a scale that is not finite and > 0.
RigidBodyChain KukaFitStartChain(double mass_scale);

/// The fit settings of `config` (prior_weight, max_iterations, held_out_fraction; the rest default).
RigidBodyFitSettings KukaFitSettings(const KukaFitConfig& config);

/// Runs KukaExcitationExperiment(config) and fits KukaFitStartChain(config.model_mass_scale) to its samples.
/// The friction of the true arm is not in the model: the fitted link parameters absorb what they can.
/// Throws std::invalid_argument for invalid parameters, and as FitRigidBodyParameters (e.g. a non-finite sample,
/// naming its index and field).
KukaFitRunResult RunKukaFit(const KukaFitConfig& config);

}  // namespace idlearn
