#include "plants/simbody_plant.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "plants/simbody_model.h"

namespace idlearn {
namespace {

// Why the plant does not simply call realize(Stage::Acceleration): in Simbody 3.7 every call allocates
// (two SimTK::Vector temporaries in SimbodyMatterSubsystemRep::calcTreeForwardDynamicsOperator), and
// every public dynamics operator allocates too (calcAccelerationIgnoringConstraints 7 blocks,
// multiplyByMInv 6, calcM 10, calcSystemJacobian 4, multiplyBySystemJacobianTranspose 4, ...). Realizing
// up to Stage::Dynamics and reading cached kinematics (getBodyTransform, getHCol, getBodyMassProperties,
// getTotalCentrifugalForces, getRigidBodyForces, getMobilityForces) allocates nothing, so the plant
// assembles M udot = rhs from those and solves it with a preallocated Cholesky factorisation. The
// constructor checks the result against realize(Acceleration) (Simbody's articulated-body method).

/// Scratch memory of one Context: its own SimTK::State and the forward-dynamics buffers.
class SimbodyPlantWorkspace final : public BlockWorkspace {
 public:
  /// Uses `own_model` if given, else the plant's `shared_model` (only for single-threaded scratch use).
  SimbodyPlantWorkspace(std::unique_ptr<const SimbodyModel> own_model, const SimbodyModel* shared_model,
                        int num_mobilities)
      : owned_model(std::move(own_model)),
        model(owned_model ? owned_model.get() : shared_model),
        state(model->default_state),
        jacobian(Eigen::MatrixXd::Zero(6 * model->matter.getNumBodies(), num_mobilities)),
        mass_matrix(num_mobilities, num_mobilities),
        jacobian_transpose_inertia(num_mobilities, 6),
        generalized_force(num_mobilities),
        friction_force(Eigen::VectorXd::Zero(num_mobilities)),
        udot(num_mobilities),
        cholesky(num_mobilities) {
    if (model->tree_dynamics) tree.emplace(*model, num_mobilities);
  }

