#include "solvers/hyperparameter_update.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace idlearn {
namespace {

constexpr const char* kSettingsName = "HyperparameterUpdateSettings.";

void CheckBound(double lower, double upper, const char* field) {
  if (!std::isfinite(lower) || !(lower > 0.0)) {
    throw std::invalid_argument(std::string(kSettingsName) + "lower." + field + " must be finite and > 0, got " +
                                std::to_string(lower));
  }
  if (!std::isfinite(upper) || !(upper >= lower)) {
    throw std::invalid_argument(std::string(kSettingsName) + "upper." + field + " must be finite and >= lower." +
                                field + " (" + std::to_string(lower) + "), got " + std::to_string(upper));
  }
}

double Clamp(double value, double lower, double upper) { return std::min(std::max(value, lower), upper); }

GpHyperparameters Clamp(const GpHyperparameters& theta, const HyperparameterUpdateSettings& settings) {
  return {Clamp(theta.noise_std, settings.lower.noise_std, settings.upper.noise_std),
          Clamp(theta.signal_std, settings.lower.signal_std, settings.upper.signal_std),
          Clamp(theta.length_scale, settings.lower.length_scale, settings.upper.length_scale)};
}

double Blend(double smoothed, double optimised, double smoothing) {
  return (1.0 - smoothing) * smoothed + smoothing * optimised;
}

bool Equal(const GpHyperparameters& a, const GpHyperparameters& b) {
  return a.noise_std == b.noise_std && a.signal_std == b.signal_std && a.length_scale == b.length_scale;
}

}  // namespace

void ValidateHyperparameterUpdateSettings(const HyperparameterUpdateSettings& settings) {
  if (!(settings.smoothing > 0.0 && settings.smoothing <= 1.0)) {
    throw std::invalid_argument(std::string(kSettingsName) + "smoothing must be in (0, 1], got " +
                                std::to_string(settings.smoothing));
  }
  if (settings.gradient_steps < 0) {
    throw std::invalid_argument(std::string(kSettingsName) + "gradient_steps must be >= 0, got " +
                                std::to_string(settings.gradient_steps));
  }
  if (!std::isfinite(settings.step_size) || !(settings.step_size > 0.0)) {
    throw std::invalid_argument(std::string(kSettingsName) + "step_size must be finite and > 0, got " +
                                std::to_string(settings.step_size));
  }
  CheckBound(settings.lower.noise_std, settings.upper.noise_std, "noise_std");
  CheckBound(settings.lower.signal_std, settings.upper.signal_std, "signal_std");
  CheckBound(settings.lower.length_scale, settings.upper.length_scale, "length_scale");
}

HyperparameterUpdateResult UpdateSmoothedHyperparameters(const Eigen::Ref<const Eigen::MatrixXd>& squared_distances,
                                                         const Eigen::Ref<const Eigen::VectorXd>& targets,
                                                         const HyperparameterUpdateSettings& settings,
                                                         GpHyperparameters* smoothed, SquaredExponentialGp* gp,
                                                         Eigen::Index changed_point) {
  ValidateHyperparameterUpdateSettings(settings);
  if (smoothed == nullptr || gp == nullptr) {
    throw std::invalid_argument("UpdateSmoothedHyperparameters: smoothed and gp must not be null");
  }
  constexpr double kMinusInfinity = -std::numeric_limits<double>::infinity();
  const GpHyperparameters start = Clamp(*smoothed, settings);
  *smoothed = start;
  gp->DiscardCheckpoint();

  HyperparameterUpdateResult result;
  result.candidate = start;
  const bool fitted_start = changed_point >= 0 ? gp->FitChangedPoint(squared_distances, targets, start, changed_point)
                                               : gp->Fit(squared_distances, targets, start);
  if (!fitted_start) {
    result.log_likelihood_before = result.log_likelihood_after = kMinusInfinity;
    return result;
  }
  const double before = gp->log_marginal_likelihood();
  const double start_jitter = gp->jitter();
  result.log_likelihood_before = result.log_likelihood_after = before;
  result.comparison_jitter = start_jitter;
  if (settings.gradient_steps == 0) return result;
  gp->SaveCheckpoint();

  // Warm-started gradient ascent in log space from theta_s.
  const double inverse_size = 1.0 / static_cast<double>(targets.size());
  const double max_step = HyperparameterUpdateSettings::kMaxLogStep;
  GpHyperparameters theta = start;
  GpHyperparameters last_fitted = start;
  for (int step = 0; step < settings.gradient_steps; ++step) {
    if (step > 0 && !gp->Fit(squared_distances, targets, theta)) {
      theta = last_fitted;  // continue from the last point with a valid fit
      break;
    }
    last_fitted = theta;
    const Eigen::Vector3d gradient = gp->LogLikelihoodGradient();
    if (!gradient.allFinite()) {
      result.non_finite_gradient = true;
      break;  // theta stays at the last fitted point
    }
    const Eigen::Vector3d log_step =
        (settings.step_size * inverse_size * gradient).cwiseMax(-max_step).cwiseMin(max_step);
    theta = Clamp({theta.noise_std * std::exp(log_step(0)), theta.signal_std * std::exp(log_step(1)),
                   theta.length_scale * std::exp(log_step(2))},
                  settings);
  }

  const double epsilon = settings.smoothing;
  result.candidate =
      Clamp({Blend(start.noise_std, theta.noise_std, epsilon), Blend(start.signal_std, theta.signal_std, epsilon),
             Blend(start.length_scale, theta.length_scale, epsilon)},
            settings);
  bool accepted = false;
  if (!Equal(result.candidate, start)) {
    const bool fitted = gp->Fit(squared_distances, targets, result.candidate);
    result.log_likelihood_after = fitted ? gp->log_marginal_likelihood() : kMinusInfinity;
    const double candidate_jitter = fitted ? gp->jitter() : start_jitter;
    if (candidate_jitter != start_jitter) {
      // Compare at the same jitter: the fit with less is evaluated again with the larger.
      result.jitter_matched = true;
      if (candidate_jitter > start_jitter) {
        result.comparison_jitter = candidate_jitter;
        result.log_likelihood_before = gp->CheckpointLogMarginalLikelihoodWithJitter(targets, candidate_jitter);
      } else {
        result.log_likelihood_after = gp->LogMarginalLikelihoodWithJitter(targets, start_jitter);
      }
    }
    accepted = fitted && result.log_likelihood_after > result.log_likelihood_before;
  }
  if (accepted) {
    *smoothed = result.candidate;
  } else {
    gp->RestoreCheckpoint();
  }
  gp->DiscardCheckpoint();
  result.accepted = accepted;
  return result;
}

}  // namespace idlearn
