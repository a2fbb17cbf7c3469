#include "blocks/gaussian_process_error_model.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <deque>
#include <initializer_list>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "blocks/adder.h"
#include "blocks/framework/block.h"
#include "blocks/framework/context.h"
#include "blocks/framework/diagram.h"
#include "blocks/framework/diagram_builder.h"
#include "blocks/framework/simulator.h"
#include "blocks/models/diagonal_inertia_model.h"
#include "solvers/hyperparameter_update.h"
#include "tests/allocation_counter.h"
#include "tests/error_message_assertions.h"
#include "tests/reference_gp_error_model.h"

namespace idlearn {
namespace {

constexpr double kDt = 0.01;
constexpr int kJoints = 2;
const Eigen::Vector2d kInertia(2.5, 1.5);

/// Smooth, distinct per-tick signals for every input of the GP block, with optional corruptions.
struct Script {
  std::set<std::int64_t> nan_actual_ticks;  // qdd_actual is NaN at these ticks
  std::int64_t perturbed_tau_tick = -1;     // tau is changed at this tick only
  bool constant_inputs = false;             // q, qdot and qdd_actual as at tick 0: every point the same input
  std::set<std::int64_t> untrusted_ticks;   // "sample_trusted" is 0 and qdd_actual a burst of 1e4 here
  double SampleTrusted(std::int64_t k) const { return untrusted_ticks.count(k) ? 0.0 : 1.0; }
  Eigen::VectorXd Q(std::int64_t k) const {
    const double t = constant_inputs ? 0.0 : static_cast<double>(k);
    return Eigen::Vector2d(0.5 * std::sin(0.31 * t), 0.4 * std::cos(0.23 * t));
  }
  Eigen::VectorXd Qdot(std::int64_t k) const {
    const double t = constant_inputs ? 0.0 : static_cast<double>(k);
    return Eigen::Vector2d(0.8 * std::cos(0.31 * t), -0.3 * std::sin(0.23 * t));
  }
  Eigen::VectorXd QddDesired(std::int64_t k) const {
    const double t = static_cast<double>(k);
    return Eigen::Vector2d(-0.2 * std::sin(0.17 * t), 0.3 * std::cos(0.11 * t));
  }
  Eigen::VectorXd QddActual(std::int64_t k) const {
    const double t = constant_inputs ? 0.0 : static_cast<double>(k);
    if (nan_actual_ticks.count(k)) return Eigen::Vector2d(0.1, std::numeric_limits<double>::quiet_NaN());
    if (untrusted_ticks.count(k)) return Eigen::Vector2d(1e4, -1e4);
    return Eigen::Vector2d(0.25 * std::sin(0.19 * t + 0.3), -0.35 * std::cos(0.13 * t));
  }
  Eigen::VectorXd Tau(std::int64_t k) const {
    const double t = static_cast<double>(k);
    Eigen::VectorXd tau = Eigen::Vector2d(1.2 * std::sin(0.29 * t), 0.7 * std::cos(0.37 * t) + 0.2);
    if (k == perturbed_tau_tick) tau += Eigen::Vector2d(0.5, -0.4);
    return tau;
  }
};

/// Outputs the script's signals at the Context's tick (reading no input).
class ScriptSource final : public Block {
 public:
  explicit ScriptSource(Script script) : script_(std::move(script)) {
    Declare("q", &Script::Q);
    Declare("qdot", &Script::Qdot);
    Declare("qdd_desired", &Script::QddDesired);
    Declare("qdd_actual", &Script::QddActual);
    Declare("tau", &Script::Tau);
    DeclareOutputPort(
        "sample_trusted", 1,
        [this](const BlockContext& c, VectorView out) { out[0] = script_.SampleTrusted(c.tick()); },
        DependsOn::Nothing());
  }

 private:
  void Declare(const std::string& name, Eigen::VectorXd (Script::*signal)(std::int64_t) const) {
    DeclareOutputPort(
        name, kJoints, [this, signal](const BlockContext& c, VectorView out) { out = (script_.*signal)(c.tick()); },
        DependsOn::Nothing());
  }
  Script script_;
};

GaussianProcessErrorModel::Params SmallWindow() {
  GaussianProcessErrorModel::Params params;
  params.window_size = 8;
  params.min_points = 5;
  params.prediction_smoothing = 0.3;
  params.hyperparameters.gradient_steps = 0;
  params.initial = GpHyperparameters{0.3, 1.5, 0.8};
  return params;
}

/// What the block showed at each tick (the monitor runs after the outputs, before the updates).
struct Record {
  std::vector<Eigen::VectorXd> psi;
  std::vector<int> window_count;                      // after the updates of ticks < k
  std::vector<std::vector<GpHyperparameters>> theta;  // per joint, after the updates of ticks < k
  int final_window_count = 0;
  std::int64_t untrusted_samples = 0;
  std::int64_t rejected_samples = 0, accepted_updates = 0, rejected_updates = 0, jitter = 0, jitter_matched = 0;
  std::vector<GpHyperparameters> final_theta;
};

Record RunGp(const Script& script, const GaussianProcessErrorModel::Params& params, int ticks) {
  auto model = std::make_shared<DiagonalInertiaModel>(kInertia);
  DiagramBuilder builder;
  auto& source = builder.Add<ScriptSource>("script", script);
  auto& gp = builder.Add<GaussianProcessErrorModel>("gp", model, params, kDt);
  for (const char* port : {"q", "qdot", "qdd_desired", "qdd_actual", "tau"}) {
    builder.Connect(source.output(port), gp.input(port));
  }
  if (params.reads_sample_trusted) builder.Connect(source.output("sample_trusted"), gp.input("sample_trusted"));
  const Diagram diagram = builder.Build();
  Simulator simulator(diagram);
  Record record;
  simulator.AddMonitor([&](const Context& c) {
    record.psi.push_back(c.output(gp.output("psi")));
    record.window_count.push_back(gp.WindowCount(c));
    record.theta.push_back({gp.Hyperparameters(c, 0), gp.Hyperparameters(c, 1)});
  });
  simulator.Initialize();
  for (int k = 0; k < ticks; ++k) simulator.Step();
  const Context& c = simulator.context();
  record.final_window_count = gp.WindowCount(c);
  record.rejected_samples = gp.RejectedSamples(c);
  record.untrusted_samples = gp.UntrustedSamples(c);
  record.accepted_updates = gp.AcceptedUpdates(c);
  record.rejected_updates = gp.RejectedUpdates(c);
  record.jitter = gp.JitterRecoveries(c);
  record.jitter_matched = gp.JitterMatchedComparisons(c);
  record.final_theta = {gp.Hyperparameters(c, 0), gp.Hyperparameters(c, 1)};
  return record;
}

/// The documented data of the window: the update at tick j >= 1 forms the point of tick j-1,
/// x = (q, qdot)[j-1] with qdd_actual[j], y = tau[j-1] - M_hat qdd_actual[j]; non-finite points are
/// skipped; the N newest are kept.
struct ReferenceWindow {
  std::deque<Eigen::VectorXd> inputs;
  std::deque<Eigen::VectorXd> targets;
  int capacity;
  int ingested = 0;
  int fits = 0;  // ingestions that left >= 2 points (each runs one hyperparameter update per joint)
  void Update(const Script& s, std::int64_t j) {
    if (j < 1 || s.untrusted_ticks.count(j)) return;
    Eigen::VectorXd x(3 * kJoints);
    x << s.Q(j - 1), s.Qdot(j - 1), s.QddActual(j);
    const Eigen::VectorXd y = s.Tau(j - 1) - kInertia.cwiseProduct(s.QddActual(j));
    if (!x.allFinite() || !y.allFinite()) return;
    inputs.push_back(x);
    targets.push_back(y);
    if (static_cast<int>(inputs.size()) > capacity) {
      inputs.pop_front();
      targets.pop_front();
    }
    ++ingested;
    if (inputs.size() >= 2) ++fits;
  }
  int count() const { return static_cast<int>(inputs.size()); }

