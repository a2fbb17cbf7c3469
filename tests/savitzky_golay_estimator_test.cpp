#include "blocks/savitzky_golay_estimator.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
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

constexpr double kDt = 0.01;

/// Per joint j: q_j(t) = sum_i c(j, i) t^i, i = 0..3.
struct Cubic {
  Eigen::MatrixXd c;  // joints x 4
  double Value(int j, double t) const { return c(j, 0) + t * (c(j, 1) + t * (c(j, 2) + t * c(j, 3))); }
  double Velocity(int j, double t) const { return c(j, 1) + t * (2.0 * c(j, 2) + 3.0 * t * c(j, 3)); }
  double Acceleration(int j, double t) const { return 2.0 * c(j, 2) + 6.0 * t * c(j, 3); }
  /// The samples at t_k = k dt, k = 0..ticks-1.
  Eigen::MatrixXd Samples(int ticks, double dt) const {
    Eigen::MatrixXd q(c.rows(), ticks);
    for (int k = 0; k < ticks; ++k) {
      for (int j = 0; j < c.rows(); ++j) q(j, k) = Value(j, k * dt);
    }
    return q;
  }
};

using Outputs = testing::EstimatorOutputs;

/// Feeds `samples` (joints x ticks) through a SavitzkyGolayEstimator(m, p) and records its outputs at
/// every tick; `initial` (q0, qdot0, qdd0 per joint as columns) sets the initial motion if not empty.
Outputs RunEstimator(const Eigen::MatrixXd& samples, double dt, int m, int p, const Eigen::MatrixXd& initial = {}) {
  return testing::RunMotionEstimator<SavitzkyGolayEstimator>(samples, initial, {}, dt, m, p);
}

Cubic ThreeJointCubic() {
  Cubic p;
  p.c.resize(3, 4);
  p.c << 0.3, -1.2, 2.5, 1.5,  //
      -0.7, 0.4, -0.8, -2.0,   //
      1.0, 0.0, 0.0, 0.5;
  return p;
}

/// |actual - expected| <= tolerance * scale, scale the largest magnitude the derivative takes in the run
/// (relative to the signal, so a zero crossing of the derivative does not demand absolute exactness).
double Scale(const Cubic& p, int ticks, double dt, int derivative) {
  double scale = 0.0;
  for (int k = 0; k < ticks; ++k) {
    for (int j = 0; j < p.c.rows(); ++j) {
      const double t = k * dt;
      scale = std::max(scale, std::abs(derivative == 1 ? p.Velocity(j, t) : p.Acceleration(j, t)));
    }
  }
  return scale;
}

TEST(SavitzkyGolayEstimatorTest, ExactOnCubicsWithOrderThreeAtTheDocumentedTimes) {
  const Cubic p = ThreeJointCubic();
  for (const auto& [m, dt] : {std::pair{4, kDt}, std::pair{9, kDt}, std::pair{31, 0.001}, std::pair{200, 0.001}}) {
    const int ticks = m + 60;
    const Outputs run = RunEstimator(p.Samples(ticks, dt), dt, m, 3);
    const double velocity_scale = Scale(p, ticks, dt, 1), acceleration_scale = Scale(p, ticks, dt, 2);
    for (int k = m - 1; k < ticks; ++k) {  // from the first full window on
      const double t = k * dt;
      for (int j = 0; j < 3; ++j) {
        EXPECT_NEAR(run.qdot[k][j], p.Velocity(j, t - 0.5 * dt), 1e-9 * velocity_scale) << "m " << m << " tick " << k;
        EXPECT_NEAR(run.qdd[k][j], p.Acceleration(j, t - dt), 1e-9 * acceleration_scale) << "m " << m << " tick " << k;
      }
    }
  }
}

