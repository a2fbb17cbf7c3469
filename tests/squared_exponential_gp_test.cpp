#include "solvers/squared_exponential_gp.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include "solvers/kernel_exp.h"
#include "tests/allocation_counter.h"
#include "tests/long_double_gp_reference.h"

namespace idlearn {
namespace {

constexpr double kPi = 3.14159265358979323846;

// ---- Independent dense references (built from the raw inputs, no Cholesky) ----

double ReferenceKernel(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const GpHyperparameters& theta) {
  double squared = 0.0;
  for (Eigen::Index k = 0; k < a.size(); ++k) squared += (a(k) - b(k)) * (a(k) - b(k));
  return theta.signal_std * theta.signal_std * std::exp(-squared / (2.0 * theta.length_scale * theta.length_scale));
}

Eigen::MatrixXd ReferenceCovariance(const Eigen::MatrixXd& inputs, const GpHyperparameters& theta) {
  const Eigen::Index n = inputs.cols();
  Eigen::MatrixXd k(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) k(i, j) = ReferenceKernel(inputs.col(i), inputs.col(j), theta);
    k(i, i) += theta.noise_std * theta.noise_std;
  }
  return k;
}

Eigen::MatrixXd ReferenceSquaredDistances(const Eigen::MatrixXd& inputs) {
  const Eigen::Index n = inputs.cols();
  Eigen::MatrixXd d(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      double sum = 0.0;
      for (Eigen::Index k = 0; k < inputs.rows(); ++k) sum += std::pow(inputs(k, i) - inputs(k, j), 2);
      d(i, j) = sum;
    }
  }
  return d;
}

/// log N(y; 0, K) with K^-1 and log|K| from a full-pivoting LU.
double ReferenceLogLikelihood(const Eigen::MatrixXd& inputs, const Eigen::VectorXd& y, const GpHyperparameters& theta) {
  const Eigen::MatrixXd k = ReferenceCovariance(inputs, theta);
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(k);
  const double log_determinant = lu.matrixLU().diagonal().array().abs().log().sum();
  const Eigen::MatrixXd inverse = lu.inverse();
  return -0.5 * y.dot(inverse * y) - 0.5 * log_determinant - 0.5 * static_cast<double>(y.size()) * std::log(2.0 * kPi);
}

GpHyperparameters FromLog(const Eigen::Vector3d& log_theta) {
  return {std::exp(log_theta(0)), std::exp(log_theta(1)), std::exp(log_theta(2))};
}

Eigen::Vector3d ToLog(const GpHyperparameters& theta) {
  return {std::log(theta.noise_std), std::log(theta.signal_std), std::log(theta.length_scale)};
}

Eigen::MatrixXd RandomInputs(int dimension, int n, std::mt19937& rng, double half_width = 1.5) {
  std::uniform_real_distribution<double> uniform(-half_width, half_width);
  Eigen::MatrixXd x(dimension, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < dimension; ++i) x(i, j) = uniform(rng);
  return x;
}

Eigen::VectorXd SmoothTargets(const Eigen::MatrixXd& inputs, std::mt19937& rng, double noise) {
  std::normal_distribution<double> normal(0.0, noise);
  Eigen::VectorXd y(inputs.cols());
  for (Eigen::Index j = 0; j < inputs.cols(); ++j) {
    y(j) = std::sin(1.3 * inputs(0, j)) + 0.5 * std::cos(inputs.col(j).sum()) + normal(rng);
  }
  return y;
}

/// A window of `capacity` points that a stream fills in ring order (point t in slot t mod capacity), as the GP
/// error model keeps its points.
struct SlidingWindow {
  SlidingWindow(int dimension, int capacity) : inputs(dimension, capacity), targets(capacity), capacity(capacity) {}
  /// Puts point `t` of the stream into its slot and returns the slot.
  int Add(const Eigen::MatrixXd& stream, const Eigen::VectorXd& stream_targets, int t) {
    const int slot = t % capacity;
    inputs.col(slot) = stream.col(t);
    targets(slot) = stream_targets(t);
    count = std::min(count + 1, capacity);
    return slot;
  }
  /// The squared distances between the points held.
  Eigen::MatrixXd SquaredDistances() const {
    Eigen::MatrixXd d(count, count);
    SquaredExponentialGp::ComputeSquaredDistances(points(), d);
    return d;
  }
  Eigen::Block<const Eigen::MatrixXd, Eigen::Dynamic, Eigen::Dynamic, true> points() const {
    return inputs.leftCols(count);
  }
  Eigen::VectorBlock<const Eigen::VectorXd> values() const { return targets.head(count); }

  Eigen::MatrixXd inputs;
  Eigen::VectorXd targets;
  int capacity;
  int count = 0;
};

// ---- Tests ----

TEST(SquaredExponentialGpTest, SquaredDistancesMatchDirectDifferences) {
  std::mt19937 rng(1);
  const Eigen::MatrixXd x = RandomInputs(5, 17, rng);
  Eigen::MatrixXd d(17, 17);
  SquaredExponentialGp::ComputeSquaredDistances(x, d);
  EXPECT_LT((d - ReferenceSquaredDistances(x)).cwiseAbs().maxCoeff(), 1e-13);

  const Eigen::VectorXd query = RandomInputs(5, 1, rng).col(0);
  Eigen::VectorXd to_query(17);
  SquaredExponentialGp::ComputeSquaredDistancesToPoint(x, query, to_query);
  for (int i = 0; i < 17; ++i) EXPECT_NEAR(to_query(i), (x.col(i) - query).squaredNorm(), 1e-13);

  Eigen::MatrixXd wrong(16, 17);
  EXPECT_THROW(SquaredExponentialGp::ComputeSquaredDistances(x, wrong), std::invalid_argument);
  Eigen::VectorXd wrong_query(4);
  EXPECT_THROW(SquaredExponentialGp::ComputeSquaredDistancesToPoint(x, wrong_query, to_query), std::invalid_argument);
}

