#include "blocks/offset_adapter.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "blocks/constant_source.h"
#include "blocks/framework/block.h"
#include "blocks/framework/context.h"
#include "blocks/framework/diagram.h"
#include "blocks/framework/diagram_builder.h"
#include "blocks/framework/simulator.h"
#include "blocks/models/diagonal_inertia_model.h"
#include "tests/error_message_assertions.h"

namespace idlearn {
namespace {

constexpr double kDt = 0.01;
constexpr int kJoints = 2;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Outputs "qdd_desired" and "qdd_actual" from per-tick tables, and "sample_trusted" (0 at the ticks in
/// `untrusted`, else 1), reading no input.
class ScriptedAccelerations final : public Block {
 public:
  ScriptedAccelerations(std::vector<Eigen::VectorXd> desired, std::vector<Eigen::VectorXd> actual,
                        std::set<std::int64_t> untrusted = {})
      : desired_(std::move(desired)), actual_(std::move(actual)), untrusted_(std::move(untrusted)) {
    DeclareOutputPort(
        "qdd_desired", kJoints, [this](const BlockContext& c, VectorView out) { out = desired_.at(c.tick()); },
        DependsOn::Nothing());
    DeclareOutputPort(
        "qdd_actual", kJoints, [this](const BlockContext& c, VectorView out) { out = actual_.at(c.tick()); },
        DependsOn::Nothing());
    DeclareOutputPort(
        "sample_trusted", 1,
        [this](const BlockContext& c, VectorView out) { out[0] = untrusted_.count(c.tick()) ? 0.0 : 1.0; },
        DependsOn::Nothing());
  }

 private:
  std::vector<Eigen::VectorXd> desired_, actual_;
  std::set<std::int64_t> untrusted_;
};

struct Outcome {
  std::vector<Eigen::VectorXd> w;  // output per tick
  Eigen::VectorXd final_offset;
  std::int64_t rejected = 0;
};

Outcome RunAdapter(const std::vector<Eigen::VectorXd>& desired, const std::vector<Eigen::VectorXd>& actual, double eta,
                   double beta) {
  // The simulator evaluates the outputs once more after the last step (tick N): the script holds one
  // more row, whose value no update reads.
  std::vector<Eigen::VectorXd> desired_rows = desired, actual_rows = actual;
  desired_rows.push_back(desired.back());
  actual_rows.push_back(actual.back());
  DiagramBuilder builder;
  auto& script = builder.Add<ScriptedAccelerations>("script", desired_rows, actual_rows);
  auto& adapter = builder.Add<OffsetAdapter>("offset", kJoints, eta, beta, kDt);
  builder.Connect(script.output("qdd_desired"), adapter.input("qdd_desired"));
  builder.Connect(script.output("qdd_actual"), adapter.input("qdd_actual"));
  const Diagram diagram = builder.Build();
  Simulator simulator(diagram);
  Outcome outcome;
  simulator.AddMonitor([&](const Context& c) { outcome.w.push_back(c.output(adapter.output("w"))); });
  simulator.Initialize();
  for (std::size_t k = 0; k < desired.size(); ++k) simulator.Step();
  EXPECT_EQ(outcome.w.size(), desired.size() + 1);  // ticks 0..N, the final one included
  outcome.w.resize(desired.size());
  outcome.final_offset = adapter.Offset(simulator.context());
  outcome.rejected = adapter.RejectedSamples(simulator.context());
  return outcome;
}

std::vector<Eigen::VectorXd> ScriptedActual(int ticks) {
  std::vector<Eigen::VectorXd> actual;
  for (int k = 0; k < ticks; ++k) actual.push_back(Eigen::Vector2d(std::sin(0.4 * k) + 0.5, 0.2 * std::cos(1.3 * k)));
  return actual;
}

TEST(OffsetAdapterTest, WithoutSmoothingTheOffsetIsEtaTimesTheSumOfErrors) {
  constexpr int kTicks = 40;
  constexpr double kEta = 0.3;
  const Eigen::Vector2d d(1.5, -0.5);
  const std::vector<Eigen::VectorXd> desired(kTicks, d);
  const auto actual = ScriptedActual(kTicks);
  const Outcome outcome = RunAdapter(desired, actual, kEta, 1.0);
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (int k = 0; k < kTicks; ++k) {
    // qdd_actual of tick k is the acceleration of tick k-1: tick 0 has nothing to learn from.
    if (k >= 1) sum += d - actual[k];
    EXPECT_LT((outcome.w[k] - kEta * sum).cwiseAbs().maxCoeff(), 1e-12) << "tick " << k;
  }
  EXPECT_LT((outcome.final_offset - kEta * sum).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(outcome.rejected, 0);
}

TEST(OffsetAdapterTest, ErrorPairsTheActualAccelerationWithThePreviousDesiredOne) {
  constexpr int kTicks = 30;
  constexpr double kEta = 0.7;
  std::vector<Eigen::VectorXd> desired;
  for (int k = 0; k < kTicks; ++k) desired.push_back(Eigen::Vector2d(0.1 * k, 1.0 - 0.05 * k * k));
  const auto actual = ScriptedActual(kTicks);
  const Outcome outcome = RunAdapter(desired, actual, kEta, 1.0);
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (int k = 0; k < kTicks; ++k) {
    if (k >= 1) sum += desired[k - 1] - actual[k];
    EXPECT_LT((outcome.w[k] - kEta * sum).cwiseAbs().maxCoeff(), 1e-11) << "tick " << k;
  }
}

TEST(OffsetAdapterTest, SmoothingFollowsTheExponentialRecursion) {
  constexpr int kTicks = 50;
  constexpr double kEta = 0.4, kBeta = 0.25;
  const Eigen::Vector2d d(-0.8, 2.0);
  const std::vector<Eigen::VectorXd> desired(kTicks, d);
  const auto actual = ScriptedActual(kTicks);
  const Outcome outcome = RunAdapter(desired, actual, kEta, kBeta);
  Eigen::Vector2d raw = Eigen::Vector2d::Zero(), w = Eigen::Vector2d::Zero();
  double max_difference_to_raw = 0.0;
  for (int k = 0; k < kTicks; ++k) {
    if (k >= 1) {
      raw += kEta * (d - actual[k]);
      w = (1.0 - kBeta) * w + kBeta * raw;
    }
    EXPECT_LT((outcome.w[k] - w).cwiseAbs().maxCoeff(), 1e-12) << "tick " << k;
    max_difference_to_raw = std::max(max_difference_to_raw, (outcome.w[k] - raw).cwiseAbs().maxCoeff());
  }
  EXPECT_GT(max_difference_to_raw, 0.1);  // the smoothing is visible
}

TEST(OffsetAdapterTest, NonFiniteMeasurementIsRejectedAndLearningContinues) {
  constexpr int kTicks = 20;
  constexpr double kEta = 0.5;
  const Eigen::Vector2d d(1.0, 1.0);
  std::vector<Eigen::VectorXd> desired(kTicks, d);
  auto actual = ScriptedActual(kTicks);
  actual[5][1] = kNaN;  // one component
  actual[9] = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  desired[12][0] = kNaN;  // pairs with actual[13]
  const Outcome outcome = RunAdapter(desired, actual, kEta, 1.0);
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (int k = 0; k < kTicks; ++k) {
    if (k >= 1 && k != 5 && k != 9 && k != 13) sum += desired[k - 1] - actual[k];
    ASSERT_TRUE(outcome.w[k].allFinite()) << "tick " << k;
    EXPECT_LT((outcome.w[k] - kEta * sum).cwiseAbs().maxCoeff(), 1e-12) << "tick " << k;
  }
  EXPECT_EQ(outcome.w[5], outcome.w[4]);  // state unchanged by the rejected tick
  EXPECT_EQ(outcome.rejected, 3);
  EXPECT_LT((outcome.final_offset - kEta * sum).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(OffsetAdapterTest, OutputReadsOnlyTheActualAcceleration) {
  const OffsetAdapter adapter(kJoints, 0.5, 1.0, kDt);
  ASSERT_EQ(adapter.input_name(1), "qdd_actual");
  EXPECT_EQ(adapter.output_dependencies(0), std::vector<int>{1});
}

/// Passes if constructing with these parameters throws std::invalid_argument whose message has `parts`.
::testing::AssertionResult RejectsWith(double eta, double beta,
                                       std::initializer_list<::idlearn::testing::MessagePart> parts) {
  return ::idlearn::testing::ThrowsWithMessage<std::invalid_argument>(
             [&] { OffsetAdapter adapter(kJoints, eta, beta, kDt); }, parts)
         << " (eta " << eta << ", beta " << beta << ")";
}

TEST(OffsetAdapterTest, ConstructorErrorsNameTheParameterAndRange) {
  EXPECT_TRUE(RejectsWith(-0.1, 1.0, {"learning_rate", ">= 0"}));
  EXPECT_TRUE(RejectsWith(kNaN, 1.0, {"learning_rate", ">= 0"}));
  EXPECT_TRUE(RejectsWith(std::numeric_limits<double>::infinity(), 1.0, {"learning_rate", "finite"}));
  EXPECT_TRUE(RejectsWith(0.5, 0.0, {"smoothing", "(0, 1]"}));
  EXPECT_TRUE(RejectsWith(0.5, 1.5, {"smoothing", "(0, 1]"}));
  EXPECT_TRUE(RejectsWith(0.5, kNaN, {"smoothing", "(0, 1]"}));
  EXPECT_THROW(OffsetAdapter(0, 0.5, 1.0, kDt), std::invalid_argument);
  EXPECT_NO_THROW(OffsetAdapter(kJoints, 0.0, 1.0, kDt));  // eta = 0 is allowed (no learning)
}

/// A plant seen through its acceleration: qdd[k+1] = M^-1 (w[k] + d) with a constant unmodelled torque d.
/// Outputs "qdd_actual" (the state: the acceleration the previous torque caused) and "q" (a fixed
/// position); both read no input.
class AccelerationPlant final : public Block {
 public:
  AccelerationPlant(Eigen::VectorXd inertia, Eigen::VectorXd disturbance)
      : inertia_(std::move(inertia)), disturbance_(std::move(disturbance)) {
    const int n = static_cast<int>(inertia_.size());
    w_ = DeclareInputPort("w", n);
    qdd_ = DeclareDiscreteState("qdd", Eigen::VectorXd::Zero(n));
    DeclareOutputPort(
        "qdd_actual", n, [this](const BlockContext& c, VectorView out) { out = c.discrete_state(qdd_); },
        DependsOn::Nothing());
    DeclareOutputPort(
        "q", n, [](const BlockContext&, VectorView out) { out.setConstant(0.3); }, DependsOn::Nothing());
    DeclarePeriodicUpdate(kDt, [this](const BlockContext& c, DiscreteValues& next) {
      next.get(qdd_) = (c.input(w_) + disturbance_).cwiseQuotient(inertia_);
    });
  }

 private:
  Eigen::VectorXd inertia_, disturbance_;
  InputPort w_;
  DiscreteStateIndex qdd_;
};

/// |w[k] + d| per joint after `ticks` ticks of the offset adapter closing the loop around the plant
/// (desired acceleration 0), or +inf where it diverged past 1e12.
Eigen::VectorXd ResidualAfter(const Eigen::VectorXd& inertia, const Eigen::VectorXd& disturbance, double eta,
                              bool weighted, double model_error, int ticks) {
  const int n = static_cast<int>(inertia.size());
  DiagramBuilder builder;
  auto& plant = builder.Add<AccelerationPlant>("plant", inertia, disturbance);
  auto& desired = builder.Add<ConstantSource>("desired", Eigen::VectorXd::Zero(n));
  OffsetAdapter* adapter = nullptr;
  if (weighted) {
    auto model = std::make_shared<DiagonalInertiaModel>(model_error * inertia);
    adapter = &builder.Add<OffsetAdapter>("offset", model, eta, 1.0, kDt);
    builder.Connect(plant.output("q"), adapter->input("q"));
  } else {
    adapter = &builder.Add<OffsetAdapter>("offset", n, eta, 1.0, kDt);
  }
  builder.Connect(desired.output("value"), adapter->input("qdd_desired"));
  builder.Connect(plant.output("qdd_actual"), adapter->input("qdd_actual"));
  builder.Connect(adapter->output("w"), plant.input("w"));
  const Diagram diagram = builder.Build();
  Simulator simulator(diagram);
  simulator.Initialize();
  for (int k = 0; k < ticks; ++k) simulator.Step();
  Eigen::VectorXd residual = (simulator.context().output(adapter->output("w")) + disturbance).cwiseAbs();
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(residual[i]) || residual[i] > 1e12) residual[i] = std::numeric_limits<double>::infinity();
  }
  return residual;
}

TEST(OffsetAdapterTest, InertiaWeightedStepIsStableAtThePapersLearningRatesWhereThePapersStepDiverges) {
  // Inertias of a 7-DoF arm [kg m^2], from the shoulder to a 0.01 kg m^2 wrist; an unmodelled torque on
  // every joint; the step model's M_hat is 80% of the true M.
  Eigen::VectorXd inertia(7), disturbance(7);
  inertia << 2.0, 1.5, 0.5, 0.3, 0.05, 0.02, 0.01;
  disturbance << 3.0, -2.0, 1.0, 0.5, -0.3, 0.2, 0.1;
  constexpr double kModelError = 0.8;
  constexpr int kTicks = 400;
  for (double eta : {0.2, 0.05, 0.01}) {
    SCOPED_TRACE("eta " + std::to_string(eta));
    // The loop z[k] = w[k] + d obeys z[k+1] = (1 - eta * g) z[k] with g = M_hat / M = 0.8 on every joint:
    // |1 - 0.8 eta| < 1, so after k steps |w[k] + d| = (1 - 0.8 eta)^k |d| (w[0] = 0 and the acceleration
    // measured at tick 1 is the one w[0] caused).
    const Eigen::VectorXd weighted = ResidualAfter(inertia, disturbance, eta, true, kModelError, kTicks);
    const double factor = std::pow(1.0 - kModelError * eta, kTicks);
    for (int i = 0; i < 7; ++i) {
      EXPECT_NEAR(weighted[i], factor * std::abs(disturbance[i]), 1e-9 * std::abs(disturbance[i])) << "joint " << i;
    }
    // The paper's step has the loop gain eta / M_ii: it diverges where that exceeds 2.
    const Eigen::VectorXd paper = ResidualAfter(inertia, disturbance, eta, false, kModelError, kTicks);
    for (int i = 0; i < 7; ++i) {
      const double gain = eta / inertia[i];
      if (gain > 2.0) {
        EXPECT_TRUE(std::isinf(paper[i])) << "joint " << i << " gain " << gain;
      } else {
        EXPECT_NEAR(paper[i], std::pow(std::abs(1.0 - gain), kTicks) * std::abs(disturbance[i]),
                    1e-9 * std::abs(disturbance[i]) + 1e-300)
            << "joint " << i;
      }
    }
  }
  // The wrist diverges with the paper's step at eta = 0.2 and 0.05 (gains 20 and 5), not at 0.01 (gain 1).
  EXPECT_TRUE(std::isinf(ResidualAfter(inertia, disturbance, 0.2, false, kModelError, kTicks)[6]));
  EXPECT_TRUE(std::isinf(ResidualAfter(inertia, disturbance, 0.05, false, kModelError, kTicks)[6]));
  EXPECT_FALSE(std::isinf(ResidualAfter(inertia, disturbance, 0.01, false, kModelError, kTicks)[6]));
}

TEST(OffsetAdapterTest, InertiaWeightedStepReadsThePositionAndRejectsANullModel) {
  auto model = std::make_shared<DiagonalInertiaModel>(Eigen::Vector2d(1.0, 2.0));
  const OffsetAdapter adapter(model, 0.1, 1.0, kDt);
  EXPECT_TRUE(adapter.inertia_weighted());
  ASSERT_EQ(adapter.num_inputs(), 3);
  EXPECT_EQ(adapter.input_name(2), "q");
  EXPECT_EQ(adapter.output_dependencies(0), std::vector<int>{1});  // w still reads only qdd_actual
  EXPECT_FALSE(OffsetAdapter(kJoints, 0.1, 1.0, kDt).inertia_weighted());
  EXPECT_THROWS_MESSAGE(OffsetAdapter(std::shared_ptr<const InverseDynamicsModel>(), 0.1, 1.0, kDt),
                        std::invalid_argument, "step model");
}

}  // namespace
}  // namespace idlearn

namespace idlearn {
namespace {

/// DiagonalInertiaModel that counts its CalcTorque calls.
class CountingInertiaModel final : public InverseDynamicsModel {
 public:
  explicit CountingInertiaModel(const Eigen::VectorXd& inertia) : model_(inertia) {}
  int num_joints() const override { return model_.num_joints(); }
  void CalcTorque(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qdot,
                  const Eigen::Ref<const Eigen::VectorXd>& qdd, Eigen::Ref<Eigen::VectorXd> tau,
                  BlockWorkspace* workspace) const override {
    ++calls;
    model_.CalcTorque(q, qdot, qdd, tau, workspace);
  }
  mutable int calls = 0;

