#pragma once
/// @file
/// Generic block with continuous state (q, u) wrapping a Simbody multibody system (no Simbody headers).
///
/// Friction: optional JointFriction per plant, f(u) = b u + (Fc + (Fs - Fc) exp(-(u/vs)^2)) tanh(u/v_eps)
/// per mobility, subtracted from the input: the system is driven by tau - f(u). Units per joint: N and
/// m/s (prismatic; b in N s/m) or N m and rad/s (revolute; b in N m s/rad). See plants/joint_friction.h.

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <optional>

#include "blocks/framework/block.h"
#include "blocks/framework/context.h"
#include "plants/joint_friction.h"

namespace idlearn {

struct SimbodyModel;  // plants/simbody_model.h, visible only to plants/*.cpp

/// Builds a fresh, identical Simbody model each call (bodies, mobilizers, force elements).
using SimbodyModelFactory = std::function<std::unique_ptr<SimbodyModel>()>;

/// A second model that replaces a SimbodyPlant's model from `from_time_sec` on (Context time >=
/// from_time_sec), with the same mobilities, e.g. the same arm with a payload welded to its flange. The
/// state (q, u) carries over unchanged; each Context's workspace holds both systems, so switching
/// re-realizes nothing.
struct LaterSimbodyModel {
  SimbodyModelFactory build_model;
  double from_time_sec = 0.0;  ///< s, finite
};

/// A Simbody plant as a block. Continuous state x = (q, u), size 2n for n mobilities, with qdot = u
/// (only joints whose generalized speeds are the coordinate rates: pin, slider, ...).
/// Input "tau" (n): generalized forces (N or N m) held over each tick. Outputs "q" (n) and "qdot" (n):
/// the current positions and velocities; they read no input (DependsOn::Nothing()), so the plant breaks
/// algebraic loops. Derivatives: (u, udot) with M(q) udot + c(q, u) = tau - f(u) + (forces of the
/// model's force elements, e.g. gravity).
///
/// Concrete plants (PlanarPointMassPlant, ...) pass a factory of their SimbodyModel (built in their
/// .cpp) to the protected constructor; Simbody types never appear in public headers. Each Context's
/// workspace holds its own SimTK::System and State, updated in place and never copied per call: a Simbody
/// System keeps per-call scratch of its own (the force subsystem's task points at the State being
/// realized), so Contexts running in parallel threads must not share one.
class SimbodyPlant : public Block {
 public:
  ~SimbodyPlant() override;

  /// Number of mobilities n (= number of q = number of u).
  int num_mobilities() const { return num_mobilities_; }
  InputPort tau_input() const { return tau_; }
  OutputPort q_output() const { return q_; }
  OutputPort qdot_output() const { return qdot_; }
  /// The friction subtracted from tau, or nullptr if the plant has none.
  const JointFriction* friction() const { return friction_ ? &*friction_ : nullptr; }

  /// The Simbody system's default state (q, u), size 2n (also the block's default continuous state).
  Eigen::VectorXd DefaultState() const;
  /// Sets q (m or rad, size n) and u (m/s or rad/s, size n) of this plant in `context`.
  /// Throws std::invalid_argument on a size mismatch or a foreign Context.
  void SetState(Context& context, const Eigen::Ref<const Eigen::VectorXd>& q,
                const Eigen::Ref<const Eigen::VectorXd>& u) const;
  /// Sets only q (size n), keeping u. Throws std::invalid_argument on a size mismatch.
  void SetPositions(Context& context, const Eigen::Ref<const Eigen::VectorXd>& q) const;
  /// Sets only u (size n), keeping q. Throws std::invalid_argument on a size mismatch.
  void SetVelocities(Context& context, const Eigen::Ref<const Eigen::VectorXd>& u) const;
  /// Current q of this plant in `context` (a view into the Context).
  ConstVectorView GetPositions(const Context& context) const;
  /// Current u (= qdot) of this plant in `context` (a view into the Context).
  ConstVectorView GetVelocities(const Context& context) const;

  /// The time (s) from which the plant uses its later model (LaterSimbodyModel), or nullopt if it has one
  /// model only.
  std::optional<double> model_switch_time_sec() const;

