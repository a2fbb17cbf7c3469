#include "plants/chain_inverse_dynamics_model.h"

#include <stdexcept>
#include <string>
#include <utility>

#include "plants/chain_simbody_model.h"
#include "plants/simbody_model.h"

namespace idlearn {
namespace {

/// Scratch of one Context: its own Simbody system and State, and the per-link Jacobian rows.
class ChainInverseDynamicsWorkspace final : public BlockWorkspace {
 public:
  ChainInverseDynamicsWorkspace(const ChainInverseDynamicsModel* owner, std::unique_ptr<const SimbodyModel> own_model,
                                int num_joints)
      : owner(owner),
        model(std::move(own_model)),
        state(model->default_state),
        jacobian(Eigen::MatrixXd::Zero(6 * model->matter.getNumBodies(), num_joints)) {}

  const ChainInverseDynamicsModel* owner;
  std::unique_ptr<const SimbodyModel> model;
  SimTK::State state;
  /// Rows 6b..6b+5: spatial velocity [angular; linear] of body b's origin in Ground per unit qdot (J_b).
  Eigen::MatrixXd jacobian;
};

std::unique_ptr<SimbodyModel> BuildPrepared(const RigidBodyChain& chain) {
  std::unique_ptr<SimbodyModel> model = BuildChainSimbodyModel(chain);
  PrepareSimbodyModel(*model);
  return model;
}

const RigidBodyChain& Validated(const RigidBodyChain& chain) {
  CheckRigidBodyChain(chain, "ChainInverseDynamicsModel");
  return chain;
}

}  // namespace

ChainInverseDynamicsModel::ChainInverseDynamicsModel(const RigidBodyChain& chain)
    : chain_(Validated(chain)), model_(BuildPrepared(chain_)) {}

ChainInverseDynamicsModel::~ChainInverseDynamicsModel() = default;

std::unique_ptr<BlockWorkspace> ChainInverseDynamicsModel::MakeWorkspace() const {
  auto workspace = std::make_unique<ChainInverseDynamicsWorkspace>(this, BuildPrepared(chain_), num_joints());
  // Warm-up: the first realization fills the State's cache entries; do it here rather than in the loop.
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(num_joints());
  Eigen::VectorXd tau(num_joints());
  CalcTorque(zero, zero, zero, tau, workspace.get());
  return workspace;
}

void ChainInverseDynamicsModel::CheckSize(const char* method, const char* what, Eigen::Index size) const {
  if (size != num_joints()) {
    throw std::invalid_argument("ChainInverseDynamicsModel: " + std::string(method) + " needs " + what + " of size " +
                                std::to_string(num_joints()) + ", got " + std::to_string(size));
  }
}

void ChainInverseDynamicsModel::CalcTorque(const Eigen::Ref<const Eigen::VectorXd>& q,
                                           const Eigen::Ref<const Eigen::VectorXd>& qdot,
                                           const Eigen::Ref<const Eigen::VectorXd>& qdd,
                                           Eigen::Ref<Eigen::VectorXd> tau, BlockWorkspace* workspace) const {
  CheckSize("CalcTorque", "q", q.size());
  CheckSize("CalcTorque", "qdot", qdot.size());
  CheckSize("CalcTorque", "qdd", qdd.size());
  CheckSize("CalcTorque", "tau", tau.size());
  auto* ws = dynamic_cast<ChainInverseDynamicsWorkspace*>(workspace);
  if (ws == nullptr || ws->owner != this) {
    throw std::invalid_argument(
        "ChainInverseDynamicsModel: CalcTorque needs a workspace from this model's "
        "MakeWorkspace()");
  }
  const int n = num_joints();
  const SimbodyModel& model = *ws->model;
  SimTK::State& s = ws->state;
  SimTK::Vector& state_q = s.updQ();
  for (int i = 0; i < n; ++i) state_q[i] = q[i];
  SimTK::Vector& state_u = s.updU();
  for (int i = 0; i < n; ++i) state_u[i] = qdot[i];
  model.system.realize(s, SimTK::Stage::Dynamics);
  const SimTK::Vector_<SimTK::SpatialVec>& body_forces = model.system.getRigidBodyForces(s, SimTK::Stage::Dynamics);
  const SimTK::Vector& mobility_forces = model.system.getMobilityForces(s, SimTK::Stage::Dynamics);
  for (int i = 0; i < n; ++i) tau[i] = -mobility_forces[i];
  Eigen::Matrix<double, 6, 6> inertia;
  Eigen::Matrix<double, 6, 1> force;
  const int num_bodies = static_cast<int>(model.parent.size());
  for (int b = 1; b < num_bodies; ++b) {
    CalcBodyJacobianAndInertia(model, s, b, ws->jacobian, inertia);
    const auto J_b = ws->jacobian.middleRows<6>(6 * b);
    const Eigen::Matrix<double, 6, 1> acceleration_without_coriolis = J_b * qdd;
    force.noalias() = inertia * acceleration_without_coriolis;
    const SimTK::SpatialVec& applied = body_forces[b];
    const SimTK::SpatialVec& inertial = model.matter.getTotalCentrifugalForces(s, SimTK::MobilizedBodyIndex(b));
    for (int i = 0; i < 3; ++i) {
      force[i] += inertial[0][i] - applied[0][i];
      force[3 + i] += inertial[1][i] - applied[1][i];
    }
    tau.noalias() += J_b.transpose() * force;
  }
}

Eigen::MatrixXd ChainInverseDynamicsModel::CalcMassMatrix(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  CheckSize("CalcMassMatrix", "q", q.size());
  const int n = num_joints();
  SimTK::State state = model_->default_state;
  for (int i = 0; i < n; ++i) state.updQ()[i] = q[i];
  model_->system.realize(state, SimTK::Stage::Position);
  SimTK::Matrix m;
  model_->matter.calcM(state, m);
  Eigen::MatrixXd result(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) result(i, j) = m(i, j);
  }
  return result;
}

Eigen::VectorXd ChainInverseDynamicsModel::CalcGravityTorque(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  CheckSize("CalcGravityTorque", "q", q.size());
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(num_joints());
  return CalcTorque(q, zero, zero);
}

}  // namespace idlearn