  /// Dense GP posterior mean of joint `joint` at `query`: k_*^T (K + sigma_y^2 I)^-1 y.
  double PosteriorMean(const Eigen::VectorXd& query, int joint, const GpHyperparameters& theta) const {
    const int n = count();
    const auto kernel = [&](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
      return theta.signal_std * theta.signal_std *
             std::exp(-(a - b).squaredNorm() / (2.0 * theta.length_scale * theta.length_scale));
    };
    Eigen::MatrixXd k(n, n);
    Eigen::VectorXd y(n), k_star(n);
    for (int i = 0; i < n; ++i) {
      for (int m = 0; m < n; ++m) k(i, m) = kernel(inputs[i], inputs[m]);
      k(i, i) += theta.noise_std * theta.noise_std;
      y[i] = targets[i][joint];
      k_star[i] = kernel(inputs[i], query);
    }
    return k_star.dot(k.llt().solve(y));
  }
  /// Dense latent posterior variance over the prior's at `query`: 1 - k_*^T (K + sigma_y^2 I)^-1 k_* / sigma_f^2.
  double PosteriorVarianceRatio(const Eigen::VectorXd& query, const GpHyperparameters& theta) const {
    const int n = count();
    const double prior = theta.signal_std * theta.signal_std;
    const auto kernel = [&](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
      return prior * std::exp(-(a - b).squaredNorm() / (2.0 * theta.length_scale * theta.length_scale));
    };
    Eigen::MatrixXd k(n, n);
    Eigen::VectorXd k_star(n);
    for (int i = 0; i < n; ++i) {
      for (int m = 0; m < n; ++m) k(i, m) = kernel(inputs[i], inputs[m]);
      k(i, i) += theta.noise_std * theta.noise_std;
      k_star[i] = kernel(inputs[i], query);
    }
    return 1.0 - k_star.dot(k.llt().solve(k_star)) / prior;
  }
};

Eigen::VectorXd Query(const Script& s, std::int64_t k) {
  Eigen::VectorXd query(3 * kJoints);
  query << s.Q(k), s.Qdot(k), s.QddDesired(k);
  return query;
}

/// Expects the model's output at each of the `ticks` ticks of `record` to be the kappa-smoothed dense posterior
/// mean of the points ingested before it (0 while fewer than min_points), finite, to 1e-9; returns how many
/// points the reference ingested.
int ExpectSmoothedPosteriorMeans(const Record& record, const Script& script,
                                 const GaussianProcessErrorModel::Params& params, int ticks) {
  ReferenceWindow window{{}, {}, params.window_size};
  const double kappa = params.prediction_smoothing;
  Eigen::VectorXd psi = Eigen::VectorXd::Zero(kJoints);
  for (int k = 0; k < ticks; ++k) {
    EXPECT_EQ(record.window_count[k], window.count()) << "tick " << k;
    for (int j = 0; j < kJoints; ++j) {
      psi[j] = (1.0 - kappa) * psi[j] + (window.count() >= params.min_points
                                             ? kappa * window.PosteriorMean(Query(script, k), j, params.initial)
                                             : 0.0);
    }
    EXPECT_TRUE(record.psi[k].allFinite()) << "tick " << k;
    EXPECT_LT((record.psi[k] - psi).cwiseAbs().maxCoeff(), 1e-9) << "tick " << k;
    window.Update(script, k);
  }
  return window.ingested;
}

void ExpectSameTheta(const GpHyperparameters& a, const GpHyperparameters& b) {
  EXPECT_EQ(a.noise_std, b.noise_std);
  EXPECT_EQ(a.signal_std, b.signal_std);
  EXPECT_EQ(a.length_scale, b.length_scale);
}

TEST(GaussianProcessErrorModelTest, PredictionIsTheSmoothedDensePosteriorMeanOfTheWindow) {
  const GaussianProcessErrorModel::Params params = SmallWindow();
  Script script;
  constexpr int kTicks = 40;  // the 8-point window fills at tick 9 and then slides
  const Record record = RunGp(script, params, kTicks);

  ReferenceWindow window{{}, {}, params.window_size};
  const double kappa = params.prediction_smoothing;
  Eigen::VectorXd psi = Eigen::VectorXd::Zero(kJoints);
  int predicting_ticks = 0;
  double largest_mean = 0.0;
  for (int k = 0; k < kTicks; ++k) {
    // Output at tick k: the model holds the points of the updates at ticks < k.
    ASSERT_EQ(record.window_count[k], window.count()) << "tick " << k;
    if (window.count() >= params.min_points) {
      ++predicting_ticks;
      for (int j = 0; j < kJoints; ++j) {
        const double mean = window.PosteriorMean(Query(script, k), j, params.initial);
        largest_mean = std::max(largest_mean, std::abs(mean));
        psi[j] = (1.0 - kappa) * psi[j] + kappa * mean;
      }
    } else {
      psi *= (1.0 - kappa);
    }
    EXPECT_LT((record.psi[k] - psi).cwiseAbs().maxCoeff(), 1e-9) << "tick " << k;
    window.Update(script, k);
  }
  EXPECT_EQ(predicting_ticks, kTicks - 6);  // min_points = 5 points from tick 6 on
  EXPECT_GT(largest_mean, 0.1);             // the comparison is not between zeros
  // (c) the window slides: the count saturates at N.
  EXPECT_EQ(record.final_window_count, params.window_size);
  EXPECT_EQ(window.ingested, kTicks - 1);
  // gradient_steps = 0: the hyperparameters stay at `initial`, and no update is counted.
  for (int j = 0; j < kJoints; ++j) ExpectSameTheta(record.final_theta[j], params.initial);
  EXPECT_EQ(record.accepted_updates + record.rejected_updates, 0);
  EXPECT_EQ(record.rejected_samples, 0);
}

TEST(GaussianProcessErrorModelTest, NonFiniteAccelerationIsRejectedAndNotIngested) {
  const GaussianProcessErrorModel::Params params = SmallWindow();
  Script script;
  script.nan_actual_ticks = {4, 12};  // one while the window fills, one while it slides
  constexpr int kTicks = 30;
  const Record record = RunGp(script, params, kTicks);
  // The updates at ticks 4 and 12 add nothing: the counts shown at ticks 5 and 13 did not grow.
  EXPECT_EQ(record.window_count[5], record.window_count[4]);
  EXPECT_EQ(record.window_count[4], 3);
  EXPECT_EQ(record.window_count[13], record.window_count[12]);
  EXPECT_EQ(record.rejected_samples, 2);

  EXPECT_EQ(ExpectSmoothedPosteriorMeans(record, script, params, kTicks), kTicks - 1 - 2);
}

TEST(GaussianProcessErrorModelTest, AnUntrustedTickAddsNoPointAndPredictionGoesOn) {
  GaussianProcessErrorModel::Params params = SmallWindow();
  params.reads_sample_trusted = true;
  Script script;
  script.untrusted_ticks = {4, 12, 13};  // one while the window fills, two while it slides
  constexpr int kTicks = 30;
  const Record record = RunGp(script, params, kTicks);
  EXPECT_EQ(record.window_count[5], record.window_count[4]);  // the update at tick 4 added nothing
  EXPECT_EQ(record.window_count[4], 3);
  EXPECT_EQ(record.untrusted_samples, 3);  // once per tick
  EXPECT_EQ(record.rejected_samples, 0);

  // Reference: the dense posterior of the window of the trusted ticks' points (the 1e4 bursts of the
  // untrusted ticks would move it far).
  EXPECT_EQ(ExpectSmoothedPosteriorMeans(record, script, params, kTicks), kTicks - 1 - 3);
}

TEST(GaussianProcessErrorModelTest, AnUntrustedTickIsBitIdenticalToASampleNeverIngested) {
  // With hyperparameter steps: an untrusted tick neither slides the window nor steps theta, exactly as a
  // non-finite sample (rejected, never ingested) at the same tick.
  GaussianProcessErrorModel::Params params = SmallWindow();
  params.hyperparameters.gradient_steps = 2;
  params.reads_sample_trusted = true;
  Script untrusted;
  untrusted.untrusted_ticks = {6, 15, 16, 22};
  Script rejected;
  rejected.nan_actual_ticks = untrusted.untrusted_ticks;
  constexpr int kTicks = 40;
  const Record a = RunGp(untrusted, params, kTicks);
  const Record b = RunGp(rejected, params, kTicks);
  EXPECT_EQ(a.untrusted_samples, 4);
  EXPECT_EQ(a.rejected_samples, 0);
  EXPECT_EQ(b.untrusted_samples, 0);
  EXPECT_EQ(b.rejected_samples, 4);
  for (int k = 0; k < kTicks; ++k) {
    EXPECT_EQ(a.psi[k], b.psi[k]) << "tick " << k;
    EXPECT_EQ(a.window_count[k], b.window_count[k]) << "tick " << k;
    for (int j = 0; j < kJoints; ++j) ExpectSameTheta(a.theta[k][j], b.theta[k][j]);
  }
  EXPECT_EQ(a.accepted_updates, b.accepted_updates);
  EXPECT_EQ(a.rejected_updates, b.rejected_updates);
  EXPECT_GT(a.accepted_updates + a.rejected_updates, 0);  // steps were taken on the trusted ticks
  EXPECT_EQ(a.accepted_updates + a.rejected_updates, 2 * (kTicks - 1 - 4 - 1));  // per joint, from 2 points on
  // Without the option there is no such input, and nothing is counted.
  EXPECT_EQ(RunGp(Script{}, SmallWindow(), 10).untrusted_samples, 0);
}

TEST(GaussianProcessErrorModelTest, TheTrustInputIsDeclaredOnlyWhenAskedFor) {
  auto model = std::make_shared<DiagonalInertiaModel>(kInertia);
  const GaussianProcessErrorModel plain(model, SmallWindow(), kDt);
  EXPECT_EQ(plain.num_inputs(), 5);
  GaussianProcessErrorModel::Params params = SmallWindow();
  params.reads_sample_trusted = true;
  const GaussianProcessErrorModel trusting(model, params, kDt);
  ASSERT_EQ(trusting.num_inputs(), 6);
  EXPECT_EQ(trusting.input_name(5), "sample_trusted");
  EXPECT_EQ(trusting.output_dependencies(0), (std::vector<int>{0, 1, 2}));  // psi does not read it
}

TEST(GaussianProcessErrorModelTest, HyperparameterUpdatesStayInBoundsAndAreCounted) {
  GaussianProcessErrorModel::Params params = SmallWindow();
  params.hyperparameters.gradient_steps = 2;
  params.hyperparameters.smoothing = 0.5;
  params.hyperparameters.lower = GpHyperparameters{0.2, 1.0, 0.6};
  params.hyperparameters.upper = GpHyperparameters{0.5, 2.0, 1.2};
  Script script;
  script.nan_actual_ticks = {15};
  constexpr int kTicks = 40;
  const Record record = RunGp(script, params, kTicks);

  const auto& lo = params.hyperparameters.lower;
  const auto& hi = params.hyperparameters.upper;
  bool changed = false;
  ReferenceWindow window{{}, {}, params.window_size};
  const double kappa = params.prediction_smoothing;
  for (int k = 0; k < kTicks; ++k) {
    for (int j = 0; j < kJoints; ++j) {
      const GpHyperparameters& theta = record.theta[k][j];
      EXPECT_TRUE(theta.noise_std >= lo.noise_std && theta.noise_std <= hi.noise_std) << theta.noise_std;
      EXPECT_TRUE(theta.signal_std >= lo.signal_std && theta.signal_std <= hi.signal_std) << theta.signal_std;
      EXPECT_TRUE(theta.length_scale >= lo.length_scale && theta.length_scale <= hi.length_scale) << theta.length_scale;
      changed = changed || theta.noise_std != params.initial.noise_std ||
                theta.signal_std != params.initial.signal_std || theta.length_scale != params.initial.length_scale;
      // The prediction uses the fit at the hyperparameters currently held.
      if (k > 0 && window.count() >= params.min_points) {
        const double expected =
            (1.0 - kappa) * record.psi[k - 1][j] + kappa * window.PosteriorMean(Query(script, k), j, theta);
        EXPECT_NEAR(record.psi[k][j], expected, 1e-9) << "tick " << k << " joint " << j;
      }
    }
    window.Update(script, k);
  }
  EXPECT_TRUE(changed) << "no hyperparameter update was ever accepted";
  EXPECT_GT(record.accepted_updates, 0);
  // One update per joint for every ingested point that left >= 2 points in the window.
  EXPECT_EQ(window.fits, kTicks - 1 - 1 - 1);
  EXPECT_EQ(record.accepted_updates + record.rejected_updates, static_cast<std::int64_t>(kJoints) * window.fits);
  EXPECT_EQ(record.rejected_samples, 1);
}

TEST(GaussianProcessErrorModelTest, SingularWindowsAreJitteredAndTheirComparisonsCounted) {
  // Every point has the same input and its own target, at (sigma_y, sigma_f) = (1e-4, 1e3): K is numerically
  // singular, so every fit is jittered, and a step that changes sigma_f or sigma_y changes the jitter
  // (1e-10 trace(K) / n), so its likelihoods are compared at the larger one and counted.
  GaussianProcessErrorModel::Params params = SmallWindow();
  params.hyperparameters.gradient_steps = 1;
  params.hyperparameters.smoothing = 0.5;
  params.hyperparameters.lower.noise_std = 1e-4;
  params.initial = GpHyperparameters{1e-4, 1e3, 1.0};
  Script script;
  script.constant_inputs = true;
  constexpr int kTicks = 30;
  const Record record = RunGp(script, params, kTicks);
  const std::int64_t steps = record.accepted_updates + record.rejected_updates;
  EXPECT_EQ(steps, static_cast<std::int64_t>(kJoints) * (kTicks - 2));  // every update from the second point on
  EXPECT_GT(record.jitter, 0);
  EXPECT_GT(record.jitter_matched, 0);
  EXPECT_LE(record.jitter_matched, steps);
  for (const Eigen::VectorXd& psi : record.psi) EXPECT_TRUE(psi.allFinite());
}

TEST(GaussianProcessErrorModelTest, FlagsAndCountersAreNamedStatesOfOneValue) {
  GaussianProcessErrorModel::Params params;
  const GaussianProcessErrorModel gp(std::make_shared<DiagonalInertiaModel>(kInertia), params, kDt);
  std::map<std::string, int> sizes;
  for (int i = 0; i < gp.num_discrete_states(); ++i) {
    sizes[gp.discrete_state_name(i)] = static_cast<int>(gp.default_discrete_state(i).size());
  }
  for (const char* name :
       {"window_count", "window_next_slot", "has_previous_tick", "rejected_samples", "jitter_recoveries",
        "accepted_hyperparameter_updates", "rejected_hyperparameter_updates", "jitter_matched_comparisons"}) {
    ASSERT_EQ(sizes.count(name), 1u) << name;
    EXPECT_EQ(sizes[name], 1) << name;
  }
  EXPECT_EQ(sizes["previous_q"], 2);
  EXPECT_EQ(sizes["previous_tau"], 2);
}

TEST(GaussianProcessErrorModelTest, PsiDoesNotReadTauOfTheSameTick) {
  const GaussianProcessErrorModel::Params params = SmallWindow();
  const GaussianProcessErrorModel gp(std::make_shared<DiagonalInertiaModel>(kInertia), params, kDt);
  ASSERT_EQ(gp.input_name(4), "tau");
  EXPECT_EQ(gp.output_dependencies(0), (std::vector<int>{0, 1, 2}));

  // Changing tau at tick 20 only changes psi from tick 22 on: that point enters the window at the update
  // of tick 21, and the output of tick k predicts with the model of the update at tick k-1.
  Script base, perturbed;
  perturbed.perturbed_tau_tick = 20;
  const Record a = RunGp(base, params, 30);
  const Record b = RunGp(perturbed, params, 30);
  for (int k = 0; k <= 21; ++k) EXPECT_EQ(a.psi[k], b.psi[k]) << "tick " << k;
  for (int k = 22; k < 30; ++k) EXPECT_NE(a.psi[k], b.psi[k]) << "tick " << k;
}

TEST(GaussianProcessErrorModelTest, TorqueLoopThroughPsiIsNoAlgebraicLoop) {
  auto model = std::make_shared<DiagonalInertiaModel>(kInertia);
  DiagramBuilder builder;
  auto& source = builder.Add<ScriptSource>("script", Script{});
  auto& gp = builder.Add<GaussianProcessErrorModel>("gp", model, SmallWindow(), kDt);
  auto& torque = builder.Add<Adder>("torque", 2, kJoints);
  for (const char* port : {"q", "qdot", "qdd_desired", "qdd_actual"})
    builder.Connect(source.output(port), gp.input(port));
  builder.Connect(source.output("tau"), torque.input("u0"));
  builder.Connect(gp.output("psi"), torque.input("u1"));
  builder.Connect(torque.output("sum"), gp.input("tau"));
  const Diagram diagram = builder.Build();
  Simulator simulator(diagram);
  simulator.Initialize();
  for (int k = 0; k < 20; ++k) simulator.Step();
  EXPECT_EQ(gp.WindowCount(simulator.context()), 8);
  EXPECT_TRUE(simulator.context().output(torque.output("sum")).allFinite());
}

// ---- The optimised tick against a straightforward reference, 7 joints (D = 21) ----

constexpr int kArmJoints = 7;

/// Random smooth signals (random frequencies and phases) plus white noise, joints x ticks.
struct ArmSignals {
  Eigen::MatrixXd q, qdot, qdd_desired, qdd_actual, tau;
};

ArmSignals MakeArmSignals(int ticks, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> frequency(0.05, 0.3), phase(0.0, 6.28);
  std::normal_distribution<double> noise(0.0, 1.0);
  const auto smooth = [&](double amplitude, double noise_std) {
    Eigen::MatrixXd m(kArmJoints, ticks);
    for (int j = 0; j < kArmJoints; ++j) {
      const double w1 = frequency(rng), w2 = frequency(rng), p1 = phase(rng), p2 = phase(rng);
      for (int k = 0; k < ticks; ++k) {
        m(j, k) = amplitude * (std::sin(w1 * k + p1) + 0.5 * std::sin(w2 * k + p2)) + noise_std * noise(rng);
      }
    }
    return m;
  };
  ArmSignals x;
  x.q = smooth(0.5, 0.01);
  x.qdot = smooth(0.4, 0.01);
  x.qdd_desired = smooth(0.3, 0.0);
  x.qdd_actual = smooth(0.3, 0.05);
  x.tau = smooth(1.0, 0.05);
  return x;
}

/// Outputs column `tick` of the signals.
class ArmSource final : public Block {
 public:
  explicit ArmSource(ArmSignals signals) : signals_(std::move(signals)) {
    Declare("q", &ArmSignals::q);
    Declare("qdot", &ArmSignals::qdot);
    Declare("qdd_desired", &ArmSignals::qdd_desired);
    Declare("qdd_actual", &ArmSignals::qdd_actual);
    Declare("tau", &ArmSignals::tau);
  }

