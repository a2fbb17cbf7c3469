#include "solvers/hyperparameter_update.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "solvers/squared_exponential_gp.h"
#include "tests/allocation_counter.h"
#include "tests/error_message_assertions.h"
#include "tests/long_double_gp_reference.h"

namespace idlearn {
namespace {

constexpr double kPi = 3.14159265358979323846;

// ---- Independent dense references (built from the raw inputs, no Cholesky) ----

Eigen::MatrixXd ReferenceSignalCovariance(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                          const GpHyperparameters& theta) {
  Eigen::MatrixXd k(a.cols(), b.cols());
  for (Eigen::Index i = 0; i < a.cols(); ++i) {
    for (Eigen::Index j = 0; j < b.cols(); ++j) {
      k(i, j) = theta.signal_std * theta.signal_std *
                std::exp(-(a.col(i) - b.col(j)).squaredNorm() / (2.0 * theta.length_scale * theta.length_scale));
    }
  }
  return k;
}

Eigen::MatrixXd ReferenceCovariance(const Eigen::MatrixXd& x, const GpHyperparameters& theta) {
  Eigen::MatrixXd k = ReferenceSignalCovariance(x, x, theta);
  k.diagonal().array() += theta.noise_std * theta.noise_std;
  return k;
}

double ReferenceLogLikelihood(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, const GpHyperparameters& theta) {
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(ReferenceCovariance(x, theta));
  const double log_determinant = lu.matrixLU().diagonal().array().abs().log().sum();
  return -0.5 * y.dot(lu.solve(y)) - 0.5 * log_determinant - 0.5 * static_cast<double>(y.size()) * std::log(2.0 * kPi);
}

double ReferencePrediction(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, const GpHyperparameters& theta,
                           const Eigen::VectorXd& query) {
  const Eigen::VectorXd k_star = ReferenceSignalCovariance(x, query, theta).col(0);
  return k_star.dot(ReferenceCovariance(x, theta).fullPivLu().solve(y));
}

GpHyperparameters FromLog(const Eigen::Vector3d& log_theta) {
  return {std::exp(log_theta(0)), std::exp(log_theta(1)), std::exp(log_theta(2))};
}

Eigen::Vector3d ToLog(const GpHyperparameters& theta) {
  return {std::log(theta.noise_std), std::log(theta.signal_std), std::log(theta.length_scale)};
}

/// Central finite-difference gradient of the reference log likelihood in log-hyperparameters.
Eigen::Vector3d ReferenceGradient(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, const GpHyperparameters& theta) {
  const double h = 1e-5;
  Eigen::Vector3d gradient;
  for (int c = 0; c < 3; ++c) {
    Eigen::Vector3d plus = ToLog(theta), minus = ToLog(theta);
    plus(c) += h;
    minus(c) -= h;
    gradient(c) =
        (ReferenceLogLikelihood(x, y, FromLog(plus)) - ReferenceLogLikelihood(x, y, FromLog(minus))) / (2 * h);
  }
  return gradient;
}

/// A data window drawn from the GP prior with hyperparameters `truth` (inputs uniform in a box).
struct Window {
  Eigen::MatrixXd inputs;
  Eigen::VectorXd targets;
  Eigen::MatrixXd squared_distances;
};

Window DrawWindow(int dimension, int n, const GpHyperparameters& truth, std::mt19937& rng) {
  std::uniform_real_distribution<double> uniform(-2.0, 2.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  Window window;
  window.inputs.resize(dimension, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < dimension; ++i) window.inputs(i, j) = uniform(rng);
  const Eigen::MatrixXd covariance = ReferenceCovariance(window.inputs, truth);
  const Eigen::LLT<Eigen::MatrixXd> llt(covariance);
  Eigen::VectorXd z(n);
  for (int j = 0; j < n; ++j) z(j) = normal(rng);
  window.targets = llt.matrixL() * z;
  window.squared_distances.resize(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      window.squared_distances(i, j) = (window.inputs.col(i) - window.inputs.col(j)).squaredNorm();
  return window;
}

double RelativeDifference(double a, double b) { return std::abs(a - b) / std::abs(b); }

void ExpectHyperparametersEqual(const GpHyperparameters& actual, const GpHyperparameters& expected) {
  EXPECT_EQ(actual.noise_std, expected.noise_std);
  EXPECT_EQ(actual.signal_std, expected.signal_std);
  EXPECT_EQ(actual.length_scale, expected.length_scale);
}

const GpHyperparameters kTruth{0.1, 1.0, 0.8};

// ---- Tests ----

TEST(HyperparameterUpdateTest, AcceptsImprovingCandidateAsSmoothedGradientStep) {
  std::mt19937 rng(11);
  const int n = 40;
  const Window w = DrawWindow(2, n, kTruth, rng);
  HyperparameterUpdateSettings settings;
  settings.smoothing = 0.3;
  settings.gradient_steps = 1;
  settings.step_size = 0.5;
  const GpHyperparameters start{0.4, 0.6, 1.6};

  // Independent expectation: one clipped ascent step on the finite-difference gradient of the mean
  // log likelihood, then exponential smoothing in the natural parameters.
  const Eigen::Vector3d log_step =
      (settings.step_size / n * ReferenceGradient(w.inputs, w.targets, start)).cwiseMax(-0.5).cwiseMin(0.5);
  const GpHyperparameters optimised = FromLog(ToLog(start) + log_step);
  const double eps = settings.smoothing;
  const GpHyperparameters expected{(1 - eps) * start.noise_std + eps * optimised.noise_std,
                                   (1 - eps) * start.signal_std + eps * optimised.signal_std,
                                   (1 - eps) * start.length_scale + eps * optimised.length_scale};
  const double l0 = ReferenceLogLikelihood(w.inputs, w.targets, start);
  const double l1 = ReferenceLogLikelihood(w.inputs, w.targets, expected);
  ASSERT_GT(l1, l0) << "test data must make the smoothed step an improvement";

  SquaredExponentialGp gp(50);
  GpHyperparameters smoothed = start;
  const HyperparameterUpdateResult result =
      UpdateSmoothedHyperparameters(w.squared_distances, w.targets, settings, &smoothed, &gp);
  EXPECT_TRUE(result.accepted);
  EXPECT_FALSE(result.jitter_matched);  // well-conditioned fits have no jitter to match
  EXPECT_EQ(result.comparison_jitter, 0.0);
  EXPECT_LT(RelativeDifference(smoothed.noise_std, expected.noise_std), 1e-7);
  EXPECT_LT(RelativeDifference(smoothed.signal_std, expected.signal_std), 1e-7);
  EXPECT_LT(RelativeDifference(smoothed.length_scale, expected.length_scale), 1e-7);
  ExpectHyperparametersEqual(result.candidate, smoothed);
  EXPECT_NEAR(result.log_likelihood_before, l0, 1e-8 * std::abs(l0));
  EXPECT_NEAR(result.log_likelihood_after, l1, 1e-7 * std::abs(l1));
  // The GP is left fitted at the accepted hyperparameters.
  ExpectHyperparametersEqual(gp.hyperparameters(), smoothed);
  const Eigen::VectorXd query = Eigen::Vector2d(0.3, -0.4);
  Eigen::VectorXd to_query(n);
  SquaredExponentialGp::ComputeSquaredDistancesToPoint(w.inputs, query, to_query);
  EXPECT_NEAR(gp.Predict(to_query), ReferencePrediction(w.inputs, w.targets, smoothed, query), 1e-9);
}

TEST(HyperparameterUpdateTest, RejectsCandidateThatLowersLikelihood) {
  std::mt19937 rng(12);
  const int n = 40;
  const Window w = DrawWindow(2, n, kTruth, rng);
  SquaredExponentialGp gp(n);

  // Move theta_s close to the likelihood maximum with unsmoothed, well-behaved updates ...
  HyperparameterUpdateSettings settings;
  settings.smoothing = 1.0;
  settings.gradient_steps = 5;
  settings.step_size = 0.3;
  GpHyperparameters smoothed{0.3, 0.5, 1.5};
  for (int i = 0; i < 100; ++i) UpdateSmoothedHyperparameters(w.squared_distances, w.targets, settings, &smoothed, &gp);
  ASSERT_LT(ReferenceGradient(w.inputs, w.targets, smoothed).norm() / n, 1e-3);

  // ... then overshoot it: a huge step size saturates the +-0.5 log-step clip in every component.
  settings.step_size = 1e9;
  settings.gradient_steps = 1;
  const GpHyperparameters before = smoothed;
  const HyperparameterUpdateResult result =
      UpdateSmoothedHyperparameters(w.squared_distances, w.targets, settings, &smoothed, &gp);
  const double l0 = ReferenceLogLikelihood(w.inputs, w.targets, before);
  const double l1 = ReferenceLogLikelihood(w.inputs, w.targets, result.candidate);
  ASSERT_LT(l1, l0) << "the overshooting candidate must be worse (evaluated independently)";
  EXPECT_NEAR(std::abs(std::log(result.candidate.length_scale / before.length_scale)), 0.5, 1e-12);
  EXPECT_FALSE(result.accepted);
  ExpectHyperparametersEqual(smoothed, before);
  EXPECT_NEAR(result.log_likelihood_before, l0, 1e-8 * std::abs(l0));
  EXPECT_NEAR(result.log_likelihood_after, l1, 1e-8 * std::abs(l1));
  // The GP holds the kept fit again (restored, not the rejected candidate).
  ExpectHyperparametersEqual(gp.hyperparameters(), before);
  EXPECT_NEAR(gp.log_marginal_likelihood(), l0, 1e-8 * std::abs(l0));
  EXPECT_FALSE(gp.has_checkpoint());
  const Eigen::VectorXd query = Eigen::Vector2d(-0.7, 0.2);
  Eigen::VectorXd to_query(n);
  SquaredExponentialGp::ComputeSquaredDistancesToPoint(w.inputs, query, to_query);
  EXPECT_NEAR(gp.Predict(to_query), ReferencePrediction(w.inputs, w.targets, before, query), 1e-9);
}

TEST(HyperparameterUpdateTest, ZeroGradientStepsKeepsHyperparametersAndFits) {
  std::mt19937 rng(13);
  const int n = 20;
  const Window w = DrawWindow(3, n, kTruth, rng);
  HyperparameterUpdateSettings settings;
  settings.gradient_steps = 0;
  const GpHyperparameters start{0.3, 0.5, 1.5};
  GpHyperparameters smoothed = start;
  SquaredExponentialGp gp(n);
  const HyperparameterUpdateResult result =
      UpdateSmoothedHyperparameters(w.squared_distances, w.targets, settings, &smoothed, &gp);
  EXPECT_FALSE(result.accepted);
  ExpectHyperparametersEqual(smoothed, start);
  const double l0 = ReferenceLogLikelihood(w.inputs, w.targets, start);
  EXPECT_NEAR(result.log_likelihood_before, l0, 1e-8 * std::abs(l0));
  EXPECT_EQ(result.log_likelihood_after, result.log_likelihood_before);
  EXPECT_EQ(gp.size(), n);
  EXPECT_NEAR(gp.log_marginal_likelihood(), l0, 1e-8 * std::abs(l0));
}

TEST(HyperparameterUpdateTest, HyperparametersStayWithinBounds) {
  std::mt19937 rng(14);
  const int n = 30;
  const Window w = DrawWindow(2, n, kTruth, rng);
  HyperparameterUpdateSettings settings;
  settings.smoothing = 1.0;
  settings.gradient_steps = 3;
  settings.step_size = 1e6;  // every step saturates the clip, pushing hard against the bounds
  settings.lower = {0.2, 0.4, 1.0};
  settings.upper = {0.5, 0.6, 1.2};
  SquaredExponentialGp gp(n);
  // Start outside the box: the update first clamps theta_s into it.
  GpHyperparameters smoothed{0.01, 5.0, 1.1};
  const GpHyperparameters clamped{0.2, 0.6, 1.1};
  for (int i = 0; i < 20; ++i) {
    const HyperparameterUpdateResult result =
        UpdateSmoothedHyperparameters(w.squared_distances, w.targets, settings, &smoothed, &gp);
    if (i == 0) {
      const double l0 = ReferenceLogLikelihood(w.inputs, w.targets, clamped);
      EXPECT_NEAR(result.log_likelihood_before, l0, 1e-8 * std::abs(l0));
    }
    for (const GpHyperparameters& theta : {smoothed, result.candidate}) {
      EXPECT_GE(theta.noise_std, settings.lower.noise_std);
      EXPECT_LE(theta.noise_std, settings.upper.noise_std);
      EXPECT_GE(theta.signal_std, settings.lower.signal_std);
      EXPECT_LE(theta.signal_std, settings.upper.signal_std);
      EXPECT_GE(theta.length_scale, settings.lower.length_scale);
      EXPECT_LE(theta.length_scale, settings.upper.length_scale);
    }
  }
}

TEST(HyperparameterUpdateTest, InvalidSettingsThrowNamingTheField) {
  const auto expect_message = [](const HyperparameterUpdateSettings& settings, const std::string& field) {
    EXPECT_THROWS_MESSAGE(ValidateHyperparameterUpdateSettings(settings), std::invalid_argument, field);
  };
  const HyperparameterUpdateSettings valid;
  EXPECT_NO_THROW(ValidateHyperparameterUpdateSettings(valid));
  HyperparameterUpdateSettings s = valid;
  s.smoothing = 0.0;
  expect_message(s, "smoothing");
  s.smoothing = 1.5;
  expect_message(s, "smoothing");
  s = valid;
  s.gradient_steps = -1;
  expect_message(s, "gradient_steps");
  s = valid;
  s.step_size = 0.0;
  expect_message(s, "step_size");
  s.step_size = std::nan("");
  expect_message(s, "step_size");
  s = valid;
  s.lower.noise_std = 0.0;
  expect_message(s, "lower.noise_std");
  s = valid;
  s.lower.signal_std = -1.0;
  expect_message(s, "lower.signal_std");
  s = valid;
  s.upper.length_scale = 0.5 * s.lower.length_scale;
  expect_message(s, "upper.length_scale");

  // UpdateSmoothedHyperparameters validates too, and rejects null outputs.
  SquaredExponentialGp gp(3);
  GpHyperparameters smoothed{1.0, 1.0, 1.0};
  const Eigen::MatrixXd d = Eigen::MatrixXd::Zero(3, 3);
  const Eigen::VectorXd y = Eigen::VectorXd::Zero(3);
  s = valid;
  s.smoothing = 2.0;
  EXPECT_THROW(UpdateSmoothedHyperparameters(d, y, s, &smoothed, &gp), std::invalid_argument);
  EXPECT_THROW(UpdateSmoothedHyperparameters(d, y, valid, nullptr, &gp), std::invalid_argument);
  EXPECT_THROW(UpdateSmoothedHyperparameters(d, y, valid, &smoothed, nullptr), std::invalid_argument);
}

TEST(HyperparameterUpdateTest, NonFiniteGradientIsARejectedUpdateNotAThrow) {
  // Targets of +-1e148 at sigma_y = sigma_f = 1e-4 (K ~ 2e-8 I): the fit and its likelihood are finite
  // (y^T alpha ~ 3e304), but alpha_i alpha_j ~ 2.5e311 overflows, so the gradient is not finite. The step is
  // not taken: the update is rejected and the fit at theta_s is kept.
  const int n = 6;
  Eigen::MatrixXd x(2, n);
  for (int i = 0; i < n; ++i) x.col(i) << 0.3 * i, std::sin(static_cast<double>(i));
  Eigen::MatrixXd d(n, n);
  SquaredExponentialGp::ComputeSquaredDistances(x, d);
  Eigen::VectorXd y(n);
  for (int i = 0; i < n; ++i) y(i) = (i % 2 == 0 ? 1.0 : -1.0) * 1e148;
  const GpHyperparameters start{1e-4, 1e-4, 1.0};
  SquaredExponentialGp gp(n);
  ASSERT_TRUE(gp.Fit(d, y, start));
  ASSERT_TRUE(std::isfinite(gp.log_marginal_likelihood()));
  ASSERT_FALSE(gp.LogLikelihoodGradient().allFinite());
  GpHyperparameters smoothed = start;
  HyperparameterUpdateResult result;
  ASSERT_NO_THROW(result = UpdateSmoothedHyperparameters(d, y, HyperparameterUpdateSettings{}, &smoothed, &gp));
  EXPECT_FALSE(result.accepted);
  EXPECT_TRUE(result.non_finite_gradient);
  ExpectHyperparametersEqual(smoothed, start);
  EXPECT_EQ(gp.size(), n);
  EXPECT_EQ(gp.log_marginal_likelihood(), result.log_likelihood_before);
}

TEST(HyperparameterUpdateTest, FailedFitAtSmoothedHyperparametersLeavesPrior) {
  SquaredExponentialGp gp(4);
  Eigen::MatrixXd d = Eigen::MatrixXd::Ones(4, 4);
  d.diagonal().setZero();
  Eigen::VectorXd y = Eigen::VectorXd::Ones(4);
  y(2) = std::nan("");
  const GpHyperparameters start{0.1, 1.0, 1.0};
  GpHyperparameters smoothed = start;
  const HyperparameterUpdateResult result =
      UpdateSmoothedHyperparameters(d, y, HyperparameterUpdateSettings{}, &smoothed, &gp);
  EXPECT_FALSE(result.accepted);
  EXPECT_EQ(result.log_likelihood_before, -std::numeric_limits<double>::infinity());
  ExpectHyperparametersEqual(smoothed, start);
  EXPECT_EQ(gp.size(), 0);
}

/// A window of `locations` random points in 2-D, each observed twice: targets scale * f(x) plus, if
/// noise > 0, independent noise per observation.
Window DuplicatedWindow(int locations, double scale, double noise, std::mt19937& rng) {
  std::uniform_real_distribution<double> uniform(-2.0, 2.0);
  std::normal_distribution<double> normal(0.0, noise > 0.0 ? noise : 1.0);
  Window window;
  const int n = 2 * locations;
  window.inputs.resize(2, n);
  for (int j = 0; j < locations; ++j) {
    window.inputs.col(j) << uniform(rng), uniform(rng);
    window.inputs.col(j + locations) = window.inputs.col(j);
  }
  window.targets.resize(n);
  for (int j = 0; j < n; ++j) {
    const Eigen::Vector2d x = window.inputs.col(j);
    window.targets(j) =
        scale * (std::sin(1.3 * x(0)) + 0.5 * std::cos(x.sum())) + (noise > 0.0 ? noise * normal(rng) : 0.0);
  }
  window.squared_distances.resize(n, n);
  SquaredExponentialGp::ComputeSquaredDistances(window.inputs, window.squared_distances);
  return window;
}

/// Runs one update from `start` and checks its likelihood comparison against the long double reference:
/// both sides at the larger of the jitters that separate fits of theta_s and of the candidate need, the
/// decision that of the reference, and the GP left with the kept fit at its own jitter. `relative_tolerance`
/// reflects the conditioning of the jittered K (cond ~ n / 1e-10: about 1e-5 relative in double).
/// Returns (jitter at theta_s, jitter at the candidate).
std::pair<double, double> ExpectComparisonAtTheSameJitter(const Window& w, const HyperparameterUpdateSettings& settings,
                                                          const GpHyperparameters& start, double relative_tolerance) {
  const int n = static_cast<int>(w.targets.size());
  SquaredExponentialGp gp(n);
  GpHyperparameters smoothed = start;
  const HyperparameterUpdateResult result =
      UpdateSmoothedHyperparameters(w.squared_distances, w.targets, settings, &smoothed, &gp);
  SquaredExponentialGp probe(n);
  EXPECT_TRUE(probe.Fit(w.squared_distances, w.targets, start));
  const double start_jitter = probe.jitter();
  EXPECT_TRUE(probe.Fit(w.squared_distances, w.targets, result.candidate));
  const double candidate_jitter = probe.jitter();
  EXPECT_NE(start_jitter, candidate_jitter);
  EXPECT_TRUE(result.jitter_matched);
  const double common = std::max(start_jitter, candidate_jitter);
  EXPECT_EQ(result.comparison_jitter, common);
  const double before = testing::LongDoubleGpReference(w.inputs, w.targets, start, common).log_likelihood;
  const double after = testing::LongDoubleGpReference(w.inputs, w.targets, result.candidate, common).log_likelihood;
  EXPECT_NEAR(result.log_likelihood_before, before, relative_tolerance * std::abs(before));
  EXPECT_NEAR(result.log_likelihood_after, after, relative_tolerance * std::abs(after));
  // The decision is the reference's (the test data keep the two apart by more than the tolerance).
  EXPECT_GT(std::abs(after - before), 2.0 * relative_tolerance * (std::abs(before) + std::abs(after)));
  EXPECT_EQ(result.accepted, after > before);
  EXPECT_EQ(result.accepted, result.log_likelihood_after > result.log_likelihood_before);
  ExpectHyperparametersEqual(smoothed, result.accepted ? result.candidate : start);
  ExpectHyperparametersEqual(gp.hyperparameters(), smoothed);
  EXPECT_EQ(gp.jitter(), result.accepted ? candidate_jitter : start_jitter);
  return {start_jitter, candidate_jitter};
}

TEST(HyperparameterUpdateTest, JitteredThetaSIsComparedWithAPlainCandidateAtItsJitter) {
  // Duplicated noisy observations at (sigma_y, sigma_f) = (1e-4, 1e3), the corner of the default bounds: K is
  // numerically singular and is jittered; twenty saturated steps lead to a candidate that needs no jitter.
  // The candidate's likelihood is evaluated again with theta_s's jitter, where the plain value would differ.
  std::mt19937 rng(17);
  const Window w = DuplicatedWindow(8, 1.0, 0.1, rng);
  HyperparameterUpdateSettings settings;
  settings.smoothing = 1.0;
  settings.gradient_steps = 20;
  settings.step_size = 1e9;
  const GpHyperparameters start{1e-4, 1e3, 1.0};
  const auto [start_jitter, candidate_jitter] = ExpectComparisonAtTheSameJitter(w, settings, start, 1e-4);
  EXPECT_GT(start_jitter, 0.0);
  EXPECT_EQ(candidate_jitter, 0.0);
  // Evaluated without theta_s's jitter, the candidate's likelihood would be measurably different.
  SquaredExponentialGp gp(static_cast<int>(w.targets.size()));
  GpHyperparameters smoothed = start;
  const HyperparameterUpdateResult result =
      UpdateSmoothedHyperparameters(w.squared_distances, w.targets, settings, &smoothed, &gp);
  const double plain = testing::LongDoubleGpReference(w.inputs, w.targets, result.candidate).log_likelihood;
  EXPECT_GT(std::abs(result.log_likelihood_after - plain), 1e-6 * std::abs(plain));
}

TEST(HyperparameterUpdateTest, ThetaSIsEvaluatedAgainAtTheLargerJitterOfAJitteredCandidate) {
  // Duplicated noise-free observations of a large signal at sigma_y = 1e-4, sigma_f = 300: K is numerically
  // singular at theta_s and at the candidate, whose larger sigma_f makes its jitter (1e-10 trace(K) / n)
  // larger; theta_s's fit is evaluated again (from the checkpoint) with the candidate's jitter.
  std::mt19937 rng(19);
  const Window w = DuplicatedWindow(8, 1000.0, 0.0, rng);
  HyperparameterUpdateSettings settings;
  settings.smoothing = 0.5;
  settings.gradient_steps = 1;
  settings.step_size = 1e9;
  const GpHyperparameters start{1e-4, 300.0, 1.0};
  const auto [start_jitter, candidate_jitter] = ExpectComparisonAtTheSameJitter(w, settings, start, 1e-4);
  EXPECT_GT(start_jitter, 0.0);
  EXPECT_GT(candidate_jitter, start_jitter);
}

TEST(HyperparameterUpdateTest, RepeatedUpdatesMoveTowardTrueHyperparameters) {
  // Sliding-window-like stream: a fresh window from the same GP at each update.
  std::mt19937 rng(15);
  const int n = 50;
  const int kWindows = 12;
  std::vector<Window> windows;
  for (int i = 0; i < kWindows; ++i) windows.push_back(DrawWindow(2, n, kTruth, rng));
  HyperparameterUpdateSettings settings;
  settings.smoothing = 0.5;
  settings.gradient_steps = 1;
  settings.step_size = 1.0;
  const GpHyperparameters start{0.5, 0.3, 2.5};
  GpHyperparameters smoothed = start;
  SquaredExponentialGp gp(n);
  int accepted = 0;
  const int kUpdates = 600;
  for (int i = 0; i < kUpdates; ++i) {
    const Window& w = windows[i % kWindows];
    accepted += UpdateSmoothedHyperparameters(w.squared_distances, w.targets, settings, &smoothed, &gp).accepted;
  }
  EXPECT_GT(accepted, 0);
  const Eigen::Vector3d initial_error = (ToLog(start) - ToLog(kTruth)).cwiseAbs();
  const Eigen::Vector3d final_error = (ToLog(smoothed) - ToLog(kTruth)).cwiseAbs();
  for (int c = 0; c < 3; ++c) {
    EXPECT_LT(final_error(c), 0.5 * initial_error(c)) << "component " << c;
    EXPECT_LT(final_error(c), std::log(2.0)) << "component " << c;  // window-to-window MLE scatter
  }
}

TEST(HyperparameterUpdateTest, NoHeapAllocationDuringUpdates) {
  std::mt19937 rng(16);
  const int n = 50;
  const Window w = DrawWindow(6, n, kTruth, rng);
  SquaredExponentialGp gp(n);
  HyperparameterUpdateSettings settings;
  settings.gradient_steps = 3;
  GpHyperparameters smoothed{0.3, 0.5, 2.0};
  Eigen::MatrixXd d(n, n);
  Eigen::VectorXd to_query(n);
  const Eigen::VectorXd query = w.inputs.col(0);
  double prediction = 0.0;
  int accepted = 0;
  // Singular windows: comparisons at the same jitter, the candidate's and theta_s's (from the checkpoint).
  const Window noisy = DuplicatedWindow(8, 1.0, 0.1, rng), noise_free = DuplicatedWindow(8, 1000.0, 0.0, rng);
  HyperparameterUpdateSettings far = settings, near = settings;
  far.smoothing = 1.0;
  far.gradient_steps = 20;
  far.step_size = 1e9;
  near.smoothing = 0.5;
  near.gradient_steps = 1;
  near.step_size = 1e9;
  SquaredExponentialGp singular_gp(16);
  GpHyperparameters singular_start{1e-4, 1e3, 1.0}, singular_jittered{1e-4, 300.0, 1.0};
  int matched = 0;
  std::int64_t allocations = -1;
  {
    testing::ScopedAllocationCounter counter;
    matched += UpdateSmoothedHyperparameters(noisy.squared_distances, noisy.targets, far, &singular_start, &singular_gp)
                   .jitter_matched;
    matched += UpdateSmoothedHyperparameters(noise_free.squared_distances, noise_free.targets, near, &singular_jittered,
                                             &singular_gp)
                   .jitter_matched;
    for (int i = 0; i < 10; ++i) {
      SquaredExponentialGp::ComputeSquaredDistances(w.inputs, d);
      accepted += UpdateSmoothedHyperparameters(d, w.targets, settings, &smoothed, &gp).accepted;
      SquaredExponentialGp::ComputeSquaredDistancesToPoint(w.inputs, query, to_query);
      prediction += gp.Predict(to_query) + gp.PredictiveVariance(to_query);
    }
    settings.step_size = 1e9;  // rejected candidates: the restore path
    for (int i = 0; i < 3; ++i) UpdateSmoothedHyperparameters(d, w.targets, settings, &smoothed, &gp);
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(accepted, 0);
  EXPECT_EQ(matched, 2);
  EXPECT_TRUE(std::isfinite(prediction));
}

}  // namespace
}  // namespace idlearn