TEST(SavitzkyGolayEstimatorTest, OrderTwoIsExactOnQuadraticsButNotOnCubics) {
  Cubic quadratic = ThreeJointCubic();
  quadratic.c.col(3).setZero();
  const int m = 25, ticks = 80;
  // The initial motion is the quadratic's own, so every tick from 0 on sees a consistent history.
  Eigen::MatrixXd initial(3, 3);
  for (int j = 0; j < 3; ++j)
    initial.row(j) << quadratic.Value(j, 0), quadratic.Velocity(j, 0), quadratic.Acceleration(j, 0);
  const Outputs run = RunEstimator(quadratic.Samples(ticks, kDt), kDt, m, 2, initial);
  const double velocity_scale = Scale(quadratic, ticks, kDt, 1), acceleration_scale = Scale(quadratic, ticks, kDt, 2);
  for (int k = 0; k < ticks; ++k) {
    const double t = k * kDt;
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(run.qdot[k][j], quadratic.Velocity(j, t - 0.5 * kDt), 1e-9 * velocity_scale) << "tick " << k;
      EXPECT_NEAR(run.qdd[k][j], quadratic.Acceleration(j, t - kDt), 1e-9 * acceleration_scale) << "tick " << k;
    }
  }
  // A quadratic fit of a cubic is biased: the check above can fail.
  const Cubic cubic = ThreeJointCubic();
  const Outputs biased = RunEstimator(cubic.Samples(ticks, kDt), kDt, m, 2);
  EXPECT_GT(std::abs(biased.qdd[ticks - 1][0] - cubic.Acceleration(0, (ticks - 2) * kDt)), 1e-3);
}

TEST(SavitzkyGolayEstimatorTest, WindowThreeOrderTwoIsTheFiniteDifferenceEstimator) {
  // A quadratic through three samples has the second difference as its second derivative, and the slope
  // of the chord of a quadratic is its derivative at the chord's midpoint: at the documented evaluation
  // times (t_k - dt, t_k - dt/2) the fit gives exactly the backward differences. The weights come out of
  // a QR factorisation, so the outputs agree to rounding (a few ulps of the terms), not bit for bit.
  const SavitzkyGolayEstimator three(1, kDt, 3, 2);
  EXPECT_NEAR(three.velocity_weights()[0] * kDt, 0.0, 1e-14);
  EXPECT_NEAR(three.velocity_weights()[1] * kDt, -1.0, 1e-14);
  EXPECT_NEAR(three.velocity_weights()[2] * kDt, 1.0, 1e-14);
  EXPECT_NEAR(three.acceleration_weights()[0] * kDt * kDt, 1.0, 1e-14);
  EXPECT_NEAR(three.acceleration_weights()[1] * kDt * kDt, -2.0, 1e-14);
  EXPECT_NEAR(three.acceleration_weights()[2] * kDt * kDt, 1.0, 1e-14);

  constexpr int kTicks = 500;
  std::mt19937 generator(7);
  std::normal_distribution<double> noise(0.0, 1e-3);
  Eigen::MatrixXd samples(2, kTicks);
  for (int k = 0; k < kTicks; ++k) samples.col(k) << std::sin(3.0 * k * kDt) + noise(generator), 0.5 - k * kDt;
  DiagramBuilder builder;
  auto& source = builder.Add<testing::ScriptedPositions>("source", samples);
  auto& sg = builder.Add<SavitzkyGolayEstimator>("sg", 2, kDt, 3, 2);
  auto& fd = builder.Add<FiniteDifferenceEstimator>("fd", 2, kDt);
  builder.Connect(source.output("q"), sg.input("q"));
  builder.Connect(source.output("q"), fd.input("q"));
  const Diagram diagram = builder.Build();
  Simulator simulator(diagram);
  const Eigen::Vector2d q0(0.1, 0.5), v0(3.0, -1.0), a0(-2.0, 0.0);
  sg.SetInitialMotion(simulator.context(), q0, v0, a0);
  fd.SetInitialMotion(simulator.context(), q0, v0, a0);
  simulator.Initialize();
  const double eps = std::numeric_limits<double>::epsilon();
  for (int k = 0; k < kTicks; ++k) {
    const Context& c = simulator.context();
    for (int j = 0; j < 2; ++j) {
      auto q = [&](int age) {
        if (k - age >= 0) return samples(j, k - age);
        const double t = -age * kDt;
        return q0[j] + v0[j] * t + 0.5 * a0[j] * t * t;
      };
      const double terms_v = (std::abs(q(0)) + std::abs(q(1))) / kDt;
      const double terms_a = (std::abs(q(0)) + 2.0 * std::abs(q(1)) + std::abs(q(2))) / (kDt * kDt);
      ASSERT_NEAR(c.output(sg.output("qdot"))[j], c.output(fd.output("qdot"))[j], 16.0 * eps * terms_v) << k;
      ASSERT_NEAR(c.output(sg.output("qdd_actual"))[j], c.output(fd.output("qdd_actual"))[j], 16.0 * eps * terms_a)
          << k;
    }
    if (k + 1 < kTicks) simulator.Step();
  }
}