 private:
  void Declare(const std::string& name, Eigen::MatrixXd ArmSignals::*table) {
    DeclareOutputPort(
        name, kArmJoints,
        [this, table](const BlockContext& c, VectorView out) { out = (signals_.*table).col(c.tick()); },
        DependsOn::Nothing());
  }
  ArmSignals signals_;
};

using ::idlearn::testing::ReferenceGpErrorModel;

std::shared_ptr<const InverseDynamicsModel> ArmModel() {
  Eigen::VectorXd inertia(kArmJoints);
  inertia << 2.5, 1.5, 1.2, 0.8, 0.5, 0.3, 0.2;
  return std::make_shared<DiagonalInertiaModel>(inertia);
}

GaussianProcessErrorModel::Params ArmParams(int window, int gradient_steps, double step_size) {
  GaussianProcessErrorModel::Params params;
  params.window_size = window;
  params.min_points = window;
  params.prediction_smoothing = 0.3;
  params.hyperparameters.smoothing = 0.5;
  params.hyperparameters.gradient_steps = gradient_steps;
  params.hyperparameters.step_size = step_size;
  params.hyperparameters.lower.noise_std = 1e-2;
  params.initial = GpHyperparameters{0.3, 1.5, 1.0};
  return params;
}

/// |actual - expected| <= 1e-9 max(|expected|, scale): relative, or relative to the signal's scale near 0.
::testing::AssertionResult Agrees(double actual, double expected, double scale = 0.0) {
  if (std::abs(actual - expected) <= 1e-9 * std::max(std::abs(expected), scale)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << actual << " vs reference " << expected << " (relative difference "
                                       << std::abs(actual - expected) / std::abs(expected) << ")";
}

/// Runs the block in a diagram and the reference side by side on the same random signals; every tick's
/// psi and every joint's hyperparameters agree to 1e-9, and so do the accepted/rejected counts. At tick
/// `restore_tick` (if >= 0) the block's state is set back to a copy taken at restore_tick / 2, and both
/// continue from there (the block's workspace caches must notice).
void ExpectBlockMatchesReference(const GaussianProcessErrorModel::Params& params, int ticks, unsigned seed,
                                 bool expect_rejections = false, int restore_tick = -1) {
  const ArmSignals x = MakeArmSignals(ticks, seed);
  DiagramBuilder builder;
  auto& source = builder.Add<ArmSource>("signals", x);
  auto& gp = builder.Add<GaussianProcessErrorModel>("gp", ArmModel(), params, kDt);
  for (const char* port : {"q", "qdot", "qdd_desired", "qdd_actual", "tau"}) {
    builder.Connect(source.output(port), gp.input(port));
  }
  if (params.reads_sample_trusted) builder.Connect(source.output("sample_trusted"), gp.input("sample_trusted"));
  const Diagram diagram = builder.Build();
  std::unique_ptr<Context> context = diagram.CreateContext();
  ReferenceGpErrorModel reference(ArmModel(), params);
  std::vector<Eigen::VectorXd> saved_state;
  std::unique_ptr<ReferenceGpErrorModel> saved_reference;
  for (int k = 0; k < ticks; ++k) {
    if (restore_tick >= 0 && k == restore_tick / 2) {
      for (int i = 0; i < gp.num_discrete_states(); ++i) {
        saved_state.push_back(context->discrete_state(gp, DiscreteStateIndex{i}));
      }
      saved_reference = std::make_unique<ReferenceGpErrorModel>(reference);
    }
    if (k == restore_tick) {
      for (int i = 0; i < gp.num_discrete_states(); ++i) {
        context->SetDiscreteState(gp, DiscreteStateIndex{i}, saved_state[i]);
      }
      reference = *saved_reference;
    }
    const int c = restore_tick >= 0 && k >= restore_tick ? k - restore_tick + restore_tick / 2 : k;
    context->SetTick(c, c * kDt);
    diagram.EvaluateOutputs(*context);
    const Eigen::VectorXd expected =
        reference.Tick(x.q.col(c), x.qdot.col(c), x.qdd_desired.col(c), x.qdd_actual.col(c), x.tau.col(c));
    const ConstVectorView psi = context->output(gp.output("psi"));
    // psi relative to the torques' scale (1 N m): a psi crossing 0 has no relative accuracy of its own.
    for (int j = 0; j < kArmJoints; ++j) {
      ASSERT_TRUE(Agrees(psi[j], expected[j], 1.0)) << "tick " << k << " joint " << j;
    }
    diagram.ApplyDiscreteUpdates(*context);
    for (int j = 0; j < kArmJoints; ++j) {
      const GpHyperparameters a = gp.Hyperparameters(*context, j), b = reference.theta(j);
      ASSERT_TRUE(Agrees(a.noise_std, b.noise_std)) << "tick " << k << " joint " << j;
      ASSERT_TRUE(Agrees(a.signal_std, b.signal_std)) << "tick " << k << " joint " << j;
      ASSERT_TRUE(Agrees(a.length_scale, b.length_scale)) << "tick " << k << " joint " << j;
    }
    ASSERT_EQ(reference.failed_fits(), 0) << "tick " << k << ": the reference has no jitter fallback";
    ASSERT_EQ(gp.AcceptedUpdates(*context), reference.accepted()) << "tick " << k;
    ASSERT_EQ(gp.RejectedUpdates(*context), reference.rejected()) << "tick " << k;
  }
  EXPECT_EQ(gp.JitterRecoveries(*context), 0);
  EXPECT_EQ(gp.JitterMatchedComparisons(*context), 0);
  EXPECT_GT(reference.accepted(), 0);
  if (expect_rejections) {
    EXPECT_GT(reference.rejected(), 0);
  }
}

TEST(GaussianProcessErrorModelTest, SevenJointTickMatchesDenseReferenceAtN50) {
  ExpectBlockMatchesReference(ArmParams(50, 1, 1.0), 200, 11);
}

TEST(GaussianProcessErrorModelTest, SevenJointTickMatchesDenseReferenceWithRejectionsAndTwoSteps) {
  // Two gradient steps refit in between and overshoot often: rejected candidates, after which the fit at
  // theta_s is restored and reused by the next tick. (A very long step, 15 and more, makes the
  // hyperparameter map expansive, so that any rounding difference grows: not a test of rounding.)
  ExpectBlockMatchesReference(ArmParams(20, 2, 1.0), 120, 13, /*expect_rejections=*/true);
  ExpectBlockMatchesReference(ArmParams(20, 2, 1.0), 120, 15, /*expect_rejections=*/true);
  ExpectBlockMatchesReference(ArmParams(50, 2, 1.0), 120, 16);
}

GaussianProcessErrorModel::Params Amortised(GaussianProcessErrorModel::Params params, int period) {
  params.hyperparameter_period_ticks = period;
  return params;
}

TEST(GaussianProcessErrorModelTest, AmortisedModeMatchesDenseReference) {
  // Joint j steps at the updates u with u mod k == j mod k; in between its fit is updated in O(N^2) for the
  // slid window. Period 3 < 7 joints (several joints step per tick), period 10 > 7 (ticks without steps),
  // and long enough (400 ticks at N = 20) for fits to chain past capacity() updates.
  ExpectBlockMatchesReference(Amortised(ArmParams(50, 1, 1.0), 3), 200, 11);
  ExpectBlockMatchesReference(Amortised(ArmParams(20, 2, 1.0), 10), 400, 13, /*expect_rejections=*/true);
}

/// The block in a diagram fed by recorded arm signals, ticked by hand (outputs, then the update).
class ArmSignalRun {
 public:
  ArmSignalRun(const ArmSignals& signals, const GaussianProcessErrorModel::Params& params) {
    DiagramBuilder builder;
    auto& source = builder.Add<ArmSource>("signals", signals);
    gp_ = &builder.Add<GaussianProcessErrorModel>("gp", ArmModel(), params, kDt);
    for (const char* port : {"q", "qdot", "qdd_desired", "qdd_actual", "tau"}) {
      builder.Connect(source.output(port), gp_->input(port));
    }
    diagram_ = std::make_unique<Diagram>(builder.Build());
    context_ = diagram_->CreateContext();
  }
  /// Ticks 0 .. ticks-1; appends each tick's output psi to `psi` if given.
  void Run(int ticks, std::vector<Eigen::VectorXd>* psi = nullptr) {
    for (int k = 0; k < ticks; ++k) {
      context_->SetTick(k, k * kDt);
      diagram_->EvaluateOutputs(*context_);
      if (psi != nullptr) psi->push_back(context_->output(gp_->output("psi")));
      diagram_->ApplyDiscreteUpdates(*context_);
    }
  }
  const GaussianProcessErrorModel& gp() const { return *gp_; }
  const Context& context() const { return *context_; }

 private:
  GaussianProcessErrorModel* gp_ = nullptr;
  std::unique_ptr<Diagram> diagram_;
  std::unique_ptr<Context> context_;
};

TEST(GaussianProcessErrorModelTest, WorkerThreadsGiveTheSameResultsAsOneThread) {
  auto threaded = ArmParams(50, 1, 1.0);
  threaded.worker_threads = 2;
  ExpectBlockMatchesReference(threaded, 150, 11);
  ExpectBlockMatchesReference(Amortised(threaded, 3), 150, 12);
  // Bit for bit: each joint's fit is the same computation on whichever thread runs it.
  const int ticks = 120;
  const ArmSignals x = MakeArmSignals(ticks, 19);
  std::vector<Eigen::VectorXd> psi[2];
  for (int threads : {1, 3}) {
    auto params = ArmParams(40, 1, 1.0);
    params.worker_threads = threads;
    ArmSignalRun run(x, params);
    run.Run(ticks, &psi[threads == 1 ? 0 : 1]);
  }
  for (int k = 0; k < ticks; ++k) ASSERT_EQ(psi[0][k], psi[1][k]) << "tick " << k;
  EXPECT_NE(psi[0].back(), Eigen::VectorXd::Zero(kArmJoints));
}

TEST(GaussianProcessErrorModelTest, AmortisedModeStepsEachJointOncePerPeriod) {
  const int period = 4, ticks = 121;
  ArmSignalRun run(MakeArmSignals(ticks, 17), Amortised(ArmParams(20, 1, 1.0), period));
  run.Run(ticks);
  const GaussianProcessErrorModel& gp = run.gp();
  const Context& context = run.context();
  // The first tick stores its inputs, the second ingests a point (one in the window: no fit); every later
  // tick is an update u = 0, 1, ..., and joint j steps at the u with u mod 4 == j mod 4.
  const std::int64_t updates = ticks - 2;
  std::int64_t steps = 0;
  for (int j = 0; j < kArmJoints; ++j) {
    for (std::int64_t u = 0; u < updates; ++u) steps += (u % period == j % period) ? 1 : 0;
  }
  EXPECT_EQ(gp.AcceptedUpdates(context) + gp.RejectedUpdates(context), steps);
  EXPECT_LT(steps, updates * kArmJoints / 3);
}

TEST(GaussianProcessErrorModelTest, StateSetFromOutsideIsFollowedNotTheCachedWindow) {
  ExpectBlockMatchesReference(ArmParams(20, 1, 1.0), 120, 14, /*expect_rejections=*/false, /*restore_tick=*/80);
}

/// psi and every joint's hyperparameters of `params` over the arm signals `x`, tick by tick, run with `model`.
struct ArmRecord {
  std::vector<Eigen::VectorXd> psi;
  std::vector<std::vector<GpHyperparameters>> theta;
  std::int64_t accepted = 0, rejected = 0;
};

ArmRecord RunArm(const ArmSignals& x, std::shared_ptr<const InverseDynamicsModel> model,
                 const GaussianProcessErrorModel::Params& params, int ticks) {
  DiagramBuilder builder;
  auto& source = builder.Add<ArmSource>("signals", x);
  auto& gp = builder.Add<GaussianProcessErrorModel>("gp", std::move(model), params, kDt);
  for (const char* port : {"q", "qdot", "qdd_desired", "qdd_actual", "tau"}) {
    builder.Connect(source.output(port), gp.input(port));
  }
  const Diagram diagram = builder.Build();
  std::unique_ptr<Context> context = diagram.CreateContext();
  ArmRecord record;
  for (int k = 0; k < ticks; ++k) {
    context->SetTick(k, k * kDt);
    diagram.EvaluateOutputs(*context);
    record.psi.push_back(context->output(gp.output("psi")));
    diagram.ApplyDiscreteUpdates(*context);
    record.theta.emplace_back();
    for (int j = 0; j < kArmJoints; ++j) record.theta.back().push_back(gp.Hyperparameters(*context, j));
  }
  record.accepted = gp.AcceptedUpdates(*context);
  record.rejected = gp.RejectedUpdates(*context);
  return record;
}

TEST(GaussianProcessErrorModelTest, InputWeightsEqualInputsScaledByHand) {
  // Weights (a, b, c) against the unweighted block fed a q, b qdot, c qdd_desired and c qdd_actual, with
  // the model's inertia divided by c so that its torque, hence every target, is the same: c = 1/4 is a
  // power of two, so (4 m) (qdd / 4) == m qdd exactly and the two runs must agree to the bit, through the
  // hyperparameter steps (accepted and rejected) and the sliding window.
  constexpr int kTicks = 120;
  const ArmSignals x = MakeArmSignals(kTicks, 21);
  const double a = 0.3, b = 2.5, c = 0.25;
  GaussianProcessErrorModel::Params weighted = ArmParams(20, 2, 1.0);
  weighted.input_weights = {a, b, c};
  ArmSignals scaled = x;
  scaled.q *= a;
  scaled.qdot *= b;
  scaled.qdd_desired *= c;
  scaled.qdd_actual *= c;
  Eigen::VectorXd inertia(kArmJoints);
  inertia << 2.5, 1.5, 1.2, 0.8, 0.5, 0.3, 0.2;
  const ArmRecord by_weights = RunArm(x, ArmModel(), weighted, kTicks);
  const ArmRecord by_hand =
      RunArm(scaled, std::make_shared<DiagonalInertiaModel>(inertia / c), ArmParams(20, 2, 1.0), kTicks);
  const ArmRecord unweighted = RunArm(x, ArmModel(), ArmParams(20, 2, 1.0), kTicks);
  for (int k = 0; k < kTicks; ++k) {
    ASSERT_EQ(by_weights.psi[k], by_hand.psi[k]) << "tick " << k;
    for (int j = 0; j < kArmJoints; ++j) ExpectSameTheta(by_weights.theta[k][j], by_hand.theta[k][j]);
  }
  EXPECT_EQ(by_weights.accepted, by_hand.accepted);
  EXPECT_EQ(by_weights.rejected, by_hand.rejected);
  EXPECT_GT(by_weights.accepted, 0);
  EXPECT_NE(by_weights.psi.back(), unweighted.psi.back());  // the weights do change the GP
  EXPECT_GT(by_weights.psi.back().cwiseAbs().maxCoeff(), 0.01);
}

TEST(GaussianProcessErrorModelTest, DesiredAccelerationTargetIsThePapersGpFedThePreviousDesiredAcceleration) {
  // Target::kDesiredAcceleration pairs tick k-1's torque with its desired acceleration. The paper's block
  // reads "qdd_actual" at tick k as tick k-1's acceleration, so feeding it qdd_desired delayed by one tick
  // must give the same GP to the bit; the measured accelerations themselves (NaN here) are then not read.
  constexpr int kTicks = 100;
  const ArmSignals x = MakeArmSignals(kTicks, 24);
  ArmSignals delayed = x;
  delayed.qdd_actual.col(0).setZero();  // not read: there is no previous tick
  delayed.qdd_actual.rightCols(kTicks - 1) = x.qdd_desired.leftCols(kTicks - 1);
  ArmSignals unmeasured = x;
  unmeasured.qdd_actual.setConstant(std::numeric_limits<double>::quiet_NaN());
  GaussianProcessErrorModel::Params desired = ArmParams(20, 2, 1.0);
  desired.target = GaussianProcessErrorModel::Target::kDesiredAcceleration;
  const ArmRecord by_target = RunArm(unmeasured, ArmModel(), desired, kTicks);
  const ArmRecord by_delay = RunArm(delayed, ArmModel(), ArmParams(20, 2, 1.0), kTicks);
  const ArmRecord measured = RunArm(x, ArmModel(), ArmParams(20, 2, 1.0), kTicks);
  for (int k = 0; k < kTicks; ++k) {
    ASSERT_EQ(by_target.psi[k], by_delay.psi[k]) << "tick " << k;
    for (int j = 0; j < kArmJoints; ++j) ExpectSameTheta(by_target.theta[k][j], by_delay.theta[k][j]);
  }
  EXPECT_EQ(by_target.accepted, by_delay.accepted);
  EXPECT_GT(by_target.accepted, 0);
  EXPECT_NE(by_target.psi.back(), measured.psi.back());  // the target does change the GP
  EXPECT_GT(by_target.psi.back().cwiseAbs().maxCoeff(), 0.01);
}

TEST(GaussianProcessErrorModelTest, PerJointNoiseFloorsGiveEachJointTheGpOfItsOwnFloor) {
  // Each joint's GP is its own problem on the shared window: joint k of the block with per-joint floors
  // must be, to the bit, joint k of a block whose single floor is that joint's (0 = the common one).
  constexpr int kTicks = 120;
  const ArmSignals x = MakeArmSignals(kTicks, 25);
  GaussianProcessErrorModel::Params floored = ArmParams(20, 2, 1.0);
  Eigen::VectorXd floors(kArmJoints);
  floors << 0.2, 0.0, 0.22, 0.0, 0.0, 0.0, 0.25;
  floored.noise_floor_per_joint = floors;
  const ArmRecord by_joint = RunArm(x, ArmModel(), floored, kTicks);
  const ArmRecord common = RunArm(x, ArmModel(), ArmParams(20, 2, 1.0), kTicks);
  for (double floor : {0.2, 0.22, 0.25}) {
    GaussianProcessErrorModel::Params single = ArmParams(20, 2, 1.0);
    single.hyperparameters.lower.noise_std = floor;
    const ArmRecord one_floor = RunArm(x, ArmModel(), single, kTicks);
    for (int j = 0; j < kArmJoints; ++j) {
      if (floors[j] != floor) continue;
      double lowest = floor * 10.0;
      for (int k = 0; k < kTicks; ++k) {
        ASSERT_EQ(by_joint.psi[k][j], one_floor.psi[k][j]) << "joint " << j << ", tick " << k;
        ExpectSameTheta(by_joint.theta[k][j], one_floor.theta[k][j]);
        ASSERT_GE(by_joint.theta[k][j].noise_std, floor);
        lowest = std::min(lowest, by_joint.theta[k][j].noise_std);
      }
      // Without the floor this joint's sigma_y falls to about 0.03: the floor must be what holds it up.
      EXPECT_LT(lowest, 1.1 * floor) << "joint " << j << ": the floor " << floor << " never binds";
      EXPECT_NE(by_joint.psi.back()[j], common.psi.back()[j]);
    }
  }
  for (int j : {1, 3, 4, 5}) {  // entries 0 keep the common floor
    for (int k = 0; k < kTicks; ++k) ASSERT_EQ(by_joint.psi[k][j], common.psi[k][j]) << "joint " << j << ", tick " << k;
  }
  GaussianProcessErrorModel::Params bad = ArmParams(20, 2, 1.0);
  bad.noise_floor_per_joint = Eigen::VectorXd::Constant(3, 0.1);
  EXPECT_TRUE(testing::ThrowsWithMessage<std::invalid_argument>(
      [&] { GaussianProcessErrorModel(ArmModel(), bad, kDt); }, {"noise_floor_per_joint", "one entry per joint", "7"}));
  bad.noise_floor_per_joint = Eigen::VectorXd::Constant(kArmJoints, 0.5);  // above the initial sigma_y 0.3
  EXPECT_TRUE(testing::ThrowsWithMessage<std::invalid_argument>(
      [&] { GaussianProcessErrorModel(ArmModel(), bad, kDt); }, {"noise_floor_per_joint[0]", "initial"}));
  bad.noise_floor_per_joint[2] = -1.0;
  bad.noise_floor_per_joint[0] = 0.1;
  bad.noise_floor_per_joint[1] = 0.1;
  EXPECT_TRUE(testing::ThrowsWithMessage<std::invalid_argument>(
      [&] { GaussianProcessErrorModel(ArmModel(), bad, kDt); }, {"noise_floor_per_joint[2]", ">= 0"}));
}

TEST(GaussianProcessErrorModelTest, WeightedTicksAllocateNothing) {
  constexpr int kWarmUp = 30, kTicks = 50;  // the 20-point window is full and predicting before counting
  GaussianProcessErrorModel::Params params = ArmParams(20, 1, 1.0);
  params.input_weights = {3.0, 1.0, 0.3};
  DiagramBuilder builder;
  auto& source = builder.Add<ArmSource>("signals", MakeArmSignals(kWarmUp + kTicks + 1, 23));
  auto& gp = builder.Add<GaussianProcessErrorModel>("gp", ArmModel(), params, kDt);
  for (const char* port : {"q", "qdot", "qdd_desired", "qdd_actual", "tau"}) {
    builder.Connect(source.output(port), gp.input(port));
  }
  const Diagram diagram = builder.Build();
  Simulator simulator(diagram);
  simulator.Initialize();
  for (int k = 0; k < kWarmUp; ++k) simulator.Step();
  std::int64_t allocations = 0;
  {
    idlearn::testing::ScopedAllocationCounter counter;
    for (int k = 0; k < kTicks; ++k) simulator.Step();
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(gp.WindowCount(simulator.context()), params.window_size);
}

TEST(GaussianProcessErrorModelTest, UnitInputWeightsAreThePapersGpBitForBit) {
  constexpr int kTicks = 80;
  const ArmSignals x = MakeArmSignals(kTicks, 22);
  GaussianProcessErrorModel::Params ones = ArmParams(20, 1, 1.0);
  ones.input_weights = {1.0, 1.0, 1.0};
  const ArmRecord a = RunArm(x, ArmModel(), ones, kTicks);
  const ArmRecord b = RunArm(x, ArmModel(), ArmParams(20, 1, 1.0), kTicks);
  for (int k = 0; k < kTicks; ++k) {
    ASSERT_EQ(a.psi[k], b.psi[k]) << "tick " << k;
    for (int j = 0; j < kArmJoints; ++j) ExpectSameTheta(a.theta[k][j], b.theta[k][j]);
  }
}

/// Passes if constructing the block with `params` throws std::invalid_argument mentioning `parts`.
::testing::AssertionResult Rejects(
    const GaussianProcessErrorModel::Params& params, std::initializer_list<::idlearn::testing::MessagePart> parts,
    std::shared_ptr<const InverseDynamicsModel> model = std::make_shared<DiagonalInertiaModel>(kInertia)) {
  return ::idlearn::testing::ThrowsWithMessage<std::invalid_argument>(
      [&] { GaussianProcessErrorModel gp(model, params, kDt); }, parts);
}

TEST(GaussianProcessErrorModelTest, ConstructorErrorsNameTheParameterAndRange) {
  auto params = SmallWindow();
  params.window_size = 1;
  params.min_points = 1;
  EXPECT_TRUE(Rejects(params, {"window_size", ">= 2"}));
  for (int period : {0, GaussianProcessErrorModel::kMaxHyperparameterPeriodTicks + 1}) {
    auto amortised = SmallWindow();
    amortised.hyperparameter_period_ticks = period;
    EXPECT_TRUE(Rejects(amortised, {"hyperparameter_period_ticks", "[1, 1000000]", std::to_string(period)}));
  }
  for (int threads : {0, 65}) {
    auto pooled = SmallWindow();
    pooled.worker_threads = threads;
    EXPECT_TRUE(Rejects(pooled, {"worker_threads", "[1, 64]", std::to_string(threads)}));
  }
  params = SmallWindow();
  params.min_points = 9;
  EXPECT_TRUE(Rejects(params, {"min_points", "[2, window_size=8]"}));
  params.min_points = 1;
  EXPECT_TRUE(Rejects(params, {"min_points"}));
  params = SmallWindow();
  params.prediction_smoothing = 0.0;
  EXPECT_TRUE(Rejects(params, {"kappa", "(0, 1]"}));
  params.prediction_smoothing = 1.5;
  EXPECT_TRUE(Rejects(params, {"kappa", "(0, 1]"}));
  params = SmallWindow();
  params.hyperparameters.smoothing = 0.0;
  EXPECT_TRUE(Rejects(params, {"smoothing", "(0, 1]"}));
  params = SmallWindow();
  params.initial.length_scale = 1e4;
  EXPECT_TRUE(Rejects(params, {"initial", "bounds"}));
  EXPECT_TRUE(Rejects(SmallWindow(), {"model"}, nullptr));
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (double bad : {0.0, -1.0, 2e6, nan, inf}) {
    params = SmallWindow();
    params.input_weights.q = bad;
    EXPECT_TRUE(Rejects(params, {"input_weights.q", "(0, 1e6]"}));
    params = SmallWindow();
    params.input_weights.qdot = bad;
    EXPECT_TRUE(Rejects(params, {"input_weights.qdot", "(0, 1e6]"}));
    params = SmallWindow();
    params.input_weights.qdd = bad;
    EXPECT_TRUE(Rejects(params, {"input_weights.qdd", "(0, 1e6]"}));
  }
  params = SmallWindow();
  params.input_weights = {1e-9, 1.0, GaussianProcessErrorModel::kMaxInputWeight};
  EXPECT_NO_THROW(GaussianProcessErrorModel(std::make_shared<DiagonalInertiaModel>(kInertia), params, kDt));
}

TEST(GaussianProcessErrorModelTest, PredictiveVarianceRatioIsTheDensePosteriorVarianceOverThePrior) {
  GaussianProcessErrorModel::Params params = SmallWindow();
  params.computes_predictive_variance = true;
  Script script;
  constexpr int kTicks = 40;
  auto model = std::make_shared<DiagonalInertiaModel>(kInertia);
  DiagramBuilder builder;
  auto& source = builder.Add<ScriptSource>("script", script);
  auto& gp = builder.Add<GaussianProcessErrorModel>("gp", model, params, kDt);
  for (const char* port : {"q", "qdot", "qdd_desired", "qdd_actual", "tau"}) {
    builder.Connect(source.output(port), gp.input(port));
  }
  const Diagram diagram = builder.Build();
  Simulator simulator(diagram);
  std::vector<Eigen::VectorXd> ratio, psi;
  simulator.AddMonitor([&](const Context& c) {
    ratio.push_back(c.output(gp.output("predictive_variance_ratio")));
    psi.push_back(c.output(gp.output("psi")));
  });
  simulator.Initialize();
  for (int k = 0; k < kTicks; ++k) simulator.Step();
  ReferenceWindow window{{}, {}, params.window_size};
  double smallest = 1.0;
  for (int k = 0; k < kTicks; ++k) {
    for (int j = 0; j < kJoints; ++j) {
      // gradient_steps = 0: theta stays at `initial` for both joints.
      const double expected =
          window.count() >= params.min_points ? window.PosteriorVarianceRatio(Query(script, k), params.initial) : 1.0;
      EXPECT_NEAR(ratio[k][j], expected, 1e-9) << "tick " << k << " joint " << j;
      EXPECT_GE(ratio[k][j], 0.0);
      EXPECT_LE(ratio[k][j], 1.0);
      smallest = std::min(smallest, ratio[k][j]);
    }
    window.Update(script, k);
  }
  EXPECT_LT(smallest, 0.5);  // the comparison is not between priors
  // The option adds an output and changes nothing else: psi as without it, bit for bit.
  params.computes_predictive_variance = false;
  const Record plain = RunGp(script, params, kTicks);
  for (int k = 0; k < kTicks; ++k) EXPECT_EQ(plain.psi[k], psi[k]) << "tick " << k;
  EXPECT_EQ(GaussianProcessErrorModel(model, params, kDt).num_outputs(), 1);
}

}  // namespace
}  // namespace idlearn