TEST(SquaredExponentialGpTest, KernelExpIsExpToRoundingAndFlushesBelowMinus700) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> wide(-720.0, 0.0), narrow(-4.0, 0.0);
  std::vector<double> x(20001), y(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = (i % 2) ? wide(rng) : narrow(rng);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> special{-0.0,   0.0, -1e-300, -700.0, -700.0000001,
                                    -745.0, 0.5, 3.0,     nan,    -std::numeric_limits<double>::infinity()};
  x.insert(x.begin(), special.begin(), special.end());
  y.resize(x.size());
  KernelExp(x.data(), y.data(), static_cast<int>(x.size()));
  double largest_relative_error = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double scalar = KernelExp(x[i]);
    if (std::isnan(x[i])) {
      EXPECT_TRUE(std::isnan(y[i]) && std::isnan(scalar));
      continue;
    }
    EXPECT_EQ(std::memcmp(&scalar, &y[i], sizeof scalar), 0) << "array and scalar forms differ at " << x[i];
    if (x[i] < kKernelExpFlushExponent) {
      EXPECT_EQ(y[i], 0.0) << x[i];
    } else {
      const double expected = std::exp(x[i]);
      largest_relative_error = std::max(largest_relative_error, std::abs(y[i] - expected) / expected);
    }
  }
  EXPECT_LE(largest_relative_error, 4.5e-16);  // 2 ulp
  EXPECT_EQ(KernelExp(0.0), 1.0);
}

TEST(SquaredExponentialGpTest, KernelExpArrayFormIsTheScalarsBitwiseOnEveryPathAndAtEdgeInputs) {
  // Each edge input at each position of arrays whose lengths exercise every group (8, 4 and 2 lanes) and tail,
  // among ordinary exponents; in place and not.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> edges{0.0,
                                  -0.0,
                                  -1e-300,
                                  -std::numeric_limits<double>::denorm_min(),
                                  1e-300,
                                  kKernelExpFlushExponent,
                                  std::nextafter(kKernelExpFlushExponent, -inf),
                                  std::nextafter(kKernelExpFlushExponent, 0.0),
                                  -745.2,
                                  -1e308,
                                  0.5,
                                  700.0,
                                  nan,
                                  -nan,
                                  inf,
                                  -inf};
  std::mt19937 rng(24);
  std::uniform_real_distribution<double> exponents(-40.0, 0.0);
  for (const int n : {1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 12, 13, 15, 16, 17, 50, 127, 128, 129}) {
    std::vector<double> base(n);
    for (double& value : base) value = exponents(rng);
    for (const double edge : edges) {
      for (int at = 0; at < n; ++at) {
        std::vector<double> x = base;
        x[at] = edge;
        std::vector<double> expected(n);
        for (int i = 0; i < n; ++i) expected[i] = KernelExp(x[i]);
        for (const KernelIsa isa : {KernelIsa::kAuto, KernelIsa::kBaseline, KernelIsa::kAvx2, KernelIsa::kAvx512}) {
          std::vector<double> out(n), in_place = x;
          KernelExp(x.data(), out.data(), n, isa);
          KernelExp(in_place.data(), in_place.data(), n, isa);
          EXPECT_EQ(std::memcmp(out.data(), expected.data(), sizeof(double) * n), 0) << "n " << n << " edge " << edge;
          EXPECT_EQ(std::memcmp(in_place.data(), expected.data(), sizeof(double) * n), 0)
              << "n " << n << " edge " << edge;
        }
      }
    }
  }
  EXPECT_EQ(KernelExp(std::nextafter(kKernelExpFlushExponent, -inf)), 0.0);
  EXPECT_GT(KernelExp(kKernelExpFlushExponent), 0.0);
}

TEST(SquaredExponentialGpTest, DistancesToOneWindowPointEqualItsColumnBitwise) {
  // What lets the GP block update one row and column of the distance matrix when the window slides.
  std::mt19937 rng(22);
  const Eigen::MatrixXd x = RandomInputs(21, 30, rng);
  Eigen::MatrixXd d(30, 30);
  SquaredExponentialGp::ComputeSquaredDistances(x, d);
  Eigen::VectorXd column(30);
  for (int s : {0, 7, 29}) {
    SquaredExponentialGp::ComputeSquaredDistancesToPoint(x, x.col(s), column);
    for (int i = 0; i < 30; ++i) EXPECT_EQ(column(i), d(i, s)) << "row " << i << " column " << s;
  }
}

double RelativeError(const Eigen::Ref<const Eigen::MatrixXd>& a, const Eigen::Ref<const Eigen::MatrixXd>& b) {
  return (a - b).norm() / b.norm();
}

TEST(SquaredExponentialGpTest, IncrementalFitsOfASlidingWindowMatchFreshFits) {
  // One GP refits a ring-buffer window as it fills and slides (one point replaced per fit), at
  // hyperparameters that change now and then, with a checkpoint held for some fits, and one refit of
  // unchanged data; each fit must equal a fit by a new object (no reuse) to rounding.
  constexpr int kCapacity = 25, kDimension = 9;
  std::mt19937 rng(23);
  const Eigen::MatrixXd stream = RandomInputs(kDimension, 120, rng, 0.8);
  const Eigen::VectorXd stream_targets = SmoothTargets(stream, rng, 0.05);
  SlidingWindow window(kDimension, kCapacity);
  SquaredExponentialGp gp(kCapacity);
  GpHyperparameters theta{0.1, 1.2, 1.5};
  for (int t = 0; t < 100; ++t) {
    window.Add(stream, stream_targets, t);
    if (window.count < 2) continue;
    if (t % 9 == 0) theta.length_scale *= 1.1;  // a full refit
    if (t % 13 == 0) gp.SaveCheckpoint();       // the fit goes to the other slot
    if (t % 13 == 3) gp.DiscardCheckpoint();
    const Eigen::MatrixXd d = window.SquaredDistances();
    const int repeats = t % 17 == 0 ? 2 : 1;  // the second fit sees unchanged data
    for (int r = 0; r < repeats; ++r) ASSERT_TRUE(gp.Fit(d, window.values(), theta)) << "t = " << t;
    SquaredExponentialGp fresh(kCapacity);
    ASSERT_TRUE(fresh.Fit(d, window.values(), theta));
    EXPECT_LT(RelativeError(gp.alpha(), fresh.alpha()), 1e-11) << "t = " << t;
    EXPECT_NEAR(gp.log_marginal_likelihood(), fresh.log_marginal_likelihood(),
                1e-12 * std::abs(fresh.log_marginal_likelihood()))
        << "t = " << t;
    const Eigen::MatrixXd l = gp.cholesky_factor().triangularView<Eigen::Lower>();
    const Eigen::MatrixXd l_fresh = fresh.cholesky_factor().triangularView<Eigen::Lower>();
    EXPECT_LT(RelativeError(l, l_fresh), 1e-12) << "t = " << t;
    EXPECT_LT(RelativeError(gp.LogLikelihoodGradient(), fresh.LogLikelihoodGradient()), 1e-10) << "t = " << t;
    Eigen::VectorXd to_query(window.count);
    SquaredExponentialGp::ComputeSquaredDistancesToPoint(window.points(), stream.col(t + 1), to_query);
    EXPECT_NEAR(gp.Predict(to_query), fresh.Predict(to_query), 1e-11) << "t = " << t;
  }
  EXPECT_EQ(gp.jitter_recoveries(), 0);
}