  /// This Context's own Simbody system (null for the plant's scratch evaluations, which use the plant's).
  std::unique_ptr<const SimbodyModel> owned_model;
  const SimbodyModel* model;
  SimTK::State state;
  /// Rows 6b..6b+5: spatial velocity [angular; linear] of body b's origin in Ground per unit u (J_b).
  Eigen::MatrixXd jacobian;
  Eigen::MatrixXd mass_matrix;
  Eigen::MatrixXd jacobian_transpose_inertia;  // J_b^T Phi_b
  /// In: tau - f(u). Out: the whole right-hand side of M udot = rhs.
  Eigen::VectorXd generalized_force;
  Eigen::VectorXd friction_force;
  Eigen::VectorXd udot;
  Eigen::LLT<Eigen::MatrixXd> cholesky;
  /// Scratch of the tree dynamics if the model supports them (SimbodyModel::tree_dynamics), else empty.
  std::optional<TreeDynamicsWorkspace> tree;
  /// The same for the plant's later model (LaterSimbodyModel), or null.
  std::unique_ptr<SimbodyPlantWorkspace> later;
};

void SetQU(SimTK::State& state, const double* q, const double* u, int n) {
  SimTK::Vector& state_q = state.updQ();
  for (int i = 0; i < n; ++i) state_q[i] = q[i];
  SimTK::Vector& state_u = state.updU();
  for (int i = 0; i < n; ++i) state_u[i] = u[i];
}

/// Solves M udot = rhs for the mass matrix and right-hand side in `ws`; false if M is not positive definite.
bool SolveForAcceleration(SimbodyPlantWorkspace& ws) {
  ws.cholesky.compute(ws.mass_matrix);
  if (ws.cholesky.info() != Eigen::Success) return false;
  ws.udot = ws.generalized_force;
  ws.cholesky.solveInPlace(ws.udot);
  return true;
}

/// Forward dynamics of the tree at positions `q` and speeds `u` (n each) for the generalized forces in
/// `ws.generalized_force`: M(q) udot = tau_in + f_elements + sum_b J_b^T (F_b - C_b), where F_b are the
/// body forces of the system's force elements (gravity, ...), C_b = Phi_b a_coriolis + gyroscopic the
/// velocity-dependent inertial forces, and M = sum_b J_b^T Phi_b J_b with Phi_b the spatial inertia of
/// body b about its origin, in Ground. A model with tree dynamics (a uniform gravity as its only force element,
/// pins, sliders and welds) computes all of it from q and u with CalcTreeForwardDynamics, without realizing a
/// Simbody State (the realizations are most of the cost of a Simbody evaluation); any other sets q and u into
/// `ws.state`, realizes it to Stage::Dynamics and reads the kinematics, inertias and forces cached there.
/// Writes ws.udot; returns false if M is not positive definite. Allocation-free.
bool ForwardDynamics(const SimbodyModel& model, const double* q, const double* u, SimbodyPlantWorkspace& ws) {
  if (ws.tree) {
    CalcTreeForwardDynamics(model, q, u, *ws.tree, ws.mass_matrix, ws.generalized_force);
    return SolveForAcceleration(ws);
  }
  const int n = static_cast<int>(ws.udot.size());
  SetQU(ws.state, q, u, n);
  const SimTK::State& s = ws.state;
  model.system.realize(s, SimTK::Stage::Dynamics);
  const int num_bodies = static_cast<int>(model.parent.size());
  const SimTK::Vector_<SimTK::SpatialVec>& body_forces = model.system.getRigidBodyForces(s, SimTK::Stage::Dynamics);
  const SimTK::Vector& mobility_forces = model.system.getMobilityForces(s, SimTK::Stage::Dynamics);
  for (int i = 0; i < n; ++i) ws.generalized_force[i] += mobility_forces[i];
  ws.mass_matrix.setZero();
  Eigen::Matrix<double, 6, 6> inertia;
  Eigen::Matrix<double, 6, 1> net_force;
  for (int b = 1; b < num_bodies; ++b) {  // rows of Ground (b = 0) stay zero
    const SimTK::MobilizedBodyIndex body_index(b);
    CalcBodyJacobianAndInertia(model, s, b, ws.jacobian, inertia);
    const auto J_b = ws.jacobian.middleRows<6>(6 * b);
    ws.jacobian_transpose_inertia.noalias() = J_b.transpose() * inertia;
    ws.mass_matrix.noalias() += ws.jacobian_transpose_inertia * J_b;
    const SimTK::SpatialVec& applied = body_forces[b];
    const SimTK::SpatialVec& inertial = model.matter.getTotalCentrifugalForces(s, body_index);
    for (int i = 0; i < 3; ++i) {
      net_force[i] = applied[0][i] - inertial[0][i];
      net_force[3 + i] = applied[1][i] - inertial[1][i];
    }
    ws.generalized_force.noalias() += J_b.transpose() * net_force;
  }
  return SolveForAcceleration(ws);
}

std::string Plural(int n, const char* what) { return std::to_string(n) + " " + what + (n == 1 ? "" : "s"); }

/// A fixed, deterministic configuration used by the construction checks (trial 0: the default q).
double TrialCoordinate(const SimTK::State& default_state, int trial, int i) {
  return trial == 0 ? default_state.getQ()[i] : (trial == 1 ? 0.3 + 0.11 * i : -0.7 + 0.05 * i);
}

/// Throws unless qdot = u for every mobilizer: N(q) = I at the default and two further configurations.
void CheckCoordinateRatesAreSpeeds(const SimbodyModel& model, const SimTK::State& default_state) {
  const int n = default_state.getNU();
  SimTK::State state = default_state;
  SimTK::Vector unit(n, 0.0);
  SimTK::Vector qdot(n, 0.0);
  for (int trial = 0; trial < 3; ++trial) {
    for (int i = 0; i < n; ++i) state.updQ()[i] = TrialCoordinate(default_state, trial, i);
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

/// A prepared model from `factory`; throws std::invalid_argument if it returns null.
std::unique_ptr<SimbodyModel> BuildPreparedModel(const SimbodyModelFactory& factory) {
  std::unique_ptr<SimbodyModel> model = factory ? factory() : nullptr;
  if (!model) throw std::invalid_argument("SimbodyPlant: the Simbody model factory must return a model");
  PrepareSimbodyModel(*model);
  return model;
}

}  // namespace

SimbodyPlant::SimbodyPlant(SimbodyModelFactory build_model, std::optional<JointFriction> friction,
                           std::optional<LaterSimbodyModel> later_model)
    : build_model_(std::move(build_model)), friction_(std::move(friction)) {
  std::unique_ptr<SimbodyModel> model = BuildPreparedModel(build_model_);
  const SimTK::State& state = model->default_state;
  const int nu = state.getNU();
  CheckCoordinateRatesAreSpeeds(*model, state);
  if (later_model) {
    if (!std::isfinite(later_model->from_time_sec)) {
      throw std::invalid_argument("SimbodyPlant: the later model's from_time_sec = " +
                                  std::to_string(later_model->from_time_sec) + " must be finite (s)");
    }
    build_later_model_ = std::move(later_model->build_model);
    later_model_time_sec_ = later_model->from_time_sec;
    std::unique_ptr<SimbodyModel> later = BuildPreparedModel(build_later_model_);
    if (later->default_state.getNU() != nu) {
      throw std::invalid_argument("SimbodyPlant: the later model has " +
                                  Plural(later->default_state.getNU(), "mobility") + " but the model has " +
                                  Plural(nu, "mobility"));
    }
    CheckCoordinateRatesAreSpeeds(*later, later->default_state);
    later_model_ = std::move(later);
  }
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

  // Self-check of the allocation-free forward dynamics against Simbody's at two configurations (of each
  // model).
  for (int check = 0; check < (later_model_ ? 4 : 2); ++check) {
    const int trial = 1 + check % 2;
    const double time_sec = check < 2 ? (later_model_ ? later_model_time_sec_ - 1.0 : 0.0) : later_model_time_sec_;
    Eigen::VectorXd q(nu), u(nu), tau(nu);
    for (int i = 0; i < nu; ++i) {
      q[i] = TrialCoordinate(model_->default_state, trial, i);
      u[i] = (trial == 1 ? 0.4 : -0.25) + 0.07 * i;
      tau[i] = (trial == 1 ? 1.5 : -2.0) + 0.3 * i;
    }
    const Eigen::VectorXd expected = CalcReferenceAcceleration(q, u, tau, time_sec);
    const Eigen::VectorXd actual = CalcAcceleration(q, u, tau, time_sec);
    const double error = (actual - expected).cwiseAbs().maxCoeff();
    if (!(error <= 1e-8 * (1.0 + expected.cwiseAbs().maxCoeff()))) {
      throw std::invalid_argument("SimbodyPlant: forward dynamics differs from Simbody's by " + std::to_string(error) +
                                  " (or the mass matrix is singular); the model uses a feature SimbodyPlant does "
                                  "not support (e.g. prescribed motion or a massless terminal body)");
    }
  }

  tau_ = DeclareInputPort("tau", nu);
  q_ = DeclareOutputPort("q", nu, &SimbodyPlant::CalcPositions, DependsOn::Nothing());
  qdot_ = DeclareOutputPort("qdot", nu, &SimbodyPlant::CalcVelocities, DependsOn::Nothing());
  DeclareContinuousState(default_state_);
  DeclareTimeDerivatives(&SimbodyPlant::CalcStateDerivatives);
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

void SimbodyPlant::CheckSize(const char* method, const char* what, Eigen::Index size) const {
  if (size != num_mobilities_) {
    throw std::invalid_argument("SimbodyPlant '" + name() + "': " + method + " needs " + what + " of size " +
                                std::to_string(num_mobilities_) + ", got " + std::to_string(size));
  }
}

void SimbodyPlant::CheckSizes(const char* method, Eigen::Index q_size, Eigen::Index u_size,
                              Eigen::Index tau_size) const {
  CheckSize(method, "q", q_size);
  CheckSize(method, "u", u_size);
  CheckSize(method, "tau", tau_size);
}

std::optional<double> SimbodyPlant::model_switch_time_sec() const {
  return later_model_ ? std::optional<double>(later_model_time_sec_) : std::nullopt;
}

const SimbodyModel& SimbodyPlant::ModelAt(double time_sec) const {
  return later_model_ && time_sec >= later_model_time_sec_ ? *later_model_ : *model_;
}

Eigen::MatrixXd SimbodyPlant::CalcMassMatrix(const Eigen::Ref<const Eigen::VectorXd>& q, double time_sec) const {
  CheckSize("CalcMassMatrix", "q", q.size());
  const int n = num_mobilities_;
  const SimbodyModel& model = ModelAt(time_sec);
  SimTK::State state = model.default_state;
  for (int i = 0; i < n; ++i) state.updQ()[i] = q[i];
  model.system.realize(state, SimTK::Stage::Position);
  SimTK::Matrix m;
  model.matter.calcM(state, m);
  Eigen::MatrixXd result(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) result(i, j) = m(i, j);
  }
  return result;
}

Eigen::VectorXd SimbodyPlant::CalcAcceleration(const Eigen::Ref<const Eigen::VectorXd>& q,
                                               const Eigen::Ref<const Eigen::VectorXd>& u,
                                               const Eigen::Ref<const Eigen::VectorXd>& tau, double time_sec) const {
  CheckSizes("CalcAcceleration", q.size(), u.size(), tau.size());
  const int n = num_mobilities_;
  const SimbodyModel& model = ModelAt(time_sec);
  SimbodyPlantWorkspace workspace(nullptr, &model, n);
  workspace.generalized_force = tau;
  if (friction_) {
    friction_->Calc(u, workspace.friction_force);
    workspace.generalized_force -= workspace.friction_force;
  }
  if (!ForwardDynamics(model, q.data(), u.data(), workspace))
    return Eigen::VectorXd::Constant(n, std::numeric_limits<double>::quiet_NaN());
  return workspace.udot;
}

Eigen::VectorXd SimbodyPlant::CalcReferenceAcceleration(const Eigen::Ref<const Eigen::VectorXd>& q,
                                                        const Eigen::Ref<const Eigen::VectorXd>& u,
                                                        const Eigen::Ref<const Eigen::VectorXd>& tau,
                                                        double time_sec) const {
  CheckSizes("CalcReferenceAcceleration", q.size(), u.size(), tau.size());
  const int n = num_mobilities_;
  const SimbodyModel& model = ModelAt(time_sec);
  SimTK::State state = model.default_state;
  SetQU(state, q.data(), u.data(), n);
  Eigen::VectorXd friction_force = Eigen::VectorXd::Zero(n);
  if (friction_) friction_->Calc(u, friction_force);
  SimTK::Vector mobility_forces(n);
  for (int i = 0; i < n; ++i) mobility_forces[i] = tau[i] - friction_force[i];
  model.applied_forces.setAllMobilityForces(state, mobility_forces);
  model.system.realize(state, SimTK::Stage::Acceleration);
  Eigen::VectorXd udot(n);
  for (int i = 0; i < n; ++i) udot[i] = state.getUDot()[i];
  return udot;
}

std::unique_ptr<BlockWorkspace> SimbodyPlant::MakeWorkspace() const {
  auto workspace = std::make_unique<SimbodyPlantWorkspace>(BuildPreparedModel(build_model_), nullptr, num_mobilities_);
  // Warm-up: the first realization fills the State's cache entries; do it here rather than in the loop.
  const Eigen::VectorXd q = default_state_.head(num_mobilities_);
  const Eigen::VectorXd u = default_state_.tail(num_mobilities_);
  workspace->generalized_force.setZero();
  ForwardDynamics(*workspace->model, q.data(), u.data(), *workspace);
  if (later_model_) {
    workspace->later =
        std::make_unique<SimbodyPlantWorkspace>(BuildPreparedModel(build_later_model_), nullptr, num_mobilities_);
    workspace->later->generalized_force.setZero();
    ForwardDynamics(*workspace->later->model, q.data(), u.data(), *workspace->later);
  }
  return workspace;
}

void SimbodyPlant::CalcStateDerivatives(const BlockContext& context, VectorView derivatives) const {
  auto& first_workspace = context.workspace<SimbodyPlantWorkspace>();
  auto& workspace =
      first_workspace.later && context.time_sec() >= later_model_time_sec_ ? *first_workspace.later : first_workspace;
  const int n = num_mobilities_;
  const ConstVectorView x = context.continuous_state();
  const ConstVectorView tau = context.input(tau_);
  if (friction_) {
    friction_->Calc(x.tail(n), workspace.friction_force);
    workspace.generalized_force = tau - workspace.friction_force;
  } else {
    workspace.generalized_force = tau;
  }
  derivatives.head(n) = x.tail(n);
  if (ForwardDynamics(*workspace.model, x.data(), x.data() + n, workspace)) {
    derivatives.tail(n) = workspace.udot;
  } else {
    derivatives.tail(n).setConstant(std::numeric_limits<double>::quiet_NaN());  // the integrator reports it
  }
}

void SimbodyPlant::CalcPositions(const BlockContext& context, VectorView q) const {
  q = context.continuous_state().head(num_mobilities_);
}

void SimbodyPlant::CalcVelocities(const BlockContext& context, VectorView qdot) const {
  qdot = context.continuous_state().tail(num_mobilities_);
}

}  // namespace idlearn
