#pragma once
/// @file
/// The configuration keys of a GaussianProcessErrorModel ("gp.window_size", "gp.kappa", ...), shared by
/// every scenario kind whose controller has the GP error model.

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>

#include "blocks/framework/worker_pool.h"
#include "blocks/gaussian_process_error_model.h"
#include "diagrams/config_schema.h"

namespace idlearn {

/// Checks the GP keys that involve each other (min_points <= window_size, lower <= initial <= upper);
/// throws ConfigError naming `source` and the keys.
void CheckGaussianProcessKeys(const GaussianProcessErrorModel::Params& gp, const std::string& source);

/// Declares the gp.* keys of `schema` on the parameters `gp` returns (a GP over `joints` joints), and their
/// cross-key check.
template <class Config>
void AddGaussianProcessKeys(ConfigSchema<Config>& schema, std::function<GaussianProcessErrorModel::Params&(Config&)> gp,
                            int joints) {
  const ConfigRange positive = ConfigRange::Positive();
  const ConfigRange unit = ConfigRange::UnitInterval();
  schema
      .Integer(
          "gp.window_size", 2, 1000, "N latest points in the GP window",
          [gp](Config& c, std::int64_t v) { gp(c).window_size = static_cast<int>(v); },
          [gp](const Config& c) {
            Config copy = c;
            return gp(copy).window_size;
          })
      .Integer(
          "gp.min_points", 2, 1000, "points needed before the GP predicts (<= gp.window_size)",
          [gp](Config& c, std::int64_t v) { gp(c).min_points = static_cast<int>(v); },
          [gp](const Config& c) {
            Config copy = c;
            return gp(copy).min_points;
          })
      .Real("gp.kappa", unit, "prediction smoothing kappa (Sec. III-B)",
            [gp](Config& c) -> double& { return gp(c).prediction_smoothing; })
      .Real("gp.epsilon", unit, "hyperparameter smoothing epsilon (Sec. III-B)",
            [gp](Config& c) -> double& { return gp(c).hyperparameters.smoothing; })
      .Integer(
          "gp.gradient_steps", 0, 100, "log-likelihood gradient steps per tick (0 = fixed hyperparameters)",
          [gp](Config& c, std::int64_t v) { gp(c).hyperparameters.gradient_steps = static_cast<int>(v); },
          [gp](const Config& c) {
            Config copy = c;
            return gp(copy).hyperparameters.gradient_steps;
          })
      .Real("gp.step_size", positive, "log-space step per unit mean log-likelihood gradient",
            [gp](Config& c) -> double& { return gp(c).hyperparameters.step_size; })
      .Integer(
          "gp.hyperparameter_period_ticks", 1, GaussianProcessErrorModel::kMaxHyperparameterPeriodTicks,
          "hyperparameter step of each joint every k ticks: 1 = the paper's algorithm, k > 1 = amortised "
          "(joints' steps spread over the ticks, O(N^2) refits in between)",
          [gp](Config& c, std::int64_t v) { gp(c).hyperparameter_period_ticks = static_cast<int>(v); },
          [gp](const Config& c) {
            Config copy = c;
            return gp(copy).hyperparameter_period_ticks;
          })
      .Integer(
          "gp.worker_threads", 1, WorkerPool::kMaxThreads,
          "threads that share the joints' GP fits at each tick (same results as 1; 1 = the control thread only)",
          [gp](Config& c, std::int64_t v) { gp(c).worker_threads = static_cast<int>(v); },
          [gp](const Config& c) {
            Config copy = c;
            return gp(copy).worker_threads;
          });
  const char* names[3] = {"noise_std", "signal_std", "length_scale"};
  const char* meanings[3] = {"sigma_y [N or N m]", "sigma_f [N or N m]", "lambda [input units]"};
  for (int i = 0; i < 3; ++i) {
    auto pick = [i](GpHyperparameters& h) -> double& {
      return i == 0 ? h.noise_std : i == 1 ? h.signal_std : h.length_scale;
    };
    schema
        .Real(std::string("gp.initial.") + names[i], positive, std::string("initial ") + meanings[i],
              [gp, pick](Config& c) -> double& { return pick(gp(c).initial); })
        .Real(std::string("gp.lower.") + names[i], positive, std::string("lower bound of ") + meanings[i],
              [gp, pick](Config& c) -> double& { return pick(gp(c).hyperparameters.lower); })
        .Real(std::string("gp.upper.") + names[i], positive, std::string("upper bound of ") + meanings[i],
              [gp, pick](Config& c) -> double& { return pick(gp(c).hyperparameters.upper); });
  }
  schema.RealList("gp.lower.noise_std_per_joint", static_cast<std::size_t>(joints), ConfigRange::NonNegative(),
                  "per-joint lower bounds of sigma_y, an entry > 0 replacing gp.lower.noise_std for its joint, 0 "
                  "keeping it (all 0 = the paper's single bound) [N or N m]",
                  [gp, joints](Config& c) -> Eigen::Ref<Eigen::VectorXd> {
                    Eigen::VectorXd& floors = gp(c).noise_floor_per_joint;
                    if (floors.size() != joints) floors = Eigen::VectorXd::Zero(joints);
                    return floors;
                  });
  const ConfigRange weight{0.0, GaussianProcessErrorModel::kMaxInputWeight, true, false};
  schema
      .Real(
          "gp.input_weight.q", weight,
          "weight w_q of q in the GP's input (length scale lambda / w_q for q; 1 = the paper's GP) [1 / m or 1 / rad]",
          [gp](Config& c) -> double& { return gp(c).input_weights.q; })
      .Real("gp.input_weight.qdot", weight,
            "weight w_qdot of qdot in the GP's input (1 = the paper's GP) [s / m or s / rad]",
            [gp](Config& c) -> double& { return gp(c).input_weights.qdot; })
      .Real("gp.input_weight.qdd", weight,
            "weight w_qdd of qdd in the GP's input (1 = the paper's GP) [s^2 / m or s^2 / rad]",
            [gp](Config& c) -> double& { return gp(c).input_weights.qdd; })
      .Choice(
          "gp.target", "measured_acceleration, desired_acceleration",
          "the GP's training pairs: at (q, qdot, qdd_a), tau - tau_rbd(qdd_a) (the paper's), or at (q, qdot, qdd_d), "
          "tau - tau_rbd(qdd_d) = the applied correction w + Psi",
          [gp](Config& c, const std::string& v) {
            if (v == "measured_acceleration") {
              gp(c).target = GaussianProcessErrorModel::Target::kMeasuredAcceleration;
            } else if (v == "desired_acceleration") {
              gp(c).target = GaussianProcessErrorModel::Target::kDesiredAcceleration;
            } else {
              throw std::invalid_argument("unknown GP target '" + v +
                                          "'; allowed: measured_acceleration, desired_acceleration");
            }
          },
          [gp](const Config& c) {
            Config copy = c;
            return std::string(gp(copy).target == GaussianProcessErrorModel::Target::kDesiredAcceleration
                                   ? "desired_acceleration"
                                   : "measured_acceleration");
          });
  schema.CrossCheck([gp](const Config& c, const std::string& source) {
    Config copy = c;
    CheckGaussianProcessKeys(gp(copy), source);
  });
}

}  // namespace idlearn