/// Expects `gp`'s current fit to equal a fit by a new object (no reuse) of the same data to `tolerance`.
void ExpectEqualsFreshFit(SquaredExponentialGp& gp, const Eigen::MatrixXd& d, const Eigen::VectorXd& y,
                          const GpHyperparameters& theta, double tolerance, int t) {
  SquaredExponentialGp fresh(gp.capacity());
  ASSERT_TRUE(fresh.Fit(d, y, theta));
  ASSERT_EQ(gp.size(), fresh.size()) << "t = " << t;
  EXPECT_LT(RelativeError(gp.alpha(), fresh.alpha()), tolerance) << "t = " << t;
  EXPECT_NEAR(gp.log_marginal_likelihood(), fresh.log_marginal_likelihood(),
              tolerance * std::abs(fresh.log_marginal_likelihood()))
      << "t = " << t;
  const Eigen::MatrixXd l = gp.cholesky_factor().triangularView<Eigen::Lower>();
  const Eigen::MatrixXd l_fresh = fresh.cholesky_factor().triangularView<Eigen::Lower>();
  EXPECT_LT(RelativeError(l, l_fresh), tolerance) << "t = " << t;
  EXPECT_LT(RelativeError(gp.LogLikelihoodGradient(), fresh.LogLikelihoodGradient()), 100 * tolerance) << "t = " << t;
}

TEST(SquaredExponentialGpTest, ChangedPointUpdatesMatchFreshFitsOverLongChains) {
  // A window fills (appended points) and then slides for 12 window lengths at fixed hyperparameters: every
  // fit is an O(N^2) update of the last one, except the fresh factorisation after capacity() updates.
  constexpr int kCapacity = 30, kDimension = 21, kTicks = 12 * kCapacity;
  std::mt19937 rng(29);
  const Eigen::MatrixXd stream = RandomInputs(kDimension, kTicks, rng, 0.6);
  const Eigen::VectorXd stream_targets = SmoothTargets(stream, rng, 0.05);
  SlidingWindow window(kDimension, kCapacity);
  SquaredExponentialGp gp(kCapacity);
  const GpHyperparameters theta{0.05, 1.0, 2.0};
  for (int t = 0; t < kTicks; ++t) {
    const int slot = window.Add(stream, stream_targets, t);
    const Eigen::MatrixXd d = window.SquaredDistances();
    ASSERT_TRUE(gp.FitChangedPoint(d, window.values(), theta, slot)) << "t = " << t;
    ExpectEqualsFreshFit(gp, d, window.values(), theta, 1e-10, t);
  }
  // All but the first fit (nothing to update) and one fresh factorisation per capacity() updates.
  const std::int64_t fresh_factorisations = 1 + (kTicks - 1) / (kCapacity + 1);
  EXPECT_EQ(gp.factor_updates(), kTicks - fresh_factorisations);
  EXPECT_EQ(gp.jitter_recoveries(), 0);
}

/// A random window of n points with smooth targets (noise 0.05) and its squared distances, kept current as
/// points move.
struct RandomWindow {
  RandomWindow(int dimension, int n, unsigned seed)
      : rng(seed), x(RandomInputs(dimension, n, rng)), y(SmoothTargets(x, rng, 0.05)), d(n, n) {
    SquaredExponentialGp::ComputeSquaredDistances(x, d);
  }
  /// Draws a new input for `point` and recomputes d.
  void MovePoint(int point) {
    x.col(point) = RandomInputs(static_cast<int>(x.rows()), 1, rng);
    SquaredExponentialGp::ComputeSquaredDistances(x, d);
  }
  std::mt19937 rng;
  Eigen::MatrixXd x;
  Eigen::VectorXd y;
  Eigen::MatrixXd d;
};

TEST(SquaredExponentialGpTest, ChangedPointUpdatesMatchFreshFitsWhenOtherTargetsChangeToo) {
  // The update keeps z = L^-1 y's entries before the changed point only while y keeps them: a target
  // changed before the point (z recomputed), after it (z of the new y), or at it alone (z kept).
  constexpr int kCapacity = 20;
  RandomWindow window(4, kCapacity, 37);
  const Eigen::MatrixXd& d = window.d;
  Eigen::VectorXd& y = window.y;
  SquaredExponentialGp gp(kCapacity);
  const GpHyperparameters theta{0.1, 1.0, 1.0};
  ASSERT_TRUE(gp.Fit(d, y, theta));
  const std::vector<std::pair<int, int>> changes = {{9, 9}, {9, 2}, {9, 15}, {0, 0}, {0, 19}, {19, 19}, {19, 4}};
  int case_index = 0;
  for (const auto& [point, other] : changes) {
    window.MovePoint(point);
    y(point) += 0.3;
    y(other) -= 0.7;  // == point: only the replaced point's target changes
    const std::int64_t updates_before = gp.factor_updates();
    ASSERT_TRUE(gp.FitChangedPoint(d, y, theta, point));
    EXPECT_EQ(gp.factor_updates(), updates_before + 1) << "case " << case_index;
    ExpectEqualsFreshFit(gp, d, y, theta, 1e-12, case_index++);
  }
}