/// Solves A x = b in long double by Gaussian elimination with partial pivoting.
std::vector<long double> SolveLongDouble(std::vector<std::vector<long double>> a, std::vector<long double> b) {
  const int n = static_cast<int>(b.size());
  for (int col = 0; col < n; ++col) {
    int pivot = col;
    for (int r = col + 1; r < n; ++r) {
      if (std::fabs(a[r][col]) > std::fabs(a[pivot][col])) pivot = r;
    }
    std::swap(a[col], a[pivot]);
    std::swap(b[col], b[pivot]);
    for (int r = col + 1; r < n; ++r) {
      const long double f = a[r][col] / a[col][col];
      for (int c = col; c < n; ++c) a[r][c] -= f * a[col][c];
      b[r] -= f * b[col];
    }
  }
  std::vector<long double> x(n);
  for (int r = n - 1; r >= 0; --r) {
    long double sum = b[r];
    for (int c = r + 1; c < n; ++c) sum -= a[r][c] * x[c];
    x[r] = sum / a[r][r];
  }
  return x;
}

/// The second method: the weights of the `derivative`-th derivative at t_k - lag dt from the normal
/// equations of the monomial Vandermonde matrix in u = ticks relative to the window's centre, divided by
/// the half width (np.polyfit's basis, scaled), all in long double. w = V (V^T V)^-1 e, e_i = d^d u^i at u0.
std::vector<long double> VandermondeWeights(int m, int p, int derivative, double lag_ticks, double dt) {
  const long double half = 0.5L * (m - 1);
  std::vector<long double> u(m);
  for (int i = 0; i < m; ++i) u[i] = (i - half) / half;
  std::vector<std::vector<long double>> normal(p + 1, std::vector<long double>(p + 1, 0.0L));
  for (int r = 0; r <= p; ++r) {
    for (int c = 0; c <= p; ++c) {
      for (int i = 0; i < m; ++i) normal[r][c] += std::pow(u[i], r) * std::pow(u[i], c);
    }
  }
  const long double u0 = (m - 1 - static_cast<long double>(lag_ticks) - half) / half;
  std::vector<long double> e(p + 1, 0.0L);
  for (int r = derivative; r <= p; ++r) {
    long double falling = 1.0L;
    for (int q = 0; q < derivative; ++q) falling *= (r - q);
    e[r] = falling * std::pow(u0, r - derivative);
  }
  const std::vector<long double> y = SolveLongDouble(normal, e);
  std::vector<long double> w(m, 0.0L);
  const long double scale = std::pow(half * static_cast<long double>(dt), derivative);
  for (int i = 0; i < m; ++i) {
    for (int r = 0; r <= p; ++r) w[i] += std::pow(u[i], r) * y[r];
    w[i] /= scale;
  }
  return w;
}

TEST(SavitzkyGolayEstimatorTest, WeightsMatchALongDoubleVandermondeSolve) {
  for (const auto& [m, p] : {std::pair{3, 2}, std::pair{5, 2}, std::pair{9, 3}, std::pair{21, 4}, std::pair{50, 3},
                             std::pair{200, 2}, std::pair{200, 5}, std::pair{7, 6}}) {
    for (const int derivative : {1, 2}) {
      for (const double lag : {0.0, 0.5, 1.0, 0.5 * (m - 1)}) {
        const Eigen::VectorXd w = SavitzkyGolayEstimator::FitWeights(m, p, derivative, lag, kDt);
        const std::vector<long double> reference = VandermondeWeights(m, p, derivative, lag, kDt);
        ASSERT_EQ(w.size(), m);
        long double norm = 0.0L;
        for (const long double r : reference) norm += r * r;
        norm = std::sqrt(norm);
        for (int i = 0; i < m; ++i) {
          EXPECT_NEAR(w[i], static_cast<double>(reference[i]), 1e-10 * static_cast<double>(norm))
              << "m " << m << " p " << p << " derivative " << derivative << " lag " << lag << " i " << i;
        }
      }
    }
  }
}

