#include "blocks/rbd_feedforward.h"

#include <stdexcept>

namespace idlearn {
namespace {

/// Holds the model's own workspace, if any.
struct ModelWorkspace final : BlockWorkspace {
  std::unique_ptr<BlockWorkspace> model;
};

}  // namespace

RbdFeedforward::RbdFeedforward(std::shared_ptr<const InverseDynamicsModel> model) : model_(std::move(model)) {
  if (!model_) throw std::invalid_argument("RbdFeedforward: null inverse-dynamics model");
  const int n = model_->num_joints();
  q_ = DeclareInputPort("q", n);
  qdot_ = DeclareInputPort("qdot", n);
  qdd_desired_ = DeclareInputPort("qdd_desired", n);
  DeclareOutputPort("tau_rbd", n, &RbdFeedforward::CalcTorque);
}

std::unique_ptr<BlockWorkspace> RbdFeedforward::MakeWorkspace() const {
  auto workspace = std::make_unique<ModelWorkspace>();
  workspace->model = model_->MakeWorkspace();
  return workspace;
}

void RbdFeedforward::CalcTorque(const BlockContext& context, VectorView tau) const {
  model_->CalcTorque(context.input(q_), context.input(qdot_), context.input(qdd_desired_), tau,
                     context.workspace<ModelWorkspace>().model.get());
}

}  // namespace idlearn
