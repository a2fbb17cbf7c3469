#pragma once
/// @file
/// One online update of the smoothed GP hyperparameters: Algorithm 1 line 7 of Meier et al. (2016) with
/// the acceptance rule of their Section III-B.

#include <Eigen/Core>

#include "solvers/gp_hyperparameters.h"
#include "solvers/squared_exponential_gp.h"

namespace idlearn {

/// Settings of UpdateSmoothedHyperparameters.
struct HyperparameterUpdateSettings {
  /// epsilon of theta_s <- (1 - epsilon) theta_s + epsilon theta, in (0, 1]; 1 = no smoothing.
  double smoothing = 0.1;
  /// Gradient-ascent steps of the warm-started optimisation per update, >= 0 (0 = no learning).
  int gradient_steps = 1;
  /// Step in log-hyperparameter space per unit gradient of the MEAN log likelihood (gradient / n), > 0.
  /// Each component of a step is clipped to +-kMaxLogStep.
  double step_size = 0.5;
  /// Componentwise bounds (each finite, > 0, lower <= upper) that every trial theta is clamped to.
  GpHyperparameters lower{1e-4, 1e-4, 1e-3};
  GpHyperparameters upper{1e3, 1e3, 1e3};

  /// Largest change of one log-hyperparameter in one gradient step (factor e^0.5 ~ 1.65).
  static constexpr double kMaxLogStep = 0.5;
};

/// Outcome of one UpdateSmoothedHyperparameters call.
struct HyperparameterUpdateResult {
  bool accepted = false;  ///< The candidate became the new smoothed hyperparameters: after > before.
  /// log p(y | X, theta_s) at the (clamped) incoming smoothed hyperparameters, with comparison_jitter on
  /// the diagonal; -infinity if that fit failed.
  double log_likelihood_before = 0.0;
  /// log p(y | X, candidate) with comparison_jitter on the diagonal; equals log_likelihood_before if no
  /// candidate was formed (gradient_steps == 0 or the candidate equals theta_s), -infinity if the
  /// candidate's fit failed.
  double log_likelihood_after = 0.0;
  /// The diagonal jitter both likelihoods were evaluated with: the larger of the two fits' own jitters
  /// (SquaredExponentialGp::jitter(); 0 unless a kernel matrix was numerically singular).
  double comparison_jitter = 0.0;
  /// The fits at theta_s and at the candidate had different jitters, so the one with less was evaluated
  /// again with the other's (SquaredExponentialGp::LogMarginalLikelihoodWithJitter) for the comparison.
  bool jitter_matched = false;
  /// (1 - epsilon) theta_s + epsilon theta, componentwise in the natural parameters.
  GpHyperparameters candidate{0.0, 0.0, 0.0};
  /// A gradient was not finite (e.g. overflowing alpha_i alpha_j): the ascent stopped before that step, and
  /// if it was the first, the update is rejected.
  bool non_finite_gradient = false;
};

/// Throws std::invalid_argument naming the offending field and its allowed range.
void ValidateHyperparameterUpdateSettings(const HyperparameterUpdateSettings& settings);

/// Updates the smoothed hyperparameters `*smoothed` on the data window (squared distances D, n x n,
/// lower triangle read; targets y, n <= gp->capacity()):
///  1. clamp theta_s into the bounds, fit at theta_s -> L0;
///  2. theta <- theta_s, then settings.gradient_steps steps
///     log theta <- log theta + clip(step_size * grad log p(y | X, theta) / n, +-kMaxLogStep), clamped to
///     the bounds, refitting between steps; a non-finite gradient ends the ascent where it is;
///  3. candidate = (1 - epsilon) theta_s + epsilon theta; fit at the candidate -> L1;
///  4. if L1 > L0, *smoothed = candidate, otherwise *smoothed keeps the clamped theta_s. L0 and L1 are
///     compared at the same diagonal jitter: if the two fits needed different jitter (a numerically
///     singular kernel matrix, see SquaredExponentialGp::Fit), the one with less is evaluated again with
///     the larger (one extra factorisation, no exponentials; result.jitter_matched). A likelihood that
///     rose only because one side had more jitter is thus never mistaken for an improvement.
/// On return `gp` holds the fit at the returned *smoothed with its own jitter (restored from a checkpoint on
/// rejection, no refit), or is empty (size() == 0) if even the fit at theta_s failed. Any checkpoint of `gp` is
/// discarded. If `changed_point` >= 0, the window differs from that of gp's current fit in this point
/// only (see SquaredExponentialGp::FitChangedPoint), and step 1 updates that fit in O(n^2). No heap
/// allocation. Throws std::invalid_argument for invalid settings, null pointers, or the argument errors
/// of SquaredExponentialGp::Fit.
HyperparameterUpdateResult UpdateSmoothedHyperparameters(const Eigen::Ref<const Eigen::MatrixXd>& squared_distances,
                                                         const Eigen::Ref<const Eigen::VectorXd>& targets,
                                                         const HyperparameterUpdateSettings& settings,
                                                         GpHyperparameters* smoothed, SquaredExponentialGp* gp,
                                                         Eigen::Index changed_point = -1);

}  // namespace idlearn