TEST(SquaredExponentialGpTest, ChangedPointFallsBackToAFullFitWhereAnUpdateDoesNotApply) {
  constexpr int kCapacity = 12;
  RandomWindow window(3, kCapacity, 31);
  const Eigen::MatrixXd& d = window.d;
  const Eigen::VectorXd& y = window.y;
  SquaredExponentialGp gp(kCapacity);
  GpHyperparameters theta{0.1, 1.0, 1.0};
  ASSERT_TRUE(gp.FitChangedPoint(d, y, theta, 3));  // no fit yet
  EXPECT_EQ(gp.factor_updates(), 0);
  window.MovePoint(3);
  theta.length_scale = 1.3;  // other hyperparameters
  ASSERT_TRUE(gp.FitChangedPoint(d, y, theta, 3));
  EXPECT_EQ(gp.factor_updates(), 0);
  ExpectEqualsFreshFit(gp, d, y, theta, 1e-12, 0);
  window.MovePoint(5);
  gp.SaveCheckpoint();  // the fit goes to the other slot, which holds no fit of this window
  ASSERT_TRUE(gp.FitChangedPoint(d, y, theta, 5));
  EXPECT_EQ(gp.factor_updates(), 0);
  ExpectEqualsFreshFit(gp, d, y, theta, 1e-12, 1);
  gp.DiscardCheckpoint();
  window.MovePoint(7);
  ASSERT_TRUE(gp.FitChangedPoint(d, y, theta, 7));  // now it applies
  EXPECT_EQ(gp.factor_updates(), 1);
  ExpectEqualsFreshFit(gp, d, y, theta, 1e-12, 2);
}

TEST(SquaredExponentialGpTest, ChangedPointsInAnyOrderLeaveTheCachesThatAFullFitReads) {
  // FitChangedPoint writes a point's column of the cached exponentials and distances and leaves its row
  // stale until a full fit or the gradient reads the lower triangles. Points changed in any order (again,
  // before, after each other) with nothing read between: the gradient, then a full fit at the same
  // hyperparameters that changes one more point (reusing what the caches say is unchanged), and one at a
  // new length scale, each against a fit by a new object.
  constexpr int kCapacity = 20;
  RandomWindow window(4, kCapacity, 43);
  const Eigen::MatrixXd& d = window.d;
  Eigen::VectorXd& y = window.y;
  SquaredExponentialGp gp(kCapacity);
  GpHyperparameters theta{0.1, 1.0, 1.0};
  ASSERT_TRUE(gp.Fit(d, y, theta));
  for (const int point : {9, 2, 15, 9, 0, 19, 2, 10}) {
    window.MovePoint(point);
    y(point) += 0.2;
    ASSERT_TRUE(gp.FitChangedPoint(d, y, theta, point)) << "point " << point;
  }
  EXPECT_EQ(gp.factor_updates(), 8);
  {
    // The likelihood at another jitter refactorises the cached kernel: the first reader here.
    SquaredExponentialGp fresh(kCapacity);
    ASSERT_TRUE(fresh.Fit(d, y, theta));
    const double expected = fresh.LogMarginalLikelihoodWithJitter(y, 1e-3);
    EXPECT_NEAR(gp.LogMarginalLikelihoodWithJitter(y, 1e-3), expected, 1e-11 * std::abs(expected));
  }
  ExpectEqualsFreshFit(gp, d, y, theta, 1e-11, 0);  // includes the gradient
  window.MovePoint(4);
  ASSERT_TRUE(gp.Fit(d, y, theta));
  ExpectEqualsFreshFit(gp, d, y, theta, 1e-11, 1);
  for (const int point : {12, 3}) {
    window.MovePoint(point);
    ASSERT_TRUE(gp.FitChangedPoint(d, y, theta, point)) << "point " << point;
  }
  theta.length_scale = 1.4;
  ASSERT_TRUE(gp.Fit(d, y, theta));
  ExpectEqualsFreshFit(gp, d, y, theta, 1e-11, 2);
}

TEST(SquaredExponentialGpTest, GradientKeepsItsDigitsWhenTheSignalIsFarBelowTheNoise) {
  // sigma_f^2 << sigma_y^2: the sigma_f term is a sum of small entries, not a difference of nearly equal
  // totals (which lost 3.4% at (1e3, 1e-4)). Checked against the long double reference, with the other
  // hyperparameter corners of the default bounds.
  std::mt19937 rng(37);
  const int n = 30;
  const Eigen::MatrixXd x = RandomInputs(6, n, rng, 0.7);
  const Eigen::VectorXd y = SmoothTargets(x, rng, 0.1);
  Eigen::MatrixXd d(n, n);
  SquaredExponentialGp::ComputeSquaredDistances(x, d);
  SquaredExponentialGp gp(n);
  for (const GpHyperparameters theta : {GpHyperparameters{1e3, 1e-4, 1.0}, GpHyperparameters{10.0, 1e-3, 0.5},
                                        GpHyperparameters{1e-2, 1.0, 0.8}, GpHyperparameters{1.0, 1e3, 2.0}}) {
    ASSERT_TRUE(gp.Fit(d, y, theta));
    const Eigen::Vector3d gradient = gp.LogLikelihoodGradient();
    const Eigen::Vector3d reference = testing::LongDoubleGpReference(x, y, theta).gradient;
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(gradient(c), reference(c), 1e-6 * std::abs(reference(c)) + 1e-300)
          << "component " << c << " at theta = (" << theta.noise_std << ", " << theta.signal_std << ", "
          << theta.length_scale << ")";
    }
  }
}

/// Windows whose K factorises in double but is numerically singular: sigma_y^2 / sigma_f^2 = 1e-14 (the
/// smallest noise and largest signal of the default bounds), and a window of 50 at 1e-12 (pivot ratio 2e-12),
/// where the plain factor's gradient has the wrong sign in its length-scale component.
struct SingularCorner {
  const char* name;
  Eigen::MatrixXd inputs;
  Eigen::VectorXd targets;
  GpHyperparameters theta;
  /// Relative accuracy of the gradient at the jittered K in double: its traces cancel by about
  /// eps alpha^2 sigma_f^2 n / |gradient| (the plain factor's gradients were off by factors up to 1e4).
  double gradient_tolerance = 3e-3;
};

