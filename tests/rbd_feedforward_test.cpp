#include "blocks/rbd_feedforward.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/LU>
#include <cmath>
#include <memory>
#include <set>
#include <stdexcept>
#include <vector>

#include "blocks/constant_source.h"
#include "blocks/framework/block.h"
#include "blocks/framework/context.h"
#include "blocks/framework/diagram.h"
#include "blocks/framework/diagram_builder.h"
#include "blocks/models/diagonal_inertia_model.h"

namespace idlearn {
namespace {

/// Scratch of TwoLinkModel: remembers that it was handed to the model.
struct TwoLinkWorkspace final : BlockWorkspace {
  int calls = 0;
};

/// A configuration- and velocity-dependent test model:
///   M(q) = [[3 + cos q1, 0.5 cos q1], [0.5 cos q1, 1]],  h = (-sin(q1) qdot0 qdot1, 9.81 sin q0 + 0.2 qdot1).
/// Outputs NaN unless it receives its own workspace; records every workspace it saw.
class TwoLinkModel final : public InverseDynamicsModel {
 public:
  int num_joints() const override { return 2; }
  std::unique_ptr<BlockWorkspace> MakeWorkspace() const override { return std::make_unique<TwoLinkWorkspace>(); }
  void CalcTorque(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qdot,
                  const Eigen::Ref<const Eigen::VectorXd>& qdd, Eigen::Ref<Eigen::VectorXd> tau,
                  BlockWorkspace* workspace) const override {
    auto* ws = dynamic_cast<TwoLinkWorkspace*>(workspace);
    if (ws == nullptr) {
      tau.setConstant(std::nan(""));
      return;
    }
    ++ws->calls;
    seen->insert(ws);
    const double c = std::cos(q[1]);
    tau[0] = (3.0 + c) * qdd[0] + 0.5 * c * qdd[1] - std::sin(q[1]) * qdot[0] * qdot[1];
    tau[1] = 0.5 * c * qdd[0] + qdd[1] + 9.81 * std::sin(q[0]) + 0.2 * qdot[1];
  }
  std::shared_ptr<std::set<const BlockWorkspace*>> seen = std::make_shared<std::set<const BlockWorkspace*>>();
};

struct Rig {
  std::unique_ptr<Diagram> diagram;
  const RbdFeedforward* feedforward = nullptr;
};

Rig Build(std::shared_ptr<const InverseDynamicsModel> model, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
          const Eigen::VectorXd& qdd) {
  DiagramBuilder builder;
  auto& q_source = builder.Add<ConstantSource>("q", q);
  auto& qdot_source = builder.Add<ConstantSource>("qdot", qdot);
  auto& qdd_source = builder.Add<ConstantSource>("qdd", qdd);
  auto& feedforward = builder.Add<RbdFeedforward>("rbd", std::move(model));
  builder.Connect(q_source.output("value"), feedforward.input("q"));
  builder.Connect(qdot_source.output("value"), feedforward.input("qdot"));
  builder.Connect(qdd_source.output("value"), feedforward.input("qdd_desired"));
  Rig rig;
  rig.feedforward = &feedforward;
  rig.diagram = std::make_unique<Diagram>(builder.Build());
  return rig;
}

TEST(RbdFeedforwardTest, TorqueIsMassMatrixTimesDesiredAccelerationPlusBias) {
  auto model = std::make_shared<TwoLinkModel>();
  const Eigen::Vector2d q(0.4, -1.1), qdot(0.7, -2.0), qdd(1.5, 0.3);
  Rig rig = Build(model, q, qdot, qdd);
  auto context = rig.diagram->CreateContext();
  rig.diagram->EvaluateOutputs(*context);
  Eigen::Matrix2d mass;
  mass << 3.0 + std::cos(-1.1), 0.5 * std::cos(-1.1), 0.5 * std::cos(-1.1), 1.0;
  const Eigen::Vector2d bias(-std::sin(-1.1) * 0.7 * -2.0, 9.81 * std::sin(0.4) + 0.2 * -2.0);
  const Eigen::Vector2d tau = context->output(rig.feedforward->output("tau_rbd"));
  EXPECT_LT((tau - (mass * qdd + bias)).cwiseAbs().maxCoeff(), 1e-12) << tau.transpose();
  // Linear in qdd with the inverse of the same M: recover qdd from the torque.
  EXPECT_LT((mass.inverse() * (tau - bias) - qdd).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(RbdFeedforwardTest, EachContextHandsTheModelItsOwnWorkspace) {
  auto model = std::make_shared<TwoLinkModel>();
  Rig rig = Build(model, Eigen::Vector2d(0.1, 0.2), Eigen::Vector2d(0.3, 0.4), Eigen::Vector2d(0.5, 0.6));
  auto first = rig.diagram->CreateContext();
  auto second = rig.diagram->CreateContext();
  rig.diagram->EvaluateOutputs(*first);
  rig.diagram->EvaluateOutputs(*first);
  rig.diagram->EvaluateOutputs(*second);
  EXPECT_EQ(model->seen->size(), 2u);
  EXPECT_TRUE(first->output(rig.feedforward->output("tau_rbd")).allFinite());
  EXPECT_TRUE(second->output(rig.feedforward->output("tau_rbd")).allFinite());
}

TEST(RbdFeedforwardTest, WithTheDiagonalModelTheTorqueIsMassTimesAcceleration) {
  Rig rig = Build(std::make_shared<DiagonalInertiaModel>(Eigen::Vector2d::Constant(2.5)), Eigen::Vector2d(3.0, -1.0),
                  Eigen::Vector2d(-2.0, 4.0), Eigen::Vector2d(0.8, -0.6));
  auto context = rig.diagram->CreateContext();
  rig.diagram->EvaluateOutputs(*context);
  EXPECT_EQ(Eigen::Vector2d(context->output(rig.feedforward->output("tau_rbd"))), Eigen::Vector2d(2.0, -1.5));
}

TEST(RbdFeedforwardTest, PortsAndFeedthrough) {
  const RbdFeedforward feedforward(std::make_shared<TwoLinkModel>());
  ASSERT_EQ(feedforward.num_inputs(), 3);
  EXPECT_EQ(feedforward.input_name(0), "q");
  EXPECT_EQ(feedforward.input_name(1), "qdot");
  EXPECT_EQ(feedforward.input_name(2), "qdd_desired");
  for (int i = 0; i < 3; ++i) EXPECT_EQ(feedforward.input_size(i), 2);
  EXPECT_EQ(feedforward.output_size(0), 2);
  EXPECT_EQ(feedforward.output_dependencies(0), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(feedforward.model().num_joints(), 2);
}

TEST(RbdFeedforwardTest, RejectsANullModel) { EXPECT_THROW(RbdFeedforward(nullptr), std::invalid_argument); }

}  // namespace
}  // namespace idlearn
