#include "plants/simbody_plant.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "plants/simbody_model.h"

namespace idlearn {
namespace {

/// Scratch memory of one Context: its own SimTK::State and the generalized-force buffers.
class SimbodyPlantWorkspace final : public BlockWorkspace {
 public:
  SimbodyPlantWorkspace(const SimTK::State& default_state, int num_mobilities)
      : state(default_state), mobility_forces(num_mobilities, 0.0), friction_force(Eigen::VectorXd::Zero(num_mobilities)) {}

  SimTK::State state;
  SimTK::Vector mobility_forces;
  Eigen::VectorXd friction_force;
};

std::string Plural(int n, const char* what) { return std::to_string(n) + " " + what + (n == 1 ? "" : "s"); }

/// Throws unless qdot = u for every mobilizer: N(q) = I at the default and two further configurations.
void CheckCoordinateRatesAreSpeeds(const SimbodyModel& model, const SimTK::State& default_state) {
  const int n = default_state.getNU();
  SimTK::State state = default_state;
  SimTK::Vector unit(n, 0.0);
  SimTK::Vector qdot(n, 0.0);
  for (int trial = 0; trial < 3; ++trial) {
    for (int i = 0; i < n; ++i) {
      state.updQ()[i] = trial == 0 ? default_state.getQ()[i] : (trial == 1 ? 0.3 + 0.11 * i : -0.7 + 0.05 * i);
    }
    model.system.realize(state, SimTK::Stage::Position);
    for (int j = 0; j < n; ++j) {
      unit = 0.0;
      unit[j] = 1.0;
      model.matter.multiplyByN(state, false, unit, qdot);
      for (int i = 0; i < n; ++i) {
        if (std::abs(qdot[i] - (i == j ? 1.0 : 0.0)) > 1e-12) {
          throw std::invalid_argument("SimbodyPlant: mobility " + std::to_string(j) +
                                      " has qdot != u (N(q) is not the identity); only joints whose generalized "
                                      "speeds are the coordinate rates (pin, slider, ...) are supported");
        }
      }
    }
  }
}

}  // namespace

SimbodyPlant::SimbodyPlant(std::unique_ptr<SimbodyModel> model, std::optional<JointFriction> friction)
    : friction_(std::move(friction)) {
  if (!model) throw std::invalid_argument("SimbodyPlant: the Simbody model must not be null");
  model->default_state = model->system.realizeTopology();
  model->system.realizeModel(model->default_state);
  const SimTK::State& state = model->default_state;
  const int nq = state.getNQ();
  const int nu = state.getNU();
  if (nu < 1) throw std::invalid_argument("SimbodyPlant: the Simbody system has no mobilities (needs >= 1)");
  if (nq != nu) {
    throw std::invalid_argument("SimbodyPlant: the Simbody system has " + Plural(nq, "coordinate") + " but " +
                                Plural(nu, "speed") + "; only joints with qdot = u (pin, slider, ...) are supported");
  }
  if (model->matter.getNumConstraints() != 0) {
    throw std::invalid_argument("SimbodyPlant: the Simbody system has " +
                                Plural(model->matter.getNumConstraints(), "constraint") + "; none are supported");
  }
  if (state.getNZ() != 0) {
    throw std::invalid_argument("SimbodyPlant: the Simbody system has " +
                                Plural(state.getNZ(), "auxiliary continuous state variable") +
                                " (z); only (q, u) are integrated");
  }
  CheckCoordinateRatesAreSpeeds(*model, state);
  if (friction_ && friction_->num_joints() != 0 && friction_->num_joints() != nu) {
    throw std::invalid_argument("SimbodyPlant: per-joint friction has " + Plural(friction_->num_joints(), "joint") +
                                " but the system has " + Plural(nu, "mobility"));
  }
  num_mobilities_ = nu;
  default_state_.resize(2 * nu);
  for (int i = 0; i < nu; ++i) {
    default_state_[i] = state.getQ()[i];
    default_state_[nu + i] = state.getU()[i];
  }
  model_ = std::move(model);

  tau_ = DeclareInputPort("tau", nu);
  q_ = DeclareOutputPort("q", nu, &SimbodyPlant::CalcPositions, DependsOn::Nothing());
  qdot_ = DeclareOutputPort("qdot", nu, &SimbodyPlant::CalcVelocities, DependsOn::Nothing());
  DeclareContinuousState(default_state_);
}

SimbodyPlant::~SimbodyPlant() = default;

Eigen::VectorXd SimbodyPlant::DefaultState() const { return default_state_; }

void SimbodyPlant::SetState(Context& context, const Eigen::Ref<const Eigen::VectorXd>& q,
                            const Eigen::Ref<const Eigen::VectorXd>& u) const {
  const int n = num_mobilities_;
  if (q.size() != n || u.size() != n) {
    throw std::invalid_argument("SimbodyPlant '" + name() + "': SetState needs q and u of size " + std::to_string(n) +
                                ", got " + std::to_string(q.size()) + " and " + std::to_string(u.size()));
  }
  Eigen::VectorXd x(2 * n);
  x << q, u;
  context.SetContinuousState(*this, x);
}

void SimbodyPlant::SetPositions(Context& context, const Eigen::Ref<const Eigen::VectorXd>& q) const {
  const Eigen::VectorXd u = GetVelocities(context);
  SetState(context, q, u);
}

void SimbodyPlant::SetVelocities(Context& context, const Eigen::Ref<const Eigen::VectorXd>& u) const {
  const Eigen::VectorXd q = GetPositions(context);
  SetState(context, q, u);
}

ConstVectorView SimbodyPlant::GetPositions(const Context& context) const {
  const ConstVectorView x = context.continuous_state(*this);
  return ConstVectorView(x.data(), num_mobilities_);
}

ConstVectorView SimbodyPlant::GetVelocities(const Context& context) const {
  const ConstVectorView x = context.continuous_state(*this);
  return ConstVectorView(x.data() + num_mobilities_, num_mobilities_);
}

Eigen::MatrixXd SimbodyPlant::CalcMassMatrix(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  const int n = num_mobilities_;
  if (q.size() != n) {
    throw std::invalid_argument("SimbodyPlant '" + name() + "': CalcMassMatrix needs q of size " + std::to_string(n) +
                                ", got " + std::to_string(q.size()));
  }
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

std::unique_ptr<BlockWorkspace> SimbodyPlant::MakeWorkspace() const {
  auto workspace = std::make_unique<SimbodyPlantWorkspace>(model_->default_state, num_mobilities_);
  // Warm-up: the first setAllMobilityForces sizes the State's force vector and the first realization
  // fills the cache; both may allocate, so do them here rather than in the loop.
  model_->applied_forces.setAllMobilityForces(workspace->state, workspace->mobility_forces);
  model_->system.realize(workspace->state, SimTK::Stage::Acceleration);
  return workspace;
}

void SimbodyPlant::CalcTimeDerivatives(const BlockContext& context, VectorView derivatives) const {
  auto& workspace = context.workspace<SimbodyPlantWorkspace>();
  const int n = num_mobilities_;
  const ConstVectorView x = context.continuous_state();
  const ConstVectorView tau = context.input(tau_);
  SimTK::State& state = workspace.state;
  SimTK::Vector& q = state.updQ();
  for (int i = 0; i < n; ++i) q[i] = x[i];
  SimTK::Vector& u = state.updU();
  for (int i = 0; i < n; ++i) u[i] = x[n + i];
  if (friction_) {
    friction_->Calc(x.tail(n), workspace.friction_force);
    for (int i = 0; i < n; ++i) workspace.mobility_forces[i] = tau[i] - workspace.friction_force[i];
  } else {
    for (int i = 0; i < n; ++i) workspace.mobility_forces[i] = tau[i];
  }
  model_->applied_forces.setAllMobilityForces(state, workspace.mobility_forces);
  model_->system.realize(state, SimTK::Stage::Acceleration);
  const SimTK::Vector& udot = state.getUDot();
  for (int i = 0; i < n; ++i) {
    derivatives[i] = x[n + i];
    derivatives[n + i] = udot[i];
  }
}

void SimbodyPlant::CalcPositions(const BlockContext& context, VectorView q) const {
  q = context.continuous_state().head(num_mobilities_);
}

void SimbodyPlant::CalcVelocities(const BlockContext& context, VectorView qdot) const {
  qdot = context.continuous_state().tail(num_mobilities_);
}

}  // namespace idlearn