std::vector<SingularCorner> NumericallySingularCorners() {
  std::mt19937 rng(41);
  std::vector<SingularCorner> corners;
  const Eigen::MatrixXd base = RandomInputs(3, 6, rng);
  Eigen::MatrixXd duplicates(3, 12);
  duplicates << base, base;
  corners.push_back({"duplicate inputs", duplicates, SmoothTargets(duplicates, rng, 0.1), {1e-4, 1e3, 1.0}});
  const Eigen::MatrixXd spread = RandomInputs(3, 15, rng);
  corners.push_back({"huge length scale", spread, SmoothTargets(spread, rng, 0.1), {1e-4, 1e3, 1e3}});
  Eigen::MatrixXd shifted = base;
  shifted.row(0).array() += 1e-7;
  Eigen::MatrixXd near_duplicates(3, 12);
  near_duplicates << base, shifted;
  corners.push_back(
      {"near-duplicate inputs", near_duplicates, SmoothTargets(near_duplicates, rng, 0.1), {1e-4, 1e3, 1.0}});
  const Eigen::MatrixXd locations = RandomInputs(6, 25, rng, 0.7);
  Eigen::MatrixXd window(6, 50);
  window << locations, locations;
  corners.push_back(
      {"50 duplicated inputs, pivot ratio 2e-12", window, SmoothTargets(window, rng, 0.1), {1e-4, 100.0, 1.0}, 1e-2});
  return corners;
}

TEST(SquaredExponentialGpTest, NumericallySingularKernelThatFactorisesGetsJitter) {
  for (const SingularCorner& corner : NumericallySingularCorners()) {
    SCOPED_TRACE(corner.name);
    const Eigen::Index n = corner.targets.size();
    Eigen::MatrixXd d(n, n);
    SquaredExponentialGp::ComputeSquaredDistances(corner.inputs, d);
    // Why: the plain K's Cholesky pivots (in long double) span more than 11 decades.
    ASSERT_LT(testing::LongDoubleGpReference(corner.inputs, corner.targets, corner.theta).pivot_ratio, 1e-11);
    SquaredExponentialGp gp(static_cast<int>(n));
    ASSERT_TRUE(gp.Fit(d, corner.targets, corner.theta));
    // The plain factorisation succeeded; the singularity test added the jitter, and the first one sufficed.
    EXPECT_EQ(gp.jitter_recoveries(), 1);
    EXPECT_EQ(gp.ill_conditioned_recoveries(), 1);
    const double mean_diagonal =
        corner.theta.signal_std * corner.theta.signal_std + corner.theta.noise_std * corner.theta.noise_std;
    EXPECT_NEAR(gp.jitter(), 1e-10 * mean_diagonal, 1e-15 * mean_diagonal);
    // At the jittered K, likelihood and gradient (sign and value) agree with the reference at the same jitter,
    // to the accuracy its conditioning allows in double (cond ~ n 1e10: ~1e-6 for the likelihood).
    const testing::LongDoubleGpFit reference =
        testing::LongDoubleGpReference(corner.inputs, corner.targets, corner.theta, gp.jitter());
    EXPECT_GE(reference.pivot_ratio, 1e-10);
    EXPECT_NEAR(gp.log_marginal_likelihood(), reference.log_likelihood, 1e-5 * std::abs(reference.log_likelihood));
    const Eigen::Vector3d gradient = gp.LogLikelihoodGradient();
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(std::signbit(gradient(c)), std::signbit(reference.gradient(c))) << "component " << c;
      EXPECT_NEAR(gradient(c), reference.gradient(c), corner.gradient_tolerance * std::abs(reference.gradient(c)))
          << "component " << c;
    }
  }
}

TEST(SquaredExponentialGpTest, IllConditionedButNotSingularKernelGetsNoJitter) {
  // Duplicate inputs at sigma_y^2 / sigma_f^2 = 1e-8: K is ill conditioned (pivot ratio ~1e-8) but its
  // double factor is accurate, so no jitter is added and the fit is that of the plain K (to the accuracy of
  // double at cond ~1e9: 1e-8 for the likelihood, 1e-3 for the gradient).
  std::mt19937 rng(43);
  const Eigen::MatrixXd base = RandomInputs(3, 6, rng);
  Eigen::MatrixXd x(3, 12);
  x << base, base;
  const Eigen::VectorXd y = SmoothTargets(x, rng, 0.1);
  const GpHyperparameters theta{1e-3, 10.0, 1.0};
  const testing::LongDoubleGpFit reference = testing::LongDoubleGpReference(x, y, theta);
  ASSERT_GT(reference.pivot_ratio, 1e-10);
  ASSERT_LT(reference.pivot_ratio, 1e-6);
  Eigen::MatrixXd d(12, 12);
  SquaredExponentialGp::ComputeSquaredDistances(x, d);
  SquaredExponentialGp gp(12);
  ASSERT_TRUE(gp.Fit(d, y, theta));
  EXPECT_EQ(gp.jitter(), 0.0);
  EXPECT_EQ(gp.jitter_recoveries(), 0);
  EXPECT_NEAR(gp.log_marginal_likelihood(), reference.log_likelihood, 1e-8 * std::abs(reference.log_likelihood));
  const Eigen::Vector3d gradient = gp.LogLikelihoodGradient();
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(gradient(c), reference.gradient(c), 1e-3 * std::abs(reference.gradient(c))) << "component " << c;
  }
}

TEST(SquaredExponentialGpTest, ChangedPointUpdatesApplyTheSingularityTestLikeFreshFits) {
  // A sliding window at sigma_y^2 / sigma_f^2 = 1e-14 into which, now and then, a point arrives that duplicates
  // one already in the window: while both are in it, K is numerically singular and every fit (the O(N^2)
  // update that brings the duplicate in included) must be jittered as a fresh fit is; otherwise updates apply.
  constexpr int kCapacity = 20, kDimension = 6, kTicks = 8 * kCapacity;
  std::mt19937 rng(47);
  Eigen::MatrixXd stream = RandomInputs(kDimension, kTicks, rng, 0.8);
  for (int t = 10; t < kTicks; t += 30) stream.col(t) = stream.col(t - 4);
  const Eigen::VectorXd stream_targets = SmoothTargets(stream, rng, 0.05);
  SlidingWindow window(kDimension, kCapacity);
  SquaredExponentialGp gp(kCapacity);
  const GpHyperparameters theta{1e-4, 1e3, 1.0};
  int jittered = 0;
  for (int t = 0; t < kTicks; ++t) {
    const int slot = window.Add(stream, stream_targets, t);
    const Eigen::MatrixXd d = window.SquaredDistances();
    ASSERT_TRUE(gp.FitChangedPoint(d, window.values(), theta, slot)) << "t = " << t;
    bool has_duplicate = false;
    for (int i = 0; i < window.count; ++i)
      for (int j = 0; j < i; ++j) has_duplicate = has_duplicate || window.inputs.col(i) == window.inputs.col(j);
    EXPECT_EQ(gp.jitter() > 0.0, has_duplicate) << "t = " << t;
    jittered += has_duplicate;
    SquaredExponentialGp fresh(kCapacity);
    ASSERT_TRUE(fresh.Fit(d, window.values(), theta));
    EXPECT_EQ(gp.jitter(), fresh.jitter()) << "t = " << t;
    ExpectEqualsFreshFit(gp, d, window.values(), theta, 1e-9, t);
  }
  EXPECT_GT(jittered, 0);
  EXPECT_EQ(gp.jitter_recoveries(), jittered);
  EXPECT_GT(gp.ill_conditioned_recoveries(), 0);
  EXPECT_GT(gp.factor_updates(), kTicks / 4);
}