/// ||w2||^2 dt^4 of a quadratic (or, at the window's centre, cubic) fit: 720 / (m (m^2 - 1) (m^2 - 4)).
double ClosedFormAccelerationGain(int m, double dt) {
  const double mm = m;
  return std::sqrt(720.0 / (mm * (mm * mm - 1.0) * (mm * mm - 4.0))) / (dt * dt);
}

TEST(SavitzkyGolayEstimatorTest, NoiseGainsMatchTheClosedForms) {
  // In coordinates u centred on the window, a quadratic fit a0 + a1 u + a2 u^2 has uncorrelated a1 and
  // (a0, a2) (the grid is symmetric): Var a1 = sigma^2 / S2, Var a2 = sigma^2 / (S4 - S2^2 / m) with
  // S2 = m (m^2 - 1) / 12 and S4 - S2^2 / m = m (m^2 - 1) (m^2 - 4) / 180. So ||w2|| is the same at every
  // evaluation point, and ||w1||^2 = (1 / S2 + 4 u0^2 / (S4 - S2^2 / m)) / dt^2 at u0 = (m - 2) / 2
  // (half a tick before the newest sample).
  for (const double dt : {0.01, 0.001}) {
    for (const int m : {3, 4, 5, 11, 50, 200}) {
      const SavitzkyGolayEstimator estimator(1, dt, m, 2);
      const double mm = m;
      const double s2 = mm * (mm * mm - 1.0) / 12.0;
      const double s4c = mm * (mm * mm - 1.0) * (mm * mm - 4.0) / 180.0;
      const double u0 = 0.5 * (mm - 2.0);
      EXPECT_NEAR(estimator.AccelerationNoiseGain() / ClosedFormAccelerationGain(m, dt), 1.0, 1e-11) << m;
      EXPECT_NEAR(estimator.VelocityNoiseGain() / (std::sqrt(1.0 / s2 + 4.0 * u0 * u0 / s4c) / dt), 1.0, 1e-11) << m;
      if (m % 2 == 1 && m >= 5) {
        // Centred, a cubic fit's second derivative is the quadratic's (the cubic term is odd).
        const double centred = SavitzkyGolayEstimator::FitWeights(m, 3, 2, 0.5 * (m - 1), dt).norm();
        EXPECT_NEAR(centred / ClosedFormAccelerationGain(m, dt), 1.0, 1e-11) << m;
      }
    }
    // m = 3: the backward differences' sqrt(2) / dt and sqrt(6) / dt^2.
    const SavitzkyGolayEstimator three(1, dt, 3, 2);
    EXPECT_NEAR(three.VelocityNoiseGain(), std::sqrt(2.0) / dt, 1e-12 / dt);
    EXPECT_NEAR(three.AccelerationNoiseGain(), std::sqrt(6.0) / (dt * dt), 1e-12 / (dt * dt));
  }
}

TEST(SavitzkyGolayEstimatorTest, WhiteNoiseGivesTheStdOfTheNoiseGain) {
  constexpr int kSamples = 200000;
  constexpr double kSigma = 1e-3;
  const int m = 15, p = 3;
  std::mt19937 generator(2016);
  std::normal_distribution<double> noise(0.0, kSigma);
  Eigen::MatrixXd samples(1, kSamples);
  for (int k = 0; k < kSamples; ++k) samples(0, k) = noise(generator);
  const Outputs run = RunEstimator(samples, kDt, m, p);
  double sum_v = 0.0, sum_a = 0.0, sum_v2 = 0.0, sum_a2 = 0.0;
  int count = 0;
  for (int k = m - 1; k < kSamples; ++k) {
    sum_v += run.qdot[k][0];
    sum_v2 += run.qdot[k][0] * run.qdot[k][0];
    sum_a += run.qdd[k][0];
    sum_a2 += run.qdd[k][0] * run.qdd[k][0];
    ++count;
  }
  const double std_v = std::sqrt(sum_v2 / count - (sum_v / count) * (sum_v / count));
  const double std_a = std::sqrt(sum_a2 / count - (sum_a / count) * (sum_a / count));
  const SavitzkyGolayEstimator estimator(1, kDt, m, p);
  std::printf("m %d p %d dt %g sigma %g: std qdot %.6g (sigma ||w1|| %.6g), std qdd_actual %.6g (sigma ||w2|| %.6g)\n",
              m, p, kDt, kSigma, std_v, kSigma * estimator.VelocityNoiseGain(), std_a,
              kSigma * estimator.AccelerationNoiseGain());
  EXPECT_NEAR(std_v / (kSigma * estimator.VelocityNoiseGain()), 1.0, 0.02);
  EXPECT_NEAR(std_a / (kSigma * estimator.AccelerationNoiseGain()), 1.0, 0.02);
  // And far below the backward differences' sqrt(6) sigma / dt^2.
  EXPECT_LT(std_a, 0.5 * std::sqrt(6.0) * kSigma / (kDt * kDt));
}

