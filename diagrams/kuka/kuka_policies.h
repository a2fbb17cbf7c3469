#pragma once
/// @file
/// The KUKA study's four LQR policy sequences I-IV (the paper's Section IV-B) as joint-space goals, with suggested
/// settings of the policy sequencer for the 1 kHz loop of a KUKA LWR 4+.

#include <Eigen/Core>
#include <vector>

#include "blocks/lqr_policy_sequencer.h"

namespace idlearn {

/// Joints of the KUKA LWR 4+.
inline constexpr int kKukaJoints = 7;
/// Smallest distance [rad] of every policy goal from each joint position limit.
inline constexpr double kKukaPolicyGoalMarginRad = 0.8;

/// Position limits of the KUKA LWR 4+ [rad]: +-170 deg (joints 1, 3, 5, 7), +-120 deg (joints 2, 4, 6); the upper
/// limits, the lower ones are their negatives (docs/kuka_lwr4_model.md, hard limits).
Eigen::Matrix<double, kKukaJoints, 1> KukaJointUpperLimitsRad();
/// Velocity limits of the KUKA LWR 4+ [rad/s]: 110, 110, 128, 128, 204, 184, 184 deg/s.
Eigen::Matrix<double, kKukaJoints, 1> KukaJointVelocityLimitsRadPerSec();

/// Suggested settings of LqrPolicySequencer for the KUKA policies in a 1 kHz loop. Per joint, the weights
/// give K = [4 1/s^2, 4 1/s]: a critically damped closed loop (s + 2)^2, settling to 1 cm-level errors in about
/// 4 s per goal; with the goals' steps of at most 1.5 rad (KukaPolicyGoals) and a_max = 4 rad/s^2, a double
/// integrator under this policy stays below 1.3 rad/s, under every joint's velocity limit (checked by a test).
struct KukaPolicySettings {
  double period_sec = 0.001;                     ///< control and switching period [s] (1 kHz)
  double position_weight = 16.0;                 ///< LQR qp, shared by the joints
  double velocity_weight = 8.0;                  ///< LQR qv
  double effort_weight = 1.0;                    ///< LQR r
  double max_acceleration_rad_per_s2 = 4.0;      ///< a_max of every joint
  double position_tolerance_rad = 0.01;          ///< eps_q, about 0.6 deg
  double velocity_tolerance_rad_per_sec = 0.02;  ///< eps_v
  double timeout_sec = 8.0;                      ///< about twice the settling time of the largest step
  /// kHold: each run ends at rest at its policy's final goal (the paper runs each policy as one experiment).
  LqrPolicySequencer::AfterLastGoal after_last_goal = LqrPolicySequencer::AfterLastGoal::kHold;
};

/// The start posture of every policy [rad]: elbow and wrist bent, away from singularities and limits; each policy's
/// first goal is within 0.4 rad of it.
Eigen::VectorXd KukaHomePosture();

/// The joint-space goals [rad] of policy `policy` (1..4 for the paper's I..IV), 4 or 5 goals of 7 values, each at
/// least kKukaPolicyGoalMarginRad inside every position limit, consecutive goals (and the last to the first) at
/// most 1.5 rad apart per joint. The paper does not publish its goals; these are our choice (see the source).
/// Throws std::invalid_argument naming the allowed range for any other `policy`.
std::vector<Eigen::VectorXd> KukaPolicyGoals(int policy);

/// LqrPolicySequencer parameters for policy `policy` with `settings`. Throws like KukaPolicyGoals.
LqrPolicySequencer::Params KukaPolicySequencerParams(int policy, const KukaPolicySettings& settings = {});

}  // namespace idlearn
