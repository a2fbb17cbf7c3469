#include "blocks/kalman_acceleration_estimator.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
#include <tuple>
#include <utility>
#include <vector>

#include "blocks/finite_difference_estimator.h"
#include "blocks/framework/block.h"
#include "blocks/framework/context.h"
#include "blocks/framework/diagram.h"
#include "blocks/framework/diagram_builder.h"
#include "blocks/framework/simulator.h"
#include "tests/allocation_counter.h"
#include "tests/error_message_assertions.h"
#include "tests/motion_estimator_run.h"

namespace idlearn {
namespace {

constexpr double kDt = 0.001;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Outputs {
  std::vector<Eigen::VectorXd> qdot, qdd;
  std::int64_t rejected = 0;
};

/// Feeds `samples` (joints x ticks) through a KalmanAccelerationEstimator and records its outputs at every
/// tick; `initial` (q0, qdot0, qdd0 per joint as columns) sets the initial motion if not empty.
Outputs RunEstimator(const Eigen::MatrixXd& samples, double dt, double measurement_std, double jerk_psd,
                     const Eigen::MatrixXd& initial = {}) {
  Outputs run;
  testing::EstimatorOutputs outputs = testing::RunMotionEstimator<KalmanAccelerationEstimator>(
      samples, initial,
      [&run](const KalmanAccelerationEstimator& e, const Context& c) { run.rejected = e.RejectedSamples(c); }, dt,
      measurement_std, jerk_psd);
  run.qdot = std::move(outputs.qdot);
  run.qdd = std::move(outputs.qdd);
  return run;
}

/// Two joints moving with constant acceleration: q_j(t) = q0_j + v0_j t + a0_j t^2 / 2.
struct ConstantAcceleration {
  Eigen::Vector2d q0{0.4, -1.3}, v0{-0.8, 2.0}, a0{3.5, -6.0};
  Eigen::MatrixXd Samples(int ticks, double dt) const {
    Eigen::MatrixXd q(2, ticks);
    for (int k = 0; k < ticks; ++k) q.col(k) = Position(k * dt);
    return q;
  }
  Eigen::Vector2d Position(double t) const { return q0 + v0 * t + 0.5 * a0 * t * t; }
  Eigen::Vector2d Velocity(double t) const { return v0 + a0 * t; }
};

/// Spectral radius of the filter's error dynamics (I - K H) F.
double ClosedLoopRadius(const KalmanAccelerationEstimator& estimator) {
  Eigen::Matrix3d i_minus_kh = Eigen::Matrix3d::Identity();
  i_minus_kh.col(0) -= estimator.steady_state_gain();
  return (i_minus_kh * estimator.transition()).eigenvalues().cwiseAbs().maxCoeff();
}

TEST(KalmanAccelerationEstimatorTest, ConvergesToTheTrueMotionOfConstantAcceleration) {
  constexpr double kSigma = 1e-5, kJerkPsd = 1e2;
  const KalmanAccelerationEstimator estimator(2, kDt, kSigma, kJerkPsd);
  const double radius = ClosedLoopRadius(estimator);
  ASSERT_LT(radius, 0.9);  // so the initial error shrinks by far more than 1e-12 in 300 ticks
  const ConstantAcceleration motion;
  constexpr int kTicks = 400;
  const Outputs run = RunEstimator(motion.Samples(kTicks, kDt), kDt, kSigma, kJerkPsd);  // from a zero state
  for (int j = 0; j < 2; ++j) {
    EXPECT_GT(std::abs(run.qdd[2][j] - motion.a0[j]), 1.0) << "the start is not already converged";
  }
  for (int k = 300; k < kTicks; ++k) {
    const double t = k * kDt;
    for (int j = 0; j < 2; ++j) {
      EXPECT_NEAR(run.qdd[k][j], motion.a0[j], 1e-6) << "tick " << k;
      EXPECT_NEAR(run.qdot[k][j], motion.Velocity(t)[j], 1e-6) << "tick " << k;  // the velocity at t_k
    }
  }
  EXPECT_EQ(run.rejected, 0);
}

TEST(KalmanAccelerationEstimatorTest, InitialMotionMakesEveryTickExactOnConstantAcceleration) {
  const ConstantAcceleration motion;
  Eigen::MatrixXd initial(2, 3);
  initial << motion.q0, motion.v0, motion.a0;
  constexpr int kTicks = 100;
  const Outputs run = RunEstimator(motion.Samples(kTicks, kDt), kDt, 1e-5, 1e2, initial);
  for (int k = 0; k < kTicks; ++k) {
    for (int j = 0; j < 2; ++j) {
      EXPECT_NEAR(run.qdd[k][j], motion.a0[j], 1e-9 * std::abs(motion.a0[j])) << "tick " << k;
      EXPECT_NEAR(run.qdot[k][j], motion.Velocity(k * kDt)[j], 1e-9 * 10.0) << "tick " << k;
    }
  }
}

/// The covariance recursion of the time-varying filter from P0, in long double, in the physical units:
///   P- = F P F^T + Q,  K = P- H^T / (H P- H^T + R),  P = (I - K H) P- (I - K H)^T + K R K^T (Joseph form),
/// until the gain stops changing. Returns (K, P, P-).
struct TimeVaryingLimit {
  Eigen::Vector3d gain;
  Eigen::Matrix3d filtered, predicted;
  int steps = 0;
};
TimeVaryingLimit IterateTimeVaryingFilter(double dt, double sigma, double jerk_psd) {
  using Matrix = Eigen::Matrix<long double, 3, 3>;
  using Vector = Eigen::Matrix<long double, 3, 1>;
  const long double h = dt, s = jerk_psd, r = static_cast<long double>(sigma) * sigma;
  Matrix f;
  f << 1, h, h * h / 2, 0, 1, h, 0, 0, 1;
  Matrix q;
  q << std::pow(h, 5) / 20, std::pow(h, 4) / 8, std::pow(h, 3) / 6,  //
      std::pow(h, 4) / 8, std::pow(h, 3) / 3, h * h / 2,             //
      std::pow(h, 3) / 6, h * h / 2, h;
  q *= s;
  Matrix p = Matrix::Zero();  // a prior that knows nothing would be large; an exact one converges as well
  p.diagonal() << 1.0L, 1.0L / (h * h), 1.0L / (h * h * h * h);
  Vector k = Vector::Zero(), previous = Vector::Constant(1e300L);
  Matrix predicted;
  TimeVaryingLimit limit;
  for (int step = 0; step < 2000000; ++step) {
    predicted = f * p * f.transpose() + q;
    k = predicted.col(0) / (predicted(0, 0) + r);
    Matrix i_minus_kh = Matrix::Identity();
    i_minus_kh.col(0) -= k;
    p = i_minus_kh * predicted * i_minus_kh.transpose() + r * k * k.transpose();
    limit.steps = step + 1;
    if (((k - previous).cwiseAbs().array() <= 1e-16L * k.cwiseAbs().array()).all()) break;
    previous = k;
  }
  limit.gain = k.cast<double>();
  limit.filtered = p.cast<double>();
  limit.predicted = predicted.cast<double>();
  return limit;
}

TEST(KalmanAccelerationEstimatorTest, SteadyStateGainIsTheLimitOfTheTimeVaryingRecursion) {
  // S dt^5 / sigma^2 from 1e-12 to 3e4: time constants from a fraction of a tick to about a hundred ticks.
  for (const auto& [dt, sigma, jerk_psd] :
       {std::tuple{0.001, 1e-4, 1e-1}, std::tuple{0.001, 1e-5, 1e2}, std::tuple{0.01, 1e-4, 1e4},
        std::tuple{0.01, 1e-3, 1e8}, std::tuple{0.001, 1e-3, 1e-3}, std::tuple{0.002, 1e-6, 1e6}}) {
    const KalmanAccelerationEstimator estimator(1, dt, sigma, jerk_psd);
    const TimeVaryingLimit limit = IterateTimeVaryingFilter(dt, sigma, jerk_psd);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(estimator.steady_state_gain()[i] / limit.gain[i], 1.0, 1e-9)
          << "dt " << dt << " sigma " << sigma << " S " << jerk_psd << " entry " << i << " after " << limit.steps;
      for (int c = 0; c < 3; ++c) {
        const double scale_f = std::sqrt(limit.filtered(i, i) * limit.filtered(c, c));
        const double scale_p = std::sqrt(limit.predicted(i, i) * limit.predicted(c, c));
        EXPECT_NEAR(estimator.steady_state_covariance()(i, c), limit.filtered(i, c), 1e-9 * scale_f);
        EXPECT_NEAR(estimator.predicted_covariance()(i, c), limit.predicted(i, c), 1e-9 * scale_p);
      }
    }
    // The lag-one smoother knows more about t_k - dt than the filter did at t_k - dt.
    EXPECT_LT(estimator.lag_one_covariance()(2, 2), estimator.steady_state_covariance()(2, 2));
    EXPECT_LT(ClosedLoopRadius(estimator), 1.0);
  }
}

TEST(KalmanAccelerationEstimatorTest, SteadyStateSatisfiesTheRiccatiEquationOverFiftySixDecadesOfNoiseRatio) {
  // lambda = S dt^5 / sigma^2 from 1e-40 to 1e16 in steps of 100x (dt = 0.001, sigma = 1e-4): the solution
  // is a fixed point of one prediction and one measurement update, entry by entry relative to the
  // diagonal, and the closed loop is stable.
  const double dt = 0.001, sigma = 1e-4;
  for (int decade = -40; decade <= 16; decade += 2) {
    const double lambda = std::pow(10.0, decade);
    const double jerk_psd = lambda * sigma * sigma / std::pow(dt, 5);
    const KalmanAccelerationEstimator estimator(1, dt, sigma, jerk_psd);
    const Eigen::Matrix3d& f = estimator.transition();
    const Eigen::Matrix3d& p = estimator.steady_state_covariance();
    const Eigen::Matrix3d& predicted = estimator.predicted_covariance();
    const Eigen::Matrix3d next_predicted = f * p * f.transpose() + estimator.process_covariance();
    const Eigen::Vector3d gain = predicted.col(0) / (predicted(0, 0) + sigma * sigma);
    // Joseph form: P - K H P- cancels where P- is far above sigma^2 (large lambda).
    Eigen::Matrix3d i_minus_kh = Eigen::Matrix3d::Identity();
    i_minus_kh.col(0) -= gain;
    const Eigen::Matrix3d next_filtered =
        i_minus_kh * predicted * i_minus_kh.transpose() + sigma * sigma * gain * gain.transpose();
    for (int i = 0; i < 3; ++i) {
      ASSERT_TRUE(std::isfinite(estimator.steady_state_gain()[i])) << "lambda " << lambda;
      EXPECT_NEAR(estimator.steady_state_gain()[i], gain[i], 1e-9 * std::abs(gain[i])) << "lambda " << lambda;
      for (int c = 0; c < 3; ++c) {
        const double scale_p = std::sqrt(predicted(i, i) * predicted(c, c));
        const double scale_f = std::sqrt(p(i, i) * p(c, c));
        EXPECT_NEAR(next_predicted(i, c), predicted(i, c), 1e-8 * scale_p) << "lambda " << lambda;
        EXPECT_NEAR(next_filtered(i, c), p(i, c), 1e-8 * scale_f) << "lambda " << lambda;
      }
    }
    EXPECT_LT(ClosedLoopRadius(estimator), 1.0) << "lambda " << lambda;
  }
}

TEST(KalmanAccelerationEstimatorTest, ErrorVariancesApproachTheSteadyStateCovariances) {
  // The truth is the filter's own model: white jerk of density S, exactly discretised, measured with
  // white noise sigma. The errors' sample variances must then be the covariances the filter predicts:
  // "qdot" (the velocity at t_k) that of the filtered state, "qdd_actual" (the acceleration at
  // t_k - dt) that of the lag-one smoother.
  // S dt^5 / sigma^2 = 0.1 (errors decay by 1/e in about 3 ticks): the smoother's variance is well below the filter's.
  constexpr double kSigma = 1e-5, kJerkPsd = 1e4;
  constexpr int kTicks = 100000, kSettle = 1000;
  const KalmanAccelerationEstimator estimator(1, kDt, kSigma, kJerkPsd);
  const Eigen::Matrix3d noise_factor = estimator.process_covariance().llt().matrixL();
  std::mt19937 generator(1234);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Eigen::Vector3d> truth(kTicks);
  Eigen::MatrixXd samples(1, kTicks);
  truth[0] = Eigen::Vector3d(0.1, -0.2, 1.0);
  for (int k = 0; k < kTicks; ++k) {
    if (k > 0) {
      truth[k] = estimator.transition() * truth[k - 1] +
                 noise_factor * Eigen::Vector3d(normal(generator), normal(generator), normal(generator));
    }
    samples(0, k) = truth[k][0] + kSigma * normal(generator);
  }
  Eigen::MatrixXd initial(1, 3);
  initial << truth[0].transpose();
  const Outputs run = RunEstimator(samples, kDt, kSigma, kJerkPsd, initial);
  double sum_v = 0.0, sum_a = 0.0, sum_now = 0.0, sum_fd = 0.0;
  int count = 0;
  for (int k = kSettle; k < kTicks; ++k) {
    const double error_v = run.qdot[k][0] - truth[k][1];
    const double error_a = run.qdd[k][0] - truth[k - 1][2];
    sum_now += (run.qdd[k][0] - truth[k][2]) * (run.qdd[k][0] - truth[k][2]);
    const double error_fd =
        (samples(0, k) - 2.0 * samples(0, k - 1) + samples(0, k - 2)) / (kDt * kDt) - truth[k - 1][2];
    sum_v += error_v * error_v;
    sum_a += error_a * error_a;
    sum_fd += error_fd * error_fd;
    ++count;
  }
  const double variance_v = sum_v / count, variance_a = sum_a / count;
  std::printf(
      "qdot error variance %.6g (filter P11 %.6g), qdd_actual %.6g (smoother Ps22 %.6g, filter P22 %.6g), "
      "qdd_actual against the acceleration at t_k %.6g, backward differences %.6g\n",
      variance_v, estimator.steady_state_covariance()(1, 1), variance_a, estimator.lag_one_covariance()(2, 2),
      estimator.steady_state_covariance()(2, 2), sum_now / count, sum_fd / count);
  EXPECT_NEAR(variance_v / estimator.steady_state_covariance()(1, 1), 1.0, 0.1);
  EXPECT_NEAR(variance_a / estimator.lag_one_covariance()(2, 2), 1.0, 0.1);
  EXPECT_LT(variance_a, 0.8 * sum_now / count);  // it is the acceleration of t_k - dt, not of t_k
  EXPECT_LT(variance_a, 0.1 * sum_fd / count);
}

TEST(KalmanAccelerationEstimatorTest, NonFiniteSamplesAreSkippedAndCounted) {
  // A second implementation of the documented recursion with the block's gains: per joint
  // x- = F x, e = q - x-_0, qdot = x-_1 + K_1 e, qdd_actual = x_2 + (J K)_2 e, x <- x- + K e; a sample with
  // a non-finite entry sets e = 0 for every joint.
  constexpr double kSigma = 1e-4, kJerkPsd = 1e3;
  constexpr int kTicks = 300;
  const ConstantAcceleration motion;
  Eigen::MatrixXd samples = motion.Samples(kTicks, kDt);
  std::mt19937 generator(99);
  std::normal_distribution<double> noise(0.0, kSigma);
  for (int k = 0; k < kTicks; ++k) samples.col(k) += Eigen::Vector2d(noise(generator), noise(generator));
  const std::vector<int> bad_ticks = {40, 41, 42, 120, 200};
  samples(0, 40) = kNaN;
  samples(1, 41) = std::numeric_limits<double>::infinity();
  samples.col(42) = Eigen::Vector2d(kNaN, kNaN);  // counted once
  samples(1, 120) = -std::numeric_limits<double>::infinity();
  samples(0, 200) = kNaN;
  Eigen::MatrixXd initial(2, 3);
  initial << motion.q0, motion.v0, motion.a0;
  const Outputs run = RunEstimator(samples, kDt, kSigma, kJerkPsd, initial);
  EXPECT_EQ(run.rejected, static_cast<std::int64_t>(bad_ticks.size()));

  const KalmanAccelerationEstimator estimator(2, kDt, kSigma, kJerkPsd);
  const Eigen::Matrix3d f = estimator.transition();
  const Eigen::Vector3d k_gain = estimator.steady_state_gain();
  const double smoother_gain = estimator.lag_one_gain()[2];
  std::vector<Eigen::Vector3d> x(2);
  for (int j = 0; j < 2; ++j) x[j] = f.inverse() * Eigen::Vector3d(motion.q0[j], motion.v0[j], motion.a0[j]);
  for (int k = 0; k < kTicks; ++k) {
    const bool finite = samples.col(k).allFinite();
    EXPECT_EQ(finite, std::find(bad_ticks.begin(), bad_ticks.end(), k) == bad_ticks.end());
    for (int j = 0; j < 2; ++j) {
      const Eigen::Vector3d predicted = f * x[j];
      const double e = finite ? samples(j, k) - predicted[0] : 0.0;
      ASSERT_TRUE(std::isfinite(run.qdot[k][j]) && std::isfinite(run.qdd[k][j])) << "tick " << k;
      EXPECT_NEAR(run.qdot[k][j], predicted[1] + k_gain[1] * e, 1e-9 * (1.0 + std::abs(predicted[1]))) << "tick " << k;
      EXPECT_NEAR(run.qdd[k][j], x[j][2] + smoother_gain * e, 1e-9 * (1.0 + std::abs(x[j][2]))) << "tick " << k;
      x[j] = predicted + k_gain * e;
    }
  }
  // Never ingested: at the end the estimate is within 5 of its predicted stds of the motion's.
  const double std_a = std::sqrt(estimator.lag_one_covariance()(2, 2));
  for (int j = 0; j < 2; ++j) EXPECT_NEAR(run.qdd[kTicks - 1][j], motion.a0[j], 5.0 * std_a);
}

TEST(KalmanAccelerationEstimatorTest, PortsAreThoseOfTheFiniteDifferenceEstimator) {
  const KalmanAccelerationEstimator kalman(3, kDt, 1e-4, 1e2);
  const FiniteDifferenceEstimator fd(3, kDt);
  ASSERT_EQ(kalman.num_inputs(), fd.num_inputs());
  ASSERT_EQ(kalman.num_outputs(), fd.num_outputs());
  EXPECT_EQ(kalman.input_name(0), fd.input_name(0));
  EXPECT_EQ(kalman.input_size(0), fd.input_size(0));
  for (int i = 0; i < kalman.num_outputs(); ++i) {
    EXPECT_EQ(kalman.output_name(i), fd.output_name(i));
    EXPECT_EQ(kalman.output_size(i), fd.output_size(i));
    EXPECT_EQ(kalman.output_dependencies(i), std::vector<int>{0});
  }
  EXPECT_EQ(kalman.update_period_sec(), kDt);
}

TEST(KalmanAccelerationEstimatorTest, SetInitialMotionChecksItsVectors) {
  DiagramBuilder builder;
  auto& source = builder.Add<testing::ScriptedPositions>("source", Eigen::MatrixXd::Zero(2, 1));
  auto& estimator = builder.Add<KalmanAccelerationEstimator>("estimator", 2, kDt, 1e-4, 1e2);
  builder.Connect(source.output("q"), estimator.input("q"));
  const Diagram diagram = builder.Build();
  auto context = diagram.CreateContext();
  const Eigen::Vector3d wrong = Eigen::Vector3d::Zero();
  EXPECT_THROWS_MESSAGE(estimator.SetInitialMotion(*context, wrong, wrong, wrong), std::invalid_argument,
                        "KalmanAccelerationEstimator", "2 entries");
  const Eigen::Vector2d ok = Eigen::Vector2d::Zero(), bad(0.0, kNaN);
  EXPECT_THROWS_MESSAGE(estimator.SetInitialMotion(*context, ok, bad, ok), std::invalid_argument, "finite");
}

TEST(KalmanAccelerationEstimatorTest, RejectsInvalidParametersNamingThem) {
  using K = KalmanAccelerationEstimator;
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROWS_MESSAGE(K(0, kDt, 1e-4, 1e2), std::invalid_argument, "KalmanAccelerationEstimator", "num_joints",
                        ">= 1", "got 0");
  EXPECT_THROWS_MESSAGE(K(1, 0.0, 1e-4, 1e2), std::invalid_argument, "KalmanAccelerationEstimator", "period_sec",
                        "finite and > 0", "got 0");
  EXPECT_THROWS_MESSAGE(K(1, inf, 1e-4, 1e2), std::invalid_argument, "period_sec", "got inf");
  EXPECT_THROWS_MESSAGE(K(1, kDt, 0.0, 1e2), std::invalid_argument, "KalmanAccelerationEstimator", "measurement_std",
                        "finite and > 0", "got 0");
  EXPECT_THROWS_MESSAGE(K(1, kDt, -1e-4, 1e2), std::invalid_argument, "measurement_std", "got -0.0001");
  EXPECT_THROWS_MESSAGE(K(1, kDt, kNaN, 1e2), std::invalid_argument, "measurement_std", "got nan");
  EXPECT_THROWS_MESSAGE(K(1, kDt, 1e-4, 0.0), std::invalid_argument, "KalmanAccelerationEstimator", "jerk_psd",
                        "finite and > 0", "got 0");
  EXPECT_THROWS_MESSAGE(K(1, kDt, 1e-4, inf), std::invalid_argument, "jerk_psd", "got inf");
  // Finite parameters whose ratio S dt^5 / sigma^2 overflows.
  EXPECT_THROWS_MESSAGE(K(1, 1.0, 1e-200, 1e200), std::invalid_argument, "KalmanAccelerationEstimator", "jerk_psd",
                        "measurement_std", "no finite steady-state");
}

TEST(KalmanAccelerationEstimatorTest, TicksAllocateNothing) {
  constexpr int kTicks = 300;
  const ConstantAcceleration motion;
  Eigen::MatrixXd samples = motion.Samples(kTicks + 1, kDt);
  for (int k = 5; k < kTicks; k += 17) samples(1, k) = kNaN;  // the skipping path too
  DiagramBuilder builder;
  auto& source = builder.Add<testing::ScriptedPositions>("source", samples);
  auto& estimator = builder.Add<KalmanAccelerationEstimator>("estimator", 2, kDt, 1e-5, 1e2);
  builder.Connect(source.output("q"), estimator.input("q"));
  const Diagram diagram = builder.Build();
  Simulator simulator(diagram);
  simulator.Initialize();
  std::int64_t allocations = 0;
  {
    idlearn::testing::ScopedAllocationCounter counter;
    for (int k = 0; k < kTicks; ++k) simulator.Step();
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(estimator.RejectedSamples(simulator.context()), 18);
}

/// Variance of the outputs per unit variance of white measurement noise alone (the noise gain squared),
/// from the filter's linear dynamics: x[k] = A x[k-1] + K q[k] with A = (I - K H) F; qdot = x_1;
/// qdd_actual = c^T x[k-1] + L q[k] with c = e_2 - L F^T H^T, L = (J K)_2. Sigma = A Sigma A^T + K K^T,
/// solved as a 9 x 9 linear system. Returns (velocity gain^2, acceleration gain^2).
std::pair<double, double> LyapunovNoiseGains(const KalmanAccelerationEstimator& estimator) {
  const Eigen::Matrix3d f = estimator.transition();
  const Eigen::Vector3d k = estimator.steady_state_gain();
  // In the coordinates z = D^-1 x, D = diag(1, 1/dt, 1/dt^2), where every entry is of order one.
  const double dt = estimator.period_sec();
  const Eigen::Vector3d d(1.0, 1.0 / dt, 1.0 / (dt * dt));
  const Eigen::Matrix3d a = d.cwiseInverse().asDiagonal() * (f - k * f.row(0)) * d.asDiagonal();
  const Eigen::Vector3d kz = k.cwiseQuotient(d);
  Eigen::Matrix<double, 9, 9> system = Eigen::Matrix<double, 9, 9>::Identity();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      for (int p = 0; p < 3; ++p) {
        for (int q = 0; q < 3; ++q) system(i + 3 * j, p + 3 * q) -= a(i, p) * a(j, q);
      }
    }
  }
  const Eigen::Matrix3d kk = kz * kz.transpose();
  const Eigen::Matrix<double, 9, 1> rhs = Eigen::Map<const Eigen::Matrix<double, 9, 1>>(kk.data());
  const Eigen::Matrix<double, 9, 1> solution = system.fullPivLu().solve(rhs);
  const Eigen::Matrix3d sigma = d.asDiagonal() * Eigen::Map<const Eigen::Matrix3d>(solution.data()) * d.asDiagonal();
  const double l = estimator.lag_one_gain()[2];
  const Eigen::Vector3d c = Eigen::Vector3d(0.0, 0.0, 1.0) - l * f.row(0).transpose();
  return {sigma(1, 1), c.dot(sigma * c) + l * l};
}