TEST(SquaredExponentialGpTest, LikelihoodAtAnotherJitterMatchesTheReference) {
  std::mt19937 rng(53);
  const int n = 15;
  const Eigen::MatrixXd x = RandomInputs(3, n, rng);
  const Eigen::VectorXd y = SmoothTargets(x, rng, 0.1);
  Eigen::MatrixXd d(n, n);
  SquaredExponentialGp::ComputeSquaredDistances(x, d);
  SquaredExponentialGp gp(n);
  EXPECT_THROW(gp.LogMarginalLikelihoodWithJitter(y, 1e-3), std::logic_error);
  const GpHyperparameters kept{0.1, 1.0, 0.8};
  ASSERT_TRUE(gp.Fit(d, y, kept));
  const double own = gp.log_marginal_likelihood();
  const Eigen::VectorXd alpha = gp.alpha();
  EXPECT_EQ(gp.LogMarginalLikelihoodWithJitter(y, 0.0), own);
  for (const double jitter : {1e-6, 1e-2, 0.5}) {
    const double reference = testing::LongDoubleGpReference(x, y, kept, jitter).log_likelihood;
    EXPECT_NEAR(gp.LogMarginalLikelihoodWithJitter(y, jitter), reference, 1e-10 * std::abs(reference)) << jitter;
  }
  // The fit itself is unchanged.
  EXPECT_EQ(gp.log_marginal_likelihood(), own);
  EXPECT_EQ(gp.jitter(), 0.0);
  EXPECT_EQ(gp.alpha(), alpha);
  // The checkpointed fit, while another one is current.
  EXPECT_THROW(gp.CheckpointLogMarginalLikelihoodWithJitter(y, 1e-3), std::logic_error);
  gp.SaveCheckpoint();
  const GpHyperparameters other{0.3, 0.5, 2.0};
  ASSERT_TRUE(gp.Fit(d, y, other));
  const double reference = testing::LongDoubleGpReference(x, y, kept, 1e-2).log_likelihood;
  EXPECT_NEAR(gp.CheckpointLogMarginalLikelihoodWithJitter(y, 1e-2), reference, 1e-10 * std::abs(reference));
  const double other_reference = testing::LongDoubleGpReference(x, y, other, 1e-2).log_likelihood;
  EXPECT_NEAR(gp.LogMarginalLikelihoodWithJitter(y, 1e-2), other_reference, 1e-10 * std::abs(other_reference));
  gp.RestoreCheckpoint();
  EXPECT_EQ(gp.log_marginal_likelihood(), own);
  EXPECT_THROW(gp.LogMarginalLikelihoodWithJitter(y.head(n - 1), 1e-3), std::invalid_argument);
  EXPECT_THROW(gp.LogMarginalLikelihoodWithJitter(y, -1e-3), std::invalid_argument);
  EXPECT_THROW(gp.LogMarginalLikelihoodWithJitter(y, std::nan("")), std::invalid_argument);
}

TEST(SquaredExponentialGpTest, LogMarginalLikelihoodMatchesDenseComputation) {
  std::mt19937 rng(2);
  const int n = 30;
  const Eigen::MatrixXd x = RandomInputs(3, n, rng);
  const Eigen::VectorXd y = SmoothTargets(x, rng, 0.1);
  Eigen::MatrixXd d(n, n);
  SquaredExponentialGp::ComputeSquaredDistances(x, d);
  SquaredExponentialGp gp(50);
  for (const GpHyperparameters theta :
       {GpHyperparameters{0.1, 1.0, 0.7}, GpHyperparameters{0.5, 0.3, 2.0}, GpHyperparameters{0.02, 2.0, 0.3}}) {
    ASSERT_TRUE(gp.Fit(d, y, theta));
    EXPECT_EQ(gp.size(), n);
    EXPECT_EQ(gp.jitter(), 0.0);
    const double reference = ReferenceLogLikelihood(x, y, theta);
    EXPECT_NEAR(gp.log_marginal_likelihood(), reference, 1e-8 * std::max(1.0, std::abs(reference)));
    const Eigen::VectorXd reference_alpha = ReferenceCovariance(x, theta).fullPivLu().solve(y);
    EXPECT_LT((gp.alpha() - reference_alpha).norm(), 1e-8 * reference_alpha.norm());
  }
}

TEST(SquaredExponentialGpTest, GradientMatchesCentralFiniteDifferences) {
  std::mt19937 rng(3);
  const int n = 25;
  const Eigen::MatrixXd x = RandomInputs(2, n, rng);
  const Eigen::VectorXd y = SmoothTargets(x, rng, 0.1);
  Eigen::MatrixXd d(n, n);
  SquaredExponentialGp::ComputeSquaredDistances(x, d);
  SquaredExponentialGp gp(n);
  const double h = 1e-5;
  for (const GpHyperparameters theta :
       {GpHyperparameters{0.1, 1.0, 0.7}, GpHyperparameters{0.6, 0.4, 2.5}, GpHyperparameters{0.05, 1.5, 0.25}}) {
    ASSERT_TRUE(gp.Fit(d, y, theta));
    const Eigen::Vector3d gradient = gp.LogLikelihoodGradient();
    const Eigen::Vector3d log_theta = ToLog(theta);
    for (int c = 0; c < 3; ++c) {
      Eigen::Vector3d plus = log_theta, minus = log_theta;
      plus(c) += h;
      minus(c) -= h;
      const double finite_difference =
          (ReferenceLogLikelihood(x, y, FromLog(plus)) - ReferenceLogLikelihood(x, y, FromLog(minus))) / (2.0 * h);
      EXPECT_NEAR(gradient(c), finite_difference, 1e-5 * std::max(1.0, std::abs(finite_difference)))
          << "component " << c << " at theta = (" << theta.noise_std << ", " << theta.signal_std << ", "
          << theta.length_scale << ")";
    }
  }
}

