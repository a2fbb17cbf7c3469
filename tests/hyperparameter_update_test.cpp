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
#include <vector>

#include "solvers/squared_exponential_gp.h"
#include "tests/allocation_counter.h"
#include "tests/error_message_assertions.h"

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
  std::int64_t allocations = -1;
  {
    testing::ScopedAllocationCounter counter;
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
  EXPECT_TRUE(std::isfinite(prediction));
}

}  // namespace
}  // namespace idlearn
