// RejectedSampleTicks: a tick whose bad sample both learners refuse is counted once, a tick only one of
// them refuses is counted too, and the count equals the ticks scripted bad (an independent tally).

#include "diagrams/rejected_sample_ticks.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <memory>
#include <set>
#include <utility>

#include "blocks/constant_source.h"
#include "blocks/framework/block.h"
#include "blocks/framework/context.h"
#include "blocks/framework/diagram.h"
#include "blocks/framework/diagram_builder.h"
#include "blocks/framework/simulator.h"
#include "blocks/gaussian_process_error_model.h"
#include "blocks/models/diagonal_inertia_model.h"
#include "blocks/offset_adapter.h"

namespace idlearn {
namespace {

constexpr double kDt = 0.01;
constexpr int kJoints = 2;
constexpr int kTicks = 40;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

/// "qdd_actual" is NaN at the ticks in `bad_acceleration` (both learners read it) and "tau" at the ticks
/// in `bad_torque` (only the GP reads it); finite and varying otherwise.
class ScriptedMeasurements final : public Block {
 public:
  ScriptedMeasurements(std::set<std::int64_t> bad_acceleration, std::set<std::int64_t> bad_torque)
      : bad_acceleration_(std::move(bad_acceleration)), bad_torque_(std::move(bad_torque)) {
    DeclareOutputPort(
        "qdd_actual", kJoints,
        [this](const BlockContext& c, VectorView out) {
          const double v = bad_acceleration_.count(c.tick()) ? kNaN : 0.1 * static_cast<double>(c.tick() % 7);
          out.setConstant(v);
        },
        DependsOn::Nothing());
    DeclareOutputPort(
        "tau", kJoints,
        [this](const BlockContext& c, VectorView out) {
          out.setConstant(bad_torque_.count(c.tick()) ? kNaN : 1.0 + 0.05 * static_cast<double>(c.tick() % 5));
        },
        DependsOn::Nothing());
  }

 private:
  std::set<std::int64_t> bad_acceleration_, bad_torque_;
};

struct Counts {
  std::int64_t offset = 0, gp = 0, ticks = 0;
};

Counts RunLearners(const std::set<std::int64_t>& bad_acceleration, const std::set<std::int64_t>& bad_torque,
                   bool with_offset, bool with_gp) {
  DiagramBuilder builder;
  auto& script = builder.Add<ScriptedMeasurements>("script", bad_acceleration, bad_torque);
  auto& q = builder.Add<ConstantSource>("q", Eigen::Vector2d(0.3, -0.2));
  auto& qdot = builder.Add<ConstantSource>("qdot", Eigen::Vector2d(0.1, 0.4));
  auto& qdd_desired = builder.Add<ConstantSource>("qdd_desired", Eigen::Vector2d(0.5, -0.5));
  OffsetAdapter* offset = nullptr;
  GaussianProcessErrorModel* gp = nullptr;
  if (with_offset) {
    offset = &builder.Add<OffsetAdapter>("offset", kJoints, 0.1, 0.9, kDt);
    builder.Connect(qdd_desired.output("value"), offset->input("qdd_desired"));
    builder.Connect(script.output("qdd_actual"), offset->input("qdd_actual"));
  }
  if (with_gp) {
    GaussianProcessErrorModel::Params params;
    params.window_size = 10;
    params.min_points = 5;
    auto model = std::make_shared<DiagonalInertiaModel>(Eigen::VectorXd::Constant(kJoints, 1.0));
    gp = &builder.Add<GaussianProcessErrorModel>("gp", model, params, kDt);
    builder.Connect(q.output("value"), gp->input("q"));
    builder.Connect(qdot.output("value"), gp->input("qdot"));
    builder.Connect(qdd_desired.output("value"), gp->input("qdd_desired"));
    builder.Connect(script.output("qdd_actual"), gp->input("qdd_actual"));
    builder.Connect(script.output("tau"), gp->input("tau"));
  }
  const Diagram diagram = builder.Build();
  SimulatorOptions options;
  options.tick_period_sec = kDt;  // also when no learner (no periodic block) is in the diagram
  Simulator simulator(diagram, options);
  RejectedSampleTicks rejected(offset, gp);
  simulator.AddMonitor([&](const Context& context) { rejected.Update(context); });
  simulator.Initialize();
  for (int k = 0; k < kTicks; ++k) simulator.Step();
  rejected.Update(simulator.context());
  rejected.Update(simulator.context());  // again without a tick: nothing changes
  Counts counts;
  if (offset) counts.offset = offset->RejectedSamples(simulator.context());
  if (gp) counts.gp = gp->RejectedSamples(simulator.context());
  counts.ticks = rejected.ticks();
  return counts;
}

TEST(RejectedSampleTicksTest, ASampleBothLearnersRefuseIsCountedOnce) {
  const Counts counts = RunLearners({3, 7, 20}, {}, true, true);
  EXPECT_EQ(counts.offset, 3);
  EXPECT_EQ(counts.gp, 3);
  EXPECT_EQ(counts.ticks, 3) << "the sum of the learners' counts would say 6";
}

TEST(RejectedSampleTicksTest, ATickOnlyOneLearnerRefusesCountsToo) {
  const Counts counts = RunLearners({3, 7}, {12, 30}, true, true);
  EXPECT_EQ(counts.offset, 2);
  EXPECT_EQ(counts.gp, 4);
  EXPECT_EQ(counts.ticks, 4);
}

TEST(RejectedSampleTicksTest, AdjacentBadTicksAreCountedEach) {
  const Counts counts = RunLearners({5, 6, 7, 8}, {9}, true, true);
  EXPECT_EQ(counts.ticks, 5);
}

TEST(RejectedSampleTicksTest, EitherLearnerMayBeAbsent) {
  EXPECT_EQ(RunLearners({3, 7}, {12}, true, false).ticks, 2);
  EXPECT_EQ(RunLearners({3, 7}, {12}, false, true).ticks, 3);
  EXPECT_EQ(RunLearners({3, 7}, {12}, false, false).ticks, 0);
}

TEST(RejectedSampleTicksTest, CleanMeasurementsCountNothing) {
  const Counts counts = RunLearners({}, {}, true, true);
  EXPECT_EQ(counts.offset, 0);
  EXPECT_EQ(counts.gp, 0);
  EXPECT_EQ(counts.ticks, 0);
}

}  // namespace
}  // namespace idlearn