 private:
  DiagonalInertiaModel model_;
};

TEST(OffsetAdapterTest, InertiaWeightedStepIsEvaluatedOncePerTickAndMatchesTheClosedForm) {
  // The output and the update of a tick need the same step M_hat e: two model calls per tick, not four.
  const Eigen::Vector2d inertia(2.0, 0.5);
  auto model = std::make_shared<CountingInertiaModel>(inertia);
  constexpr int kTicks = 20;
  const std::vector<Eigen::VectorXd> actual = ScriptedActual(kTicks + 1);
  const std::vector<Eigen::VectorXd> desired(kTicks + 1, Eigen::Vector2d(1.0, -1.0));
  DiagramBuilder builder;
  auto& script = builder.Add<ScriptedAccelerations>("script", desired, actual);
  auto& q = builder.Add<ConstantSource>("q", Eigen::Vector2d(0.3, -0.2));
  auto& adapter = builder.Add<OffsetAdapter>("offset", model, 0.1, 1.0, kDt);
  builder.Connect(script.output("qdd_desired"), adapter.input("qdd_desired"));
  builder.Connect(script.output("qdd_actual"), adapter.input("qdd_actual"));
  builder.Connect(q.output("value"), adapter.input("q"));
  const Diagram diagram = builder.Build();
  Simulator simulator(diagram);
  simulator.Initialize();
  const int calls_before = model->calls;
  for (int k = 0; k < kTicks; ++k) simulator.Step();
  // The outputs of ticks 1..kTicks (evaluated at the end of each step) and the updates of ticks 1..kTicks-1 learn
  // (tick 0 has no previous desired acceleration): one step per tick, two calls each.
  EXPECT_EQ(model->calls - calls_before, 2 * kTicks);
  // The state after the updates of ticks 1..kTicks-1: w = eta sum_k M (qdd_d[k-1] - qdd_a[k]).
  Eigen::Vector2d expected = Eigen::Vector2d::Zero();
  for (int k = 1; k < kTicks; ++k) {
    expected += 0.1 * inertia.cwiseProduct(desired[k - 1] - actual[k]);
  }
  EXPECT_LT((adapter.Offset(simulator.context()) - expected).cwiseAbs().maxCoeff(), 1e-12);
}

}  // namespace
}  // namespace idlearn

namespace idlearn {
namespace {

/// One run of an adapter that reads "sample_trusted" (the paper's step, or the inertia-weighted one with
/// `step_model`) on scripted accelerations.
struct TrustRun {
  std::vector<Eigen::VectorXd> w;  // output per tick
  Eigen::VectorXd final_offset;
  std::int64_t rejected = 0, untrusted = 0;
};

TrustRun RunTrustingAdapter(const std::vector<Eigen::VectorXd>& desired, const std::vector<Eigen::VectorXd>& actual,
                            const std::set<std::int64_t>& untrusted, double eta, double beta,
                            std::shared_ptr<const InverseDynamicsModel> step_model = nullptr) {
  std::vector<Eigen::VectorXd> desired_rows = desired, actual_rows = actual;
  desired_rows.push_back(desired.back());  // the outputs are evaluated once more after the last step
  actual_rows.push_back(actual.back());
  DiagramBuilder builder;
  auto& script = builder.Add<ScriptedAccelerations>("script", desired_rows, actual_rows, untrusted);
  OffsetAdapter* adapter = nullptr;
  if (step_model) {
    adapter = &builder.Add<OffsetAdapter>("offset", step_model, eta, beta, kDt, /*reads_sample_trusted=*/true);
    auto& q = builder.Add<ConstantSource>("q", Eigen::Vector2d(0.3, -0.2));
    builder.Connect(q.output("value"), adapter->input("q"));
  } else {
    adapter = &builder.Add<OffsetAdapter>("offset", kJoints, eta, beta, kDt, /*reads_sample_trusted=*/true);
  }
  builder.Connect(script.output("qdd_desired"), adapter->input("qdd_desired"));
  builder.Connect(script.output("qdd_actual"), adapter->input("qdd_actual"));
  builder.Connect(script.output("sample_trusted"), adapter->input("sample_trusted"));
  const Diagram diagram = builder.Build();
  Simulator simulator(diagram);
  TrustRun run;
  simulator.AddMonitor([&](const Context& c) { run.w.push_back(c.output(adapter->output("w"))); });
  simulator.Initialize();
  for (std::size_t k = 0; k < desired.size(); ++k) simulator.Step();
  run.w.resize(desired.size());
  run.final_offset = adapter->Offset(simulator.context());
  run.rejected = adapter->RejectedSamples(simulator.context());
  run.untrusted = adapter->UntrustedSamples(simulator.context());
  return run;
}

TEST(OffsetAdapterTest, AnUntrustedTickLeavesTheOffsetAsIfItsSampleHadNeverBeenPresented) {
  constexpr int kTicks = 30;
  constexpr double kEta = 0.4, kBeta = 0.3;
  std::vector<Eigen::VectorXd> desired;
  for (int k = 0; k < kTicks; ++k) desired.push_back(Eigen::Vector2d(0.1 * k, 1.0 - 0.02 * k * k));
  auto actual = ScriptedActual(kTicks);
  const std::set<std::int64_t> untrusted = {7, 8, 15};
  for (const std::int64_t k : untrusted) actual[k] = Eigen::Vector2d(1e4, -1e4);  // a relock's burst
  const TrustRun run = RunTrustingAdapter(desired, actual, untrusted, kEta, kBeta);
  // Reference: the recursion over the trusted ticks only (tick 0 has nothing to learn from).
  Eigen::Vector2d raw = Eigen::Vector2d::Zero(), w = Eigen::Vector2d::Zero();
  for (int k = 0; k < kTicks; ++k) {
    if (k >= 1 && untrusted.count(k) == 0) {
      raw += kEta * (desired[k - 1] - actual[k]);
      w = (1.0 - kBeta) * w + kBeta * raw;
    }
    EXPECT_LT((run.w[k] - w).cwiseAbs().maxCoeff(), 1e-12) << "tick " << k;
  }
  for (const std::int64_t k : untrusted) {
    EXPECT_EQ(run.w[k], run.w[k - 1]) << "tick " << k;  // w keeps its value, bit for bit
  }
  EXPECT_EQ(run.untrusted, 3);  // once per tick
  EXPECT_EQ(run.rejected, 0);
  // The same ticks presented as non-finite samples (rejected, never learned from) give the same w bit for bit.
  auto not_presented = actual;
  for (const std::int64_t k : untrusted) not_presented[k] = Eigen::Vector2d(kNaN, kNaN);
  const TrustRun rejected = RunTrustingAdapter(desired, not_presented, {}, kEta, kBeta);
  EXPECT_EQ(rejected.rejected, 3);
  EXPECT_EQ(rejected.untrusted, 0);
  for (int k = 0; k < kTicks; ++k) EXPECT_EQ(run.w[k], rejected.w[k]) << "tick " << k;
  EXPECT_EQ(run.final_offset, rejected.final_offset);
}

TEST(OffsetAdapterTest, AnUntrustedTickIsNotExaminedAndAnythingButOneIsUntrusted) {
  constexpr int kTicks = 12;
  const std::vector<Eigen::VectorXd> desired(kTicks, Eigen::Vector2d(1.0, -1.0));
  auto actual = ScriptedActual(kTicks);
  actual[4] = Eigen::Vector2d(kNaN, 0.0);  // untrusted and non-finite: counted as untrusted only
  const TrustRun run = RunTrustingAdapter(desired, actual, {0, 4}, 0.5, 1.0);
  EXPECT_EQ(run.untrusted, 1);  // tick 0 has nothing to learn from: nothing skipped
  EXPECT_EQ(run.rejected, 0);
  EXPECT_TRUE(run.final_offset.allFinite());
  EXPECT_EQ(run.w[4], run.w[3]);
}

TEST(OffsetAdapterTest, InertiaWeightedStepSkipsUntrustedTicksToo) {
  const Eigen::Vector2d inertia(2.0, 0.5);
  auto model = std::make_shared<DiagonalInertiaModel>(inertia);
  constexpr int kTicks = 20;
  const std::vector<Eigen::VectorXd> desired(kTicks, Eigen::Vector2d(1.0, -1.0));
  auto actual = ScriptedActual(kTicks);
  actual[6] = Eigen::Vector2d(-3e3, 3e3);
  const TrustRun run = RunTrustingAdapter(desired, actual, {6}, 0.1, 1.0, model);
  Eigen::Vector2d expected = Eigen::Vector2d::Zero();
  for (int k = 1; k < kTicks; ++k) {
    if (k != 6) expected += 0.1 * inertia.cwiseProduct(desired[k - 1] - actual[k]);
  }
  EXPECT_LT((run.final_offset - expected).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(run.untrusted, 1);
}

TEST(OffsetAdapterTest, TheTrustInputIsDeclaredOnlyWhenAskedForAndTheOffsetReadsIt) {
  const OffsetAdapter plain(kJoints, 0.5, 1.0, kDt);
  EXPECT_FALSE(plain.reads_sample_trusted());
  EXPECT_EQ(plain.num_inputs(), 2);
  const OffsetAdapter trusting(kJoints, 0.5, 1.0, kDt, /*reads_sample_trusted=*/true);
  EXPECT_TRUE(trusting.reads_sample_trusted());
  ASSERT_EQ(trusting.num_inputs(), 3);
  EXPECT_EQ(trusting.input_name(2), "sample_trusted");
  EXPECT_EQ(trusting.output_dependencies(0), (std::vector<int>{1, 2}));  // w: qdd_actual and sample_trusted
  auto model = std::make_shared<DiagonalInertiaModel>(Eigen::Vector2d(1.0, 2.0));
  const OffsetAdapter weighted(model, 0.1, 1.0, kDt, /*reads_sample_trusted=*/true);
  ASSERT_EQ(weighted.num_inputs(), 4);
  EXPECT_EQ(weighted.input_name(2), "sample_trusted");
  EXPECT_EQ(weighted.input_name(3), "q");
  // Left unconnected, the trust input is a wiring error at Build().
  DiagramBuilder builder;
  auto& script = builder.Add<ScriptedAccelerations>("script", std::vector<Eigen::VectorXd>(2, Eigen::Vector2d(0, 0)),
                                                    std::vector<Eigen::VectorXd>(2, Eigen::Vector2d(0, 0)));
  auto& adapter = builder.Add<OffsetAdapter>("offset", kJoints, 0.5, 1.0, kDt, /*reads_sample_trusted=*/true);
  builder.Connect(script.output("qdd_desired"), adapter.input("qdd_desired"));
  builder.Connect(script.output("qdd_actual"), adapter.input("qdd_actual"));
  EXPECT_THROWS_MESSAGE(builder.Build(), std::invalid_argument, "offset", "sample_trusted");
}

/// Outputs "learning_rate" from a per-tick table, reading no input.
class ScriptedRates final : public Block {
 public:
  explicit ScriptedRates(std::vector<Eigen::VectorXd> rates) : rates_(std::move(rates)) {
    DeclareOutputPort(
        "learning_rate", kJoints, [this](const BlockContext& c, VectorView out) { out = rates_.at(c.tick()); },
        DependsOn::Nothing());
  }

 private:
  std::vector<Eigen::VectorXd> rates_;
};

/// The offsets w per tick of an adapter with the paper's step and constant eta `eta`, or (with `rates`) the
/// scheduled eta of each tick from the input "learning_rate"; the rejected ticks in `rejected`.
std::vector<Eigen::VectorXd> RunScheduledAdapter(const std::vector<Eigen::VectorXd>& desired,
                                                 const std::vector<Eigen::VectorXd>& actual,
                                                 const std::vector<Eigen::VectorXd>* rates, double eta,
                                                 std::int64_t* rejected) {
  DiagramBuilder builder;
  auto& script = builder.Add<ScriptedAccelerations>("script", desired, actual);
  auto& adapter = builder.Add<OffsetAdapter>("offset", kJoints, eta, 1.0, kDt, false, rates != nullptr);
  builder.Connect(script.output("qdd_desired"), adapter.input("qdd_desired"));
  builder.Connect(script.output("qdd_actual"), adapter.input("qdd_actual"));
  if (rates != nullptr) {
    auto& source = builder.Add<ScriptedRates>("rates", *rates);
    builder.Connect(source.output("learning_rate"), adapter.input("learning_rate"));
  }
  const Diagram diagram = builder.Build();
  Simulator simulator(diagram);
  std::vector<Eigen::VectorXd> w;
  simulator.AddMonitor([&](const Context& c) { w.push_back(c.output(adapter.output("w"))); });
  simulator.Initialize();
  for (std::size_t k = 0; k + 1 < desired.size(); ++k) simulator.Step();
  *rejected = adapter.RejectedSamples(simulator.context());
  return w;
}

TEST(OffsetAdapterTest, AScheduledLearningRateIsUsedPerJointAndTickInPlaceOfTheConstantOne) {
  constexpr int kTicks = 40;
  const Eigen::Vector2d d(1.5, -0.5);
  const std::vector<Eigen::VectorXd> desired(kTicks, d);
  const auto actual = ScriptedActual(kTicks);
  std::vector<Eigen::VectorXd> rates;
  for (int k = 0; k < kTicks; ++k) rates.push_back(Eigen::Vector2d(0.1 + 0.02 * k, 0.9 - 0.01 * k));
  rates[10] = Eigen::Vector2d(0.3, kNaN);  // a non-finite rate: the tick is rejected, w kept
  rates[20] = Eigen::Vector2d(-0.1, 0.2);  // a negative one too
  std::int64_t rejected = 0;
  const auto w = RunScheduledAdapter(desired, actual, &rates, 123.0, &rejected);
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (int k = 0; k < kTicks; ++k) {
    // The step of tick k uses the rate of tick k: r[k] = r[k-1] + eta[k] (qdd_d[k-1] - qdd_a[k]).
    if (k >= 1 && k != 10 && k != 20) sum += rates[k].cwiseProduct(d - actual[k]);
    EXPECT_LT((w[k] - sum).cwiseAbs().maxCoeff(), 1e-12) << "tick " << k;
  }
  EXPECT_EQ(rejected, 2);
  // A scheduled rate equal to the constant gives the constant adapter's offsets bit for bit.
  const std::vector<Eigen::VectorXd> constant(kTicks, Eigen::Vector2d::Constant(0.35));
  std::int64_t unused = 0;
  const auto scheduled = RunScheduledAdapter(desired, actual, &constant, 123.0, &unused);
  const auto fixed = RunScheduledAdapter(desired, actual, nullptr, 0.35, &unused);
  EXPECT_EQ(scheduled, fixed);
  // The input is declared only when asked for, and w reads it.
  const OffsetAdapter adapter(kJoints, 0.5, 1.0, kDt, /*reads_sample_trusted=*/true, /*reads_learning_rate=*/true);
  EXPECT_TRUE(adapter.reads_learning_rate());
  ASSERT_EQ(adapter.num_inputs(), 4);
  EXPECT_EQ(adapter.input_name(3), "learning_rate");
  EXPECT_EQ(adapter.output_dependencies(0), (std::vector<int>{1, 2, 3}));
  EXPECT_FALSE(OffsetAdapter(kJoints, 0.5, 1.0, kDt).reads_learning_rate());
}

}  // namespace
}  // namespace idlearn
