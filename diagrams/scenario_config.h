#pragma once
/// @file
/// Parameters of one scenario run and of a sweep over several runs.

#include <cstdint>
#include <string>
#include <vector>

#include "blocks/gaussian_process_error_model.h"
#include "plants/planar_point_mass_plant.h"
#include "solvers/ode_integrator.h"

namespace idlearn {

/// Which learned terms the controller adds to the rigid-body feedforward.
enum class ControllerVariant {
  kNone,     ///< tau = tau_rbd (no feedback terms: the paper's Fig. 1 drift)
  kConst,    ///< tau = tau_rbd + w (adaptive offset only)
  kGpConst,  ///< tau = tau_rbd + w + Psi (offset plus GP error model)
};

/// "NONE", "CONST" or "GP+CONST".
std::string VariantName(ControllerVariant variant);
/// Inverse of VariantName; throws std::invalid_argument listing the allowed names.
ControllerVariant ParseVariant(const std::string& name);

/// Every parameter of one run of the planar study (units in the field comments; the keys and ranges
/// users set them by are in ConfigSchema).
struct ScenarioConfig {
  /// The planar study's defaults (diagrams/scenarios/planar_table1.yaml spells them out).
  ScenarioConfig() {
    gp.hyperparameters.smoothing = 0.5;
    gp.hyperparameters.step_size = 1.0;
    gp.hyperparameters.lower.noise_std = 1e-2;  // 0.01 N floor keeps K well conditioned on noise-free data
    gp.initial = GpHyperparameters{10.0, 3.0, 1.0};
  }
  std::string scenario = "planar";   ///< which provided diagram to build
  double duration_sec = 5.0;         ///< simulated time
  double control_period_sec = 0.01;  ///< control tick (100 Hz in the paper's planar study)
  ControllerVariant variant = ControllerVariant::kGpConst;
  double learning_rate = 0.5;            ///< eta of the offset adapter [N per m/s^2]
  double offset_smoothing = 1.0;         ///< beta of the applied offset's exponential smoothing, (0, 1]
  double noise_std = 1e-4;               ///< std of the Gaussian noise on measured positions [m]
  std::int64_t seed = 1;                 ///< seeds all noise of the run
  double policy_kp = 0.0;                ///< tracking policy position gain [1/s^2]
  double policy_kd = 0.0;                ///< tracking policy velocity gain [1/s]
  double model_mass_kg = 2.5;            ///< M_hat = model_mass I (eq. 13)
  PlanarPointMassPlant::Params plant;    ///< true M = 5 I plus unmodelled friction (eq. 12)
  GaussianProcessErrorModel::Params gp;  ///< window, kappa, epsilon, steps, bounds
  IntegratorSettings integrator;         ///< SUNDIALS method for the plant
  bool log_csv = false;                  ///< write one CSV log per run
};

/// Axes of a sweep: every combination of the listed values is one run (an empty axis keeps the base value).
struct SweepSpec {
  std::vector<ControllerVariant> variants;
  std::vector<double> learning_rates;
  std::vector<double> noise_stds;
  std::vector<std::int64_t> seeds;
};

/// A scenario file: the base configuration, its sweep and how to run it.
struct ScenarioFile {
  std::string name = "scenario";  ///< label used in reports
  ScenarioConfig base;
  SweepSpec sweep;
  int threads = 0;  ///< worker threads; 0 = one per hardware thread
};

/// The configurations of all runs of `file`, ordered variant, noise, learning rate, seed (outer to inner).
std::vector<ScenarioConfig> ExpandSweep(const ScenarioFile& file);

}  // namespace idlearn