TEST(SquaredExponentialGpTest, PredictionMatchesDenseSolve) {
  std::mt19937 rng(4);
  const int n = 40;
  const Eigen::MatrixXd x = RandomInputs(4, n, rng);
  const Eigen::VectorXd y = SmoothTargets(x, rng, 0.05);
  const GpHyperparameters theta{0.05, 0.9, 1.1};
  Eigen::MatrixXd d(n, n);
  SquaredExponentialGp::ComputeSquaredDistances(x, d);
  SquaredExponentialGp gp(50);
  ASSERT_TRUE(gp.Fit(d, y, theta));

  const Eigen::MatrixXd inverse = ReferenceCovariance(x, theta).fullPivLu().inverse();
  const Eigen::MatrixXd queries = RandomInputs(4, 6, rng, 2.0);
  Eigen::VectorXd to_query(n);
  for (int q = 0; q < queries.cols(); ++q) {
    Eigen::VectorXd k_star(n);
    for (int i = 0; i < n; ++i) k_star(i) = ReferenceKernel(x.col(i), queries.col(q), theta);
    const double mean = k_star.dot(inverse * y);
    const double variance = theta.signal_std * theta.signal_std - k_star.dot(inverse * k_star);
    SquaredExponentialGp::ComputeSquaredDistancesToPoint(x, queries.col(q), to_query);
    EXPECT_NEAR(gp.Predict(to_query), mean, 1e-9 * std::max(1.0, std::abs(mean)));
    EXPECT_NEAR(gp.PredictiveVariance(to_query), variance, 1e-9);
  }
  EXPECT_THROW(gp.Predict(Eigen::VectorXd::Zero(n - 1)), std::invalid_argument);
  EXPECT_THROW(gp.PredictiveVariance(Eigen::VectorXd::Zero(n + 1)), std::invalid_argument);
}

TEST(SquaredExponentialGpTest, SingularKernelWithDuplicateInputsRecoversWithJitter) {
  // Three well-separated locations, each observed four times: with sigma_y^2 = 1e-18 below the rounding
  // of sigma_f^2 = 1, K is exactly a block diagonal of all-ones blocks and has zero Cholesky pivots.
  const int n = 12;
  Eigen::MatrixXd x(2, n);
  Eigen::VectorXd y(n);
  for (int j = 0; j < n; ++j) {
    x.col(j) << 100.0 * (j % 3), -50.0 * (j % 3);
    y(j) = (j % 3) - 1.0 + 0.01 * j;
  }
  Eigen::MatrixXd d(n, n);
  SquaredExponentialGp::ComputeSquaredDistances(x, d);
  SquaredExponentialGp gp(20);
  ASSERT_TRUE(gp.Fit(d, y, {1e-9, 1.0, 1.0}));
  EXPECT_EQ(gp.jitter_recoveries(), 1);
  EXPECT_GT(gp.jitter(), 0.0);
  EXPECT_LE(gp.jitter(), 1e-4);
  EXPECT_TRUE(std::isfinite(gp.log_marginal_likelihood()));
  // The posterior mean at a repeated location is (almost exactly) the average of its observations.
  Eigen::VectorXd to_query(n);
  for (int location = 0; location < 3; ++location) {
    SquaredExponentialGp::ComputeSquaredDistancesToPoint(x, x.col(location), to_query);
    double average = 0.0;
    for (int j = location; j < n; j += 3) average += y(j) / 4.0;
    EXPECT_NEAR(gp.Predict(to_query), average, 1e-6);
  }
  // A well-conditioned fit afterwards needs no jitter and leaves the counter alone.
  ASSERT_TRUE(gp.Fit(d, y, {0.1, 1.0, 1.0}));
  EXPECT_EQ(gp.jitter_recoveries(), 1);
  EXPECT_EQ(gp.jitter(), 0.0);
}

TEST(SquaredExponentialGpTest, NonFiniteDataFailsAndLeavesPrior) {
  std::mt19937 rng(5);
  const int n = 10;
  const Eigen::MatrixXd x = RandomInputs(2, n, rng);
  Eigen::VectorXd y = SmoothTargets(x, rng, 0.1);
  Eigen::MatrixXd d(n, n);
  SquaredExponentialGp::ComputeSquaredDistances(x, d);
  SquaredExponentialGp gp(n);
  y(3) = std::nan("");
  EXPECT_FALSE(gp.Fit(d, y, {0.1, 1.0, 1.0}));
  EXPECT_EQ(gp.size(), 0);
  EXPECT_EQ(gp.Predict(Eigen::VectorXd::Zero(n)), 0.0);
  EXPECT_EQ(gp.PredictiveVariance(Eigen::VectorXd::Zero(n)), 1.0);
  EXPECT_THROW(gp.LogLikelihoodGradient(), std::logic_error);
  y(3) = 0.0;
  d(4, 2) = std::nan("");
  EXPECT_FALSE(gp.Fit(d, y, {0.1, 1.0, 1.0}));
  EXPECT_EQ(gp.size(), 0);
}

TEST(SquaredExponentialGpTest, WindowFillingUpBelowCapacity) {
  std::mt19937 rng(6);
  const int capacity = 20;
  const Eigen::MatrixXd x = RandomInputs(3, capacity, rng);
  const Eigen::VectorXd y = SmoothTargets(x, rng, 0.1);
  const GpHyperparameters theta{0.1, 1.0, 0.8};
  const Eigen::VectorXd query = Eigen::Vector3d(0.2, -0.3, 0.1);
  Eigen::MatrixXd d_storage(capacity, capacity);
  Eigen::VectorXd to_query_storage(capacity);
  SquaredExponentialGp gp(capacity);
  for (int n = 1; n <= capacity; ++n) {
    const Eigen::MatrixXd xn = x.leftCols(n);
    auto d = d_storage.topLeftCorner(n, n);
    auto to_query = to_query_storage.head(n);
    SquaredExponentialGp::ComputeSquaredDistances(xn, d);
    SquaredExponentialGp::ComputeSquaredDistancesToPoint(xn, query, to_query);
    ASSERT_TRUE(gp.Fit(d, y.head(n), theta));
    EXPECT_EQ(gp.size(), n);
    const double reference = ReferenceLogLikelihood(xn, y.head(n), theta);
    EXPECT_NEAR(gp.log_marginal_likelihood(), reference, 1e-9 * std::max(1.0, std::abs(reference)));
    Eigen::VectorXd k_star(n);
    for (int i = 0; i < n; ++i) k_star(i) = ReferenceKernel(xn.col(i), query, theta);
    const Eigen::VectorXd weights = ReferenceCovariance(xn, theta).fullPivLu().solve(y.head(n));
    EXPECT_NEAR(gp.Predict(to_query), k_star.dot(weights), 1e-10);
  }
  EXPECT_THROW(gp.Fit(Eigen::MatrixXd::Zero(21, 21), Eigen::VectorXd::Zero(21), theta), std::invalid_argument);
}