/// The Kalman rows of docs/estimators.md: steady-state error stds and the measurement-noise gains (checked
/// against the energy of the block's impulse response through a Simulator), printed. Run:
/// build-est/bin/idlearn_tests --gtest_filter='KalmanAccelerationEstimatorTest.NoiseGainTable'
TEST(KalmanAccelerationEstimatorTest, NoiseGainTable) {
  std::printf(
      "| dt [s] | sigma | S | ticks tau | sqrt P11 | sqrt P22 | sqrt Ps22 | qdot gain [1/s] | "
      "qdd_actual gain [1/s^2] |\n");
  for (const double dt : {0.01, 0.001}) {
    for (const auto& [sigma, jerk_psd] :
         {std::pair{1e-5, 1e2}, std::pair{1e-5, 1e4}, std::pair{1e-4, 1e2}, std::pair{1e-3, 1e2}}) {
      const KalmanAccelerationEstimator estimator(1, dt, sigma, jerk_psd);
      const auto [gain2_v, gain2_a] = LyapunovNoiseGains(estimator);
      constexpr int kTicks = 20000;
      Eigen::MatrixXd impulse = Eigen::MatrixXd::Zero(1, kTicks);
      impulse(0, 0) = 1.0;
      const Outputs run = RunEstimator(impulse, dt, sigma, jerk_psd);
      double energy_v = 0.0, energy_a = 0.0;
      for (int k = 0; k < kTicks; ++k) {
        energy_v += run.qdot[k][0] * run.qdot[k][0];
        energy_a += run.qdd[k][0] * run.qdd[k][0];
      }
      EXPECT_NEAR(energy_v / gain2_v, 1.0, 1e-6) << dt << " " << sigma << " " << jerk_psd;
      EXPECT_NEAR(energy_a / gain2_a, 1.0, 1e-6) << dt << " " << sigma << " " << jerk_psd;
      const double time_constant = -1.0 / std::log(ClosedLoopRadius(estimator));
      std::printf("| %g | %g | %g | %.3g | %.3g | %.3g | %.3g | %.4g | %.4g |\n", dt, sigma, jerk_psd, time_constant,
                  std::sqrt(estimator.steady_state_covariance()(1, 1)),
                  std::sqrt(estimator.steady_state_covariance()(2, 2)), std::sqrt(estimator.lag_one_covariance()(2, 2)),
                  std::sqrt(gain2_v), std::sqrt(gain2_a));
    }
  }
}

}  // namespace
}  // namespace idlearn