  /// Simbody's mass matrix M(q) (n x n, kg or kg m^2, via SimbodyMatterSubsystem::calcM) of the model in
  /// effect at `time_sec` (s; matters only with a later model). Allocates; for tests and setup, not for
  /// the control loop. Throws std::invalid_argument if q.size() != n.
  Eigen::MatrixXd CalcMassMatrix(const Eigen::Ref<const Eigen::VectorXd>& q, double time_sec = 0.0) const;
  /// udot (m/s^2 or rad/s^2) at (q, u) under generalized forces tau, friction included, for the model in
  /// effect at `time_sec`: the same allocation-free computation as CalcStateDerivatives, in a temporary
  /// workspace (so this call allocates). Throws std::invalid_argument on a size mismatch (all of size n).
  Eigen::VectorXd CalcAcceleration(const Eigen::Ref<const Eigen::VectorXd>& q,
                                   const Eigen::Ref<const Eigen::VectorXd>& u,
                                   const Eigen::Ref<const Eigen::VectorXd>& tau, double time_sec = 0.0) const;
  /// The same udot from Simbody's own forward dynamics (realize(Stage::Acceleration), the articulated-body
  /// method): an independent second method for tests. Allocates. Throws std::invalid_argument on a size
  /// mismatch.
  Eigen::VectorXd CalcReferenceAcceleration(const Eigen::Ref<const Eigen::VectorXd>& q,
                                            const Eigen::Ref<const Eigen::VectorXd>& u,
                                            const Eigen::Ref<const Eigen::VectorXd>& tau, double time_sec = 0.0) const;

  /// One SimTK::System and State per Context (two with a later model), from the default state.
  std::unique_ptr<BlockWorkspace> MakeWorkspace() const override;
  /// Writes (u, udot) for the state in `context` and the held input tau: solves M(q) udot = tau - f(u) +
  /// (force elements) - (Coriolis, centrifugal, gyroscopic) with a preallocated Cholesky factorisation
  /// (Simbody's realize(Acceleration) allocates on every call). M and the right-hand side come, for a model
  /// whose only force element is a uniform gravity and whose mobilizers are pins, sliders and welds (e.g.
  /// ChainPlant's), from the model's constant tree data and (q, u) alone (no Simbody realization: about 3x
  /// cheaper); otherwise q and u are set into the workspace State in place, which is realized to
  /// Stage::Dynamics. Both are checked against realize(Acceleration) at construction. Allocation-free. Writes NaN into
  /// udot if M(q) is not positive definite (the integrator then reports the failure). Uses the later model once the
  /// Context's time reaches its from_time_sec. Declared as this block's time derivatives; the framework calls it
  /// through Block::CalcTimeDerivatives().
  void CalcStateDerivatives(const BlockContext& context, VectorView derivatives) const;

 protected:
  /// Takes ownership of `model` (bodies and force elements already added) and realizes its topology.
  /// `friction`, if given, is applied to every mobility (shared coefficients or exactly n per-joint
  /// sets). Throws std::invalid_argument if the system has no mobilities, constraints, auxiliary
  /// continuous state (z), nq != nu, a mobilizer with qdot != u (N(q) != I checked at the default and
  /// two further configurations), a per-joint friction list of the wrong size, or if the allocation-free
  /// forward dynamics disagrees with Simbody's realize(Acceleration) at two test states (e.g. prescribed
  /// motion, or a massless terminal body making M singular).
  /// `build_model` is called once here and once per Context (workspace). `later_model`, if given, is
  /// checked the same way, and also throws std::invalid_argument if its number of mobilities differs or
  /// its from_time_sec is not finite.
  SimbodyPlant(SimbodyModelFactory build_model, std::optional<JointFriction> friction,
               std::optional<LaterSimbodyModel> later_model = std::nullopt);

 private:
  void CheckSize(const char* method, const char* what, Eigen::Index size) const;
  /// CheckSize for q, u and tau of `method`.
  void CheckSizes(const char* method, Eigen::Index q_size, Eigen::Index u_size, Eigen::Index tau_size) const;
  void CalcPositions(const BlockContext& context, VectorView q) const;
  void CalcVelocities(const BlockContext& context, VectorView qdot) const;
  /// model_ before the switch time, later_model_ from it on.
  const SimbodyModel& ModelAt(double time_sec) const;

  SimbodyModelFactory build_model_;
  std::unique_ptr<const SimbodyModel> model_;
  SimbodyModelFactory build_later_model_;
  std::unique_ptr<const SimbodyModel> later_model_;  ///< null without a later model
  double later_model_time_sec_ = 0.0;
  std::optional<JointFriction> friction_;
  int num_mobilities_ = 0;
  Eigen::VectorXd default_state_;
  InputPort tau_;
  OutputPort q_;
  OutputPort qdot_;
};

}  // namespace idlearn