TEST(SavitzkyGolayEstimatorTest, SetInitialMotionFillsTheHistoryAlongConstantAcceleration) {
  const int m = 6;
  DiagramBuilder builder;
  auto& source = builder.Add<testing::ScriptedPositions>("source", Eigen::MatrixXd::Zero(2, 1));
  auto& estimator = builder.Add<SavitzkyGolayEstimator>("estimator", 2, kDt, m, 2);
  builder.Connect(source.output("q"), estimator.input("q"));
  const Diagram diagram = builder.Build();
  auto context = diagram.CreateContext();
  const Eigen::Vector2d q0(2.0, -1.0), v0(-3.0, 0.5), a0(5.0, 1.0);
  estimator.SetInitialMotion(*context, q0, v0, a0);
  const auto history = context->discrete_state(estimator, DiscreteStateIndex{0});
  ASSERT_EQ(history.size(), 2 * (m - 1));
  for (int j = 0; j < 2; ++j) {
    for (int slot = 0; slot < m - 1; ++slot) {
      const double t = -(m - 1 - slot) * kDt;
      EXPECT_NEAR(history[j * (m - 1) + slot], q0[j] + v0[j] * t + 0.5 * a0[j] * t * t, 1e-14);
    }
  }
  EXPECT_THROWS_MESSAGE(
      estimator.SetInitialMotion(*context, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()),
      std::invalid_argument, "SavitzkyGolayEstimator", "2 entries");
  const Eigen::Vector2d bad(std::nan(""), 0.0);
  EXPECT_THROWS_MESSAGE(estimator.SetInitialMotion(*context, bad, v0, a0), std::invalid_argument, "finite");
}

TEST(SavitzkyGolayEstimatorTest, PortsAreThoseOfTheFiniteDifferenceEstimator) {
  const SavitzkyGolayEstimator sg(2, kDt, 11, 3);
  const FiniteDifferenceEstimator fd(2, kDt);
  ASSERT_EQ(sg.num_inputs(), fd.num_inputs());
  ASSERT_EQ(sg.num_outputs(), fd.num_outputs());
  EXPECT_EQ(sg.input_name(0), fd.input_name(0));
  EXPECT_EQ(sg.input_size(0), fd.input_size(0));
  for (int i = 0; i < sg.num_outputs(); ++i) {
    EXPECT_EQ(sg.output_name(i), fd.output_name(i));
    EXPECT_EQ(sg.output_size(i), fd.output_size(i));
    EXPECT_EQ(sg.output_dependencies(i), std::vector<int>{0});
  }
  EXPECT_EQ(sg.update_period_sec(), kDt);
  EXPECT_EQ(sg.window_size(), 11);
  EXPECT_EQ(sg.polynomial_order(), 3);
}

TEST(SavitzkyGolayEstimatorTest, RejectsInvalidParametersNamingThem) {
  using S = SavitzkyGolayEstimator;
  EXPECT_THROWS_MESSAGE(S(0, kDt, 5, 2), std::invalid_argument, "SavitzkyGolayEstimator", "num_joints", ">= 1",
                        "got 0");
  EXPECT_THROWS_MESSAGE(S(1, 0.0, 5, 2), std::invalid_argument, "SavitzkyGolayEstimator", "period_sec", "> 0", "got 0");
  EXPECT_THROWS_MESSAGE(S(1, -kDt, 5, 2), std::invalid_argument, "period_sec", "got -0.01");
  EXPECT_THROWS_MESSAGE(S(1, std::nan(""), 5, 2), std::invalid_argument, "period_sec", "finite", "got nan");
  EXPECT_THROWS_MESSAGE(S(1, std::numeric_limits<double>::infinity(), 5, 2), std::invalid_argument, "period_sec",
                        "got inf");
  EXPECT_THROWS_MESSAGE(S(1, kDt, 2, 1), std::invalid_argument, "SavitzkyGolayEstimator", "window_size", "[3, 200]",
                        "got 2");
  EXPECT_THROWS_MESSAGE(S(1, kDt, 201, 2), std::invalid_argument, "window_size", "[3, 200]", "got 201");
  EXPECT_THROWS_MESSAGE(S(1, kDt, 5, 1), std::invalid_argument, "SavitzkyGolayEstimator", "polynomial_order",
                        "[2, window_size - 1 = 4]", "got 1");
  EXPECT_THROWS_MESSAGE(S(1, kDt, 5, 5), std::invalid_argument, "polynomial_order", "[2, window_size - 1 = 4]",
                        "got 5");
  EXPECT_THROWS_MESSAGE(S::FitWeights(5, 2, 3, 0.0, kDt), std::invalid_argument, "derivative", "got 3");
  EXPECT_THROWS_MESSAGE(S::FitWeights(5, 2, 1, std::nan(""), kDt), std::invalid_argument, "lag_ticks", "got nan");
  EXPECT_NO_THROW(S(1, kDt, 3, 2));
  EXPECT_NO_THROW(S(1, kDt, 200, 199));
}

