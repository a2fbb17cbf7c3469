#include "blocks/lqr_policy_sequencer.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "blocks/framework/context.h"
#include "solvers/lqr.h"
#include "solvers/message_number.h"

namespace idlearn {
namespace {

constexpr const char* kBlock = "LqrPolicySequencer: ";

[[noreturn]] void Reject(const std::string& problem) { throw std::invalid_argument(kBlock + problem); }

/// The per-joint values of `values` (n values, or 1 shared), each checked by `valid`; `range` describes it.
template <class Valid>
Eigen::VectorXd PerJoint(const Eigen::VectorXd& values, int num_joints, const char* field, const char* range,
                         Valid valid) {
  if (values.size() != 1 && values.size() != num_joints) {
    Reject(std::string(field) + " must have 1 (shared) or " + std::to_string(num_joints) + " (per joint) values, got " +
           std::to_string(values.size()));
  }
  for (Eigen::Index j = 0; j < values.size(); ++j) {
    if (!valid(values[j])) {
      const std::string element = values.size() == 1 ? std::string(field) : field + ("[" + std::to_string(j) + "]");
      Reject(element + " must be " + range + ", got " + MessageNumber(values[j]));
    }
  }
  return values.size() == 1 ? Eigen::VectorXd::Constant(num_joints, values[0]) : values;
}

void CheckScalar(double value, bool valid, const char* field, const std::string& range) {
  if (!valid) Reject(std::string(field) + " must be " + range + ", got " + MessageNumber(value));
}

}  // namespace

LqrPolicySequencer::LqrPolicySequencer(const Params& params)
    : position_tolerance_(params.position_tolerance),
      velocity_tolerance_(params.velocity_tolerance),
      after_last_goal_(params.after_last_goal) {
  if (params.goals.empty()) Reject("goals must hold at least one goal, got none");
  num_joints_ = static_cast<int>(params.goals.front().size());
  if (num_joints_ < 1) Reject("goals[0] must have >= 1 joint value, got 0");
  goals_.resize(num_joints_, static_cast<Eigen::Index>(params.goals.size()));
  for (std::size_t i = 0; i < params.goals.size(); ++i) {
    const Eigen::VectorXd& goal = params.goals[i];
    if (goal.size() != num_joints_) {
      Reject("goals[" + std::to_string(i) + "] has " + std::to_string(goal.size()) + " values, expected " +
             std::to_string(num_joints_) + " (the size of goals[0])");
    }
    if (!goal.allFinite()) Reject("goals[" + std::to_string(i) + "] must be finite");
    goals_.col(static_cast<Eigen::Index>(i)) = goal;
  }
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  const auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  const Eigen::VectorXd qp =
      PerJoint(params.position_weight, num_joints_, "position_weight", "finite and > 0", positive);
  const Eigen::VectorXd qv =
      PerJoint(params.velocity_weight, num_joints_, "velocity_weight", "finite and >= 0", non_negative);
  const Eigen::VectorXd r = PerJoint(params.effort_weight, num_joints_, "effort_weight", "finite and > 0", positive);
  max_acceleration_ = PerJoint(params.max_acceleration, num_joints_, "max_acceleration",
                               "> 0 (+infinity for no clipping)", [](double v) { return v > 0.0; });
  CheckScalar(params.position_tolerance, positive(params.position_tolerance), "position_tolerance", "finite and > 0");
  CheckScalar(params.velocity_tolerance, positive(params.velocity_tolerance), "velocity_tolerance", "finite and > 0");
  CheckScalar(params.period_sec, positive(params.period_sec), "period_sec", "finite and > 0");
  CheckScalar(params.timeout_sec, std::isfinite(params.timeout_sec) && params.timeout_sec >= params.period_sec,
              "timeout_sec", "finite and >= period_sec (" + MessageNumber(params.period_sec) + ")");
  if (after_last_goal_ != AfterLastGoal::kHold && after_last_goal_ != AfterLastGoal::kCycle) {
    Reject("after_last_goal must be kHold or kCycle");
  }
  timeout_updates_ = std::max<std::int64_t>(1, std::llround(params.timeout_sec / params.period_sec));

  position_gain_.resize(num_joints_);
  velocity_gain_.resize(num_joints_);
  for (int j = 0; j < num_joints_; ++j) {
    const Eigen::RowVector2d gain = DoubleIntegratorLqrGain(qp[j], qv[j], r[j]);
    position_gain_[j] = gain(0);
    velocity_gain_[j] = gain(1);
  }

  q_ = DeclareInputPort("q", num_joints_);
  qdot_ = DeclareInputPort("qdot", num_joints_);
  DeclareOutputPort("qdd_desired", num_joints_, &LqrPolicySequencer::CalcDesiredAcceleration,
                    DependsOn::Inputs({q_, qdot_}));
  DeclareOutputPort("goal", num_joints_, &LqrPolicySequencer::CalcGoal, DependsOn::Nothing());
  DeclareOutputPort("goal_index", 1, &LqrPolicySequencer::CalcGoalIndex, DependsOn::Nothing());
  goal_index_ = DeclareDiscreteState("goal_index", Eigen::VectorXd::Zero(1));
  updates_in_goal_ = DeclareDiscreteState("updates_in_goal", Eigen::VectorXd::Zero(1));
  switches_ = DeclareDiscreteState("switches", Eigen::VectorXd::Zero(1));
  timeouts_ = DeclareDiscreteState("timeouts", Eigen::VectorXd::Zero(1));
  completed_sequences_ = DeclareDiscreteState("completed_sequences", Eigen::VectorXd::Zero(1));
  rejected_samples_ = DeclareDiscreteState("rejected_samples", Eigen::VectorXd::Zero(1));
  previous_qdd_desired_ = DeclareDiscreteState("previous_qdd_desired", Eigen::VectorXd::Zero(num_joints_));
  DeclarePeriodicUpdate(params.period_sec, &LqrPolicySequencer::Update);
}

int LqrPolicySequencer::CurrentGoal(const BlockContext& context) const {
  const double index = context.discrete_state(goal_index_)[0];
  return std::clamp(static_cast<int>(index), 0, num_goals() - 1);
}

bool LqrPolicySequencer::Command(const BlockContext& context, double* out) const {
  const auto q = context.input(q_);
  const auto qdot = context.input(qdot_);
  bool accepted = q.allFinite() && qdot.allFinite();
  if (accepted) {
    const auto goal = goals_.col(CurrentGoal(context));
    for (int j = 0; j < num_joints_; ++j) {
      const double feedback = -(position_gain_[j] * (q[j] - goal[j]) + velocity_gain_[j] * qdot[j]);
      out[j] = std::clamp(feedback, -max_acceleration_[j], max_acceleration_[j]);
      accepted = accepted && !std::isnan(out[j]);  // inf - inf of huge finite errors with unlimited a_max
    }
  }
  if (!accepted) {
    const auto previous = context.discrete_state(previous_qdd_desired_);
    for (int j = 0; j < num_joints_; ++j) out[j] = previous[j];
  }
  return accepted;
}

void LqrPolicySequencer::CalcDesiredAcceleration(const BlockContext& context, VectorView out) const {
  Command(context, out.data());
}

void LqrPolicySequencer::CalcGoal(const BlockContext& context, VectorView out) const {
  out = goals_.col(CurrentGoal(context));
}

void LqrPolicySequencer::CalcGoalIndex(const BlockContext& context, VectorView out) const {
  out[0] = static_cast<double>(CurrentGoal(context));
}

void LqrPolicySequencer::Update(const BlockContext& context, DiscreteValues& next) const {
  const bool accepted = Command(context, next.get(previous_qdd_desired_).data());
  if (!accepted) next.get(rejected_samples_)[0] += 1.0;

  const int index = CurrentGoal(context);
  const bool last = index == num_goals() - 1;
  const bool finished =
      after_last_goal_ == AfterLastGoal::kHold && last && context.discrete_state(completed_sequences_)[0] >= 1.0;
  if (finished) return;  // holding the final goal: nothing switches or times out any more

  bool reached = accepted;
  if (accepted) {
    const auto q = context.input(q_);
    const auto qdot = context.input(qdot_);
    const auto goal = goals_.col(index);
    for (int j = 0; j < num_joints_ && reached; ++j) {
      reached = std::abs(q[j] - goal[j]) < position_tolerance_ && std::abs(qdot[j]) < velocity_tolerance_;
    }
  }
  const double updates = context.discrete_state(updates_in_goal_)[0] + 1.0;  // this tick included
  const bool timed_out = !reached && updates >= static_cast<double>(timeout_updates_);
  if (!reached && !timed_out) {
    next.get(updates_in_goal_)[0] = updates;
    return;
  }
  if (timed_out) next.get(timeouts_)[0] += 1.0;
  if (last) {
    next.get(completed_sequences_)[0] += 1.0;
    if (after_last_goal_ == AfterLastGoal::kHold) {
      next.get(updates_in_goal_)[0] = updates;
      return;
    }
  }
  next.get(goal_index_)[0] = last ? 0.0 : static_cast<double>(index + 1);
  next.get(updates_in_goal_)[0] = 0.0;
  next.get(switches_)[0] += 1.0;
}

Eigen::VectorXd LqrPolicySequencer::Goal(int index) const {
  if (index < 0 || index >= num_goals()) {
    throw std::out_of_range(std::string(kBlock) + "goal index " + std::to_string(index) + " outside [0, " +
                            std::to_string(num_goals()) + ")");
  }
  return goals_.col(index);
}

Eigen::RowVector2d LqrPolicySequencer::Gain(int joint) const {
  if (joint < 0 || joint >= num_joints_) {
    throw std::out_of_range(std::string(kBlock) + "joint " + std::to_string(joint) + " outside [0, " +
                            std::to_string(num_joints_) + ")");
  }
  return Eigen::RowVector2d(position_gain_[joint], velocity_gain_[joint]);
}

int LqrPolicySequencer::GoalIndex(const Context& context) const {
  return static_cast<int>(context.discrete_state(*this, goal_index_)[0]);
}

std::int64_t LqrPolicySequencer::Switches(const Context& context) const {
  return static_cast<std::int64_t>(context.discrete_state(*this, switches_)[0]);
}

std::int64_t LqrPolicySequencer::Timeouts(const Context& context) const {
  return static_cast<std::int64_t>(context.discrete_state(*this, timeouts_)[0]);
}

std::int64_t LqrPolicySequencer::CompletedSequences(const Context& context) const {
  return static_cast<std::int64_t>(context.discrete_state(*this, completed_sequences_)[0]);
}

std::int64_t LqrPolicySequencer::RejectedSamples(const Context& context) const {
  return static_cast<std::int64_t>(context.discrete_state(*this, rejected_samples_)[0]);
}

}  // namespace idlearn