TEST(SquaredExponentialGpTest, InvalidArgumentsThrow) {
  EXPECT_THROW(SquaredExponentialGp(0), std::invalid_argument);
  SquaredExponentialGp gp(5);
  const Eigen::MatrixXd d = Eigen::MatrixXd::Zero(3, 3);
  const Eigen::VectorXd y = Eigen::VectorXd::Zero(3);
  EXPECT_THROW(gp.Fit(d, Eigen::VectorXd::Zero(0), {1.0, 1.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(gp.Fit(Eigen::MatrixXd::Zero(3, 2), y, {1.0, 1.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(gp.Fit(d, y, {0.0, 1.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(gp.Fit(d, y, {1.0, -1.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(gp.Fit(d, y, {1.0, 1.0, std::nan("")}), std::invalid_argument);
  EXPECT_THROW(gp.RestoreCheckpoint(), std::logic_error);
}

TEST(SquaredExponentialGpTest, CheckpointRestoresEarlierFitWithoutRefit) {
  std::mt19937 rng(7);
  const int n = 15;
  const Eigen::MatrixXd x = RandomInputs(2, n, rng);
  const Eigen::VectorXd y = SmoothTargets(x, rng, 0.1);
  Eigen::MatrixXd d(n, n);
  SquaredExponentialGp::ComputeSquaredDistances(x, d);
  const GpHyperparameters kept{0.1, 1.0, 0.7};
  SquaredExponentialGp gp(n);
  ASSERT_TRUE(gp.Fit(d, y, kept));
  gp.SaveCheckpoint();
  EXPECT_TRUE(gp.has_checkpoint());
  ASSERT_TRUE(gp.Fit(d, y, {0.3, 0.5, 2.0}));
  ASSERT_TRUE(gp.Fit(d.topLeftCorner(10, 10), y.head(10), {0.2, 0.7, 1.0}));
  EXPECT_EQ(gp.size(), 10);
  gp.RestoreCheckpoint();
  EXPECT_EQ(gp.size(), n);
  EXPECT_EQ(gp.hyperparameters().length_scale, kept.length_scale);
  EXPECT_NEAR(gp.log_marginal_likelihood(), ReferenceLogLikelihood(x, y, kept), 1e-9);
  const Eigen::VectorXd reference_alpha = ReferenceCovariance(x, kept).fullPivLu().solve(y);
  EXPECT_LT((gp.alpha() - reference_alpha).norm(), 1e-9 * reference_alpha.norm());
  // The restored fit is fully usable, gradient included.
  const Eigen::Vector3d gradient = gp.LogLikelihoodGradient();
  Eigen::Vector3d plus = ToLog(kept), minus = ToLog(kept);
  plus(2) += 1e-5;
  minus(2) -= 1e-5;
  EXPECT_NEAR(gradient(2),
              (ReferenceLogLikelihood(x, y, FromLog(plus)) - ReferenceLogLikelihood(x, y, FromLog(minus))) / 2e-5,
              1e-5 * std::max(1.0, std::abs(gradient(2))));
  gp.DiscardCheckpoint();
  EXPECT_FALSE(gp.has_checkpoint());
}

TEST(SquaredExponentialGpTest, NoHeapAllocationAfterConstruction) {
  std::mt19937 rng(8);
  const int n = 50;
  const Eigen::MatrixXd x = RandomInputs(6, n, rng);
  const Eigen::VectorXd y = SmoothTargets(x, rng, 0.1);
  const Eigen::VectorXd query = x.col(3) + Eigen::VectorXd::Constant(6, 0.05);
  Eigen::MatrixXd d(n, n);
  Eigen::VectorXd to_query(n);
  Eigen::MatrixXd duplicates = Eigen::MatrixXd::Zero(6, 8);
  Eigen::MatrixXd d_duplicates(8, 8);
  SquaredExponentialGp gp(n);
  Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
  double mean = 0.0, variance = 0.0;
  bool ok = true;
  std::int64_t allocations = -1;
  {
    testing::ScopedAllocationCounter counter;
    SquaredExponentialGp::ComputeSquaredDistances(x, d);
    SquaredExponentialGp::ComputeSquaredDistancesToPoint(x, query, to_query);
    ok = ok && gp.Fit(d, y, {0.1, 1.0, 1.0});
    gp.SaveCheckpoint();
    ok = ok && gp.Fit(d.topLeftCorner(30, 30), y.head(30), {0.2, 0.8, 1.5});
    gradient = gp.LogLikelihoodGradient();
    gp.RestoreCheckpoint();
    gp.DiscardCheckpoint();
    gradient += gp.LogLikelihoodGradient();
    mean = gp.Predict(to_query);
    variance = gp.PredictiveVariance(to_query);
    SquaredExponentialGp::ComputeSquaredDistances(duplicates, d_duplicates);
    ok = ok && gp.Fit(d_duplicates, y.head(8), {1e-9, 1.0, 1.0});  // jitter recovery path
    ok = ok && std::isfinite(gp.LogMarginalLikelihoodWithJitter(y.head(8), 1e-3));
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_TRUE(ok);
  EXPECT_EQ(gp.jitter_recoveries(), 1);
  EXPECT_TRUE(gradient.allFinite());
  EXPECT_TRUE(std::isfinite(mean));
  EXPECT_TRUE(std::isfinite(variance));
}

}  // namespace
}  // namespace idlearn