TEST(SavitzkyGolayEstimatorTest, TicksAllocateNothing) {
  constexpr int kTicks = 400;
  const Cubic p = ThreeJointCubic();
  DiagramBuilder builder;
  auto& source = builder.Add<testing::ScriptedPositions>("source", p.Samples(kTicks + 1, kDt));
  auto& estimator = builder.Add<SavitzkyGolayEstimator>("estimator", 3, kDt, 50, 3);
  builder.Connect(source.output("q"), estimator.input("q"));
  const Diagram diagram = builder.Build();
  Simulator simulator(diagram);
  simulator.Initialize();
  std::int64_t allocations = 0;
  {
    idlearn::testing::ScopedAllocationCounter counter;
    for (int k = 0; k < kTicks; ++k) simulator.Step();  // through the ring buffer's wrap many times
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  const double t = kTicks * kDt;
  EXPECT_NEAR(simulator.context().output(estimator.output("qdd_actual"))[0], p.Acceleration(0, t - kDt), 1e-8);
}

/// The table of docs/estimators.md: for each (dt, m, p) the noise gains ||w1||, ||w2||, checked against
/// the energy of the block's impulse response (a unit sample at tick m - 1 of a zero signal, through a
/// Simulator), printed. Run: build-est/bin/idlearn_tests --gtest_filter='SavitzkyGolayEstimatorTest.NoiseGainTable'
TEST(SavitzkyGolayEstimatorTest, NoiseGainTable) {
  std::printf("| dt [s] | m | p | ||w1|| [1/s] | ||w2|| [1/s^2] | vs FD sqrt(2)/dt | vs FD sqrt(6)/dt^2 |\n");
  for (const double dt : {0.01, 0.001}) {
    for (const auto& [m, p] : {std::pair{3, 2}, std::pair{5, 2}, std::pair{11, 2}, std::pair{11, 3}, std::pair{21, 2},
                               std::pair{21, 3}, std::pair{51, 3}, std::pair{101, 3}}) {
      const int ticks = 2 * m;
      Eigen::MatrixXd impulse = Eigen::MatrixXd::Zero(1, ticks);
      impulse(0, m - 1) = 1.0;
      const Outputs run = RunEstimator(impulse, dt, m, p);
      double energy_v = 0.0, energy_a = 0.0;
      for (int k = 0; k < ticks; ++k) {
        energy_v += run.qdot[k][0] * run.qdot[k][0];
        energy_a += run.qdd[k][0] * run.qdd[k][0];
      }
      const SavitzkyGolayEstimator estimator(1, dt, m, p);
      const double gain_v = estimator.VelocityNoiseGain(), gain_a = estimator.AccelerationNoiseGain();
      EXPECT_NEAR(std::sqrt(energy_v) / gain_v, 1.0, 1e-12);
      EXPECT_NEAR(std::sqrt(energy_a) / gain_a, 1.0, 1e-12);
      std::printf("| %g | %d | %d | %.4g | %.4g | %.3g | %.3g |\n", dt, m, p, gain_v, gain_a,
                  gain_v / (std::sqrt(2.0) / dt), gain_a / (std::sqrt(6.0) / (dt * dt)));
    }
  }
}

}  // namespace
}  // namespace idlearn
