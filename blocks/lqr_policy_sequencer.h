#pragma once
/// @file
/// A pre-planned sequence of joint-space LQR policies (the KUKA study of the paper, Section IV-B).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "blocks/framework/block.h"

namespace idlearn {

class Context;

/// Drives n joints through a sequence of joint-space goals g^0, g^1, ... with one LQR policy per goal. Each joint
/// is a double integrator x_j = [q_j - g_j; qdot_j], u_j = qdd_j, with the gain K_j = DoubleIntegratorLqrGain(qp_j,
/// qv_j, r_j) (solvers/lqr.h), and the command is
///   qdd_desired_j = clip(-K_j x_j, -a_max_j, a_max_j)                                              [rad/s^2]
///
/// Inputs "q" [rad], "qdot" [rad/s] (n each). Outputs "qdd_desired" (n; reads both inputs: a state feedback,
/// direct feedthrough), "goal" (n, the current goal [rad]) and "goal_index" (1), both reading only state.
///
/// Periodic update every period_sec: the policy switches to the next goal when |q - g|_inf < position_tolerance
/// and |qdot|_inf < velocity_tolerance (both strict), or when the goal has been commanded for
/// round(timeout_sec / period_sec) updates (a timeout). Every goal change is a switch; a timeout also counts in
/// Timeouts(). The new goal is commanded from the next tick on. After the last goal the sequence either holds it
/// (AfterLastGoal::kHold, the default: the experiment ends at rest at its final posture) or cycles to the first
/// goal (kCycle); reaching (or timing out of) the last goal counts a completed sequence, and when holding, nothing
/// switches or times out afterwards.
///
/// A sample (q, qdot) with a non-finite value is rejected: the command of the previous update is held (zero before
/// the first update), it is counted in RejectedSamples(), and it cannot satisfy the tolerances (the timeout clock
/// still runs). NaN never reaches "qdd_desired". Per-tick calculations allocate nothing.
///
/// Discrete state, one named group each: "goal_index", "updates_in_goal", "switches", "timeouts",
/// "completed_sequences", "rejected_samples", "previous_qdd_desired" (n).
class LqrPolicySequencer final : public Block {
 public:
  /// What happens once the last goal is reached.
  enum class AfterLastGoal { kHold, kCycle };

  /// Parameters. Per-joint vectors have n values, or 1 value shared by every joint.
  struct Params {
    /// The goals in order, each n joint positions [rad]; n >= 1 is the size of the first goal.
    std::vector<Eigen::VectorXd> goals;
    /// LQR weight qp on (q - g)^2, > 0 [1/rad^2 relative to r].
    Eigen::VectorXd position_weight = Eigen::VectorXd::Constant(1, 16.0);
    /// LQR weight qv on qdot^2, >= 0.
    Eigen::VectorXd velocity_weight = Eigen::VectorXd::Constant(1, 8.0);
    /// LQR weight r on qdd^2, > 0.
    Eigen::VectorXd effort_weight = Eigen::VectorXd::Constant(1, 1.0);
    /// Acceleration limit a_max > 0 [rad/s^2] (+infinity: no clipping).
    Eigen::VectorXd max_acceleration = Eigen::VectorXd::Constant(1, 4.0);
    /// eps_q > 0 [rad]: a goal is reached when every |q_j - g_j| < eps_q ...
    double position_tolerance = 0.01;
    /// ... and every |qdot_j| < eps_v, eps_v > 0 [rad/s].
    double velocity_tolerance = 0.02;
    /// Time after which a goal not reached is left [s], finite and >= period_sec.
    double timeout_sec = 8.0;
    /// Period of the switching update [s], finite and > 0.
    double period_sec = 0.001;
    AfterLastGoal after_last_goal = AfterLastGoal::kHold;
  };

  /// Validates `params` and computes the gains. Throws std::invalid_argument naming the field and its allowed
  /// range (an empty goal list, goals of different sizes or non-finite, a per-joint vector of neither 1 nor n
  /// values, a weight, limit, tolerance, timeout or period out of range).
  explicit LqrPolicySequencer(const Params& params);

  int num_joints() const { return num_joints_; }
  int num_goals() const { return static_cast<int>(goals_.cols()); }
  /// Goal `index` (0-based) [rad]; throws std::out_of_range outside [0, num_goals()).
  Eigen::VectorXd Goal(int index) const;
  /// LQR gain [k_position 1/s^2, k_velocity 1/s] of `joint`; throws std::out_of_range outside [0, num_joints()).
  Eigen::RowVector2d Gain(int joint) const;
  /// The acceleration limits a_max [rad/s^2], one per joint.
  const Eigen::VectorXd& max_acceleration() const { return max_acceleration_; }
  /// Number of update periods a goal is commanded before it times out.
  std::int64_t timeout_updates() const { return timeout_updates_; }
  AfterLastGoal after_last_goal() const { return after_last_goal_; }

  /// Index of the goal commanded in `context`.
  int GoalIndex(const Context& context) const;
  /// Goal changes so far (reached or timed out).
  std::int64_t Switches(const Context& context) const;
  /// Goals left because of the timeout.
  std::int64_t Timeouts(const Context& context) const;
  /// Passes through the whole sequence completed (the last goal reached or timed out).
  std::int64_t CompletedSequences(const Context& context) const;
  /// Ticks whose (q, qdot) had a non-finite value.
  std::int64_t RejectedSamples(const Context& context) const;

 private:
  void CalcDesiredAcceleration(const BlockContext& context, VectorView out) const;
  void CalcGoal(const BlockContext& context, VectorView out) const;
  void CalcGoalIndex(const BlockContext& context, VectorView out) const;
  void Update(const BlockContext& context, DiscreteValues& next) const;
  /// Writes this tick's command into `out` (n values); returns false if the sample is rejected.
  bool Command(const BlockContext& context, double* out) const;
  int CurrentGoal(const BlockContext& context) const;

  int num_joints_;
  Eigen::MatrixXd goals_;  // n x num_goals, one goal per column
  Eigen::VectorXd position_gain_;
  Eigen::VectorXd velocity_gain_;
  Eigen::VectorXd max_acceleration_;
  double position_tolerance_;
  double velocity_tolerance_;
  std::int64_t timeout_updates_;
  AfterLastGoal after_last_goal_;
  InputPort q_;
  InputPort qdot_;
  DiscreteStateIndex goal_index_;
  DiscreteStateIndex updates_in_goal_;
  DiscreteStateIndex switches_;
  DiscreteStateIndex timeouts_;
  DiscreteStateIndex completed_sequences_;
  DiscreteStateIndex rejected_samples_;
  DiscreteStateIndex previous_qdd_desired_;
};

}  // namespace idlearn
