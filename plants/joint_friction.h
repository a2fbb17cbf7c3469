#pragma once
/// @file
/// Smooth viscous + Coulomb + Stribeck joint friction, a pure function of joint velocity (Eigen only).
///
/// Per joint, f(v) = b v + (Fc + (Fs - Fc) exp(-(v / vs)^2)) tanh(v / v_eps), which has the sign of v
/// (it opposes motion: a plant applies tau - f(v)). Units are those of the joint: for a prismatic joint
/// f in N and v in m/s (b in N s/m); for a revolute joint f in N m and v in rad/s (b in N m s/rad).
/// The defaults suit a 5 kg planar point mass moving at about 0.5 m/s: b = 2.0 N s/m, Fc = 1.0 N,
/// Fs = 1.5 N, vs = 0.1 m/s, v_eps = 0.01 m/s.

#include <Eigen/Core>
#include <vector>

namespace idlearn {

/// Smooth joint friction f(v) = b v + (Fc + (Fs - Fc) exp(-(v/vs)^2)) tanh(v/v_eps), per joint.
/// Either one set of coefficients shared by every joint (any number of joints) or one set per joint.
/// Immutable after construction; Calc() is allocation-free and thread-safe.
class JointFriction {
 public:
  /// Coefficients of one joint (units for a prismatic joint; N -> N m, m -> rad for a revolute one).
  struct Params {
    double viscous = 2.0;              ///< b, N s/m, >= 0
    double coulomb = 1.0;              ///< Fc, N, >= 0 (friction level at speeds well above vs)
    double static_friction = 1.5;      ///< Fs, N, >= Fc (breakaway level, reached near |v| ~ a few v_eps)
    double stribeck_velocity = 0.1;    ///< vs, m/s, > 0 (speed over which Fs decays to Fc)
    double smoothing_velocity = 0.01;  ///< v_eps, m/s, > 0 (width of the tanh that replaces sign(v))
  };

  /// Default coefficients (Params{}) shared by every joint.
  JointFriction();
  /// Shares `params` by every joint. Throws std::invalid_argument naming the field and its allowed
  /// range if a coefficient is negative, non-finite, vs or v_eps is not > 0, or Fs < Fc.
  explicit JointFriction(const Params& params);
  /// One set of coefficients per joint (`per_joint.size()` >= 1 joints). Throws std::invalid_argument
  /// as above (naming the joint index) or for an empty list.
  explicit JointFriction(std::vector<Params> per_joint);

  /// Writes f(v) per joint into `force` (same size as `v`), in N (N m) for v in m/s (rad/s).
  /// Precondition: force.size() == v.size(), and v.size() == num_joints() when per-joint coefficients
  /// were given; throws std::invalid_argument otherwise. Allocation-free (except when throwing).
  void Calc(const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Ref<Eigen::VectorXd> force) const;

  /// Number of joints with their own coefficients, or 0 if one set is shared by any number of joints.
  int num_joints() const { return shared_ ? 0 : static_cast<int>(params_.size()); }
  /// Coefficients of joint `joint` (the shared set if num_joints() == 0). Throws std::out_of_range.
  const Params& params(int joint = 0) const;

 private:
  static double Evaluate(const Params& p, double v);
  std::vector<Params> params_;
  bool shared_;
};

}  // namespace idlearn
