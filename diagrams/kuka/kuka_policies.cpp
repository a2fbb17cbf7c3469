#include "diagrams/kuka/kuka_policies.h"

#include <initializer_list>
#include <stdexcept>
#include <string>

namespace idlearn {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

Eigen::VectorXd Posture(std::initializer_list<double> q) {
  Eigen::VectorXd posture(kKukaJoints);
  int j = 0;
  for (const double value : q) posture[j++] = value;
  return posture;
}

}  // namespace

Eigen::Matrix<double, kKukaJoints, 1> KukaJointUpperLimitsRad() {
  Eigen::Matrix<double, kKukaJoints, 1> limits;
  limits << 170.0, 120.0, 170.0, 120.0, 170.0, 120.0, 170.0;
  return limits * kDegToRad;
}

Eigen::Matrix<double, kKukaJoints, 1> KukaJointVelocityLimitsRadPerSec() {
  Eigen::Matrix<double, kKukaJoints, 1> limits;
  limits << 110.0, 110.0, 128.0, 128.0, 204.0, 184.0, 184.0;
  return limits * kDegToRad;
}

Eigen::VectorXd KukaHomePosture() { return Posture({0.0, 0.3, 0.0, -0.9, 0.0, 0.6, 0.0}); }

// The paper (Section IV-B) runs "a pre-planned sequence of LQR policies ... if the end configuration of a policy is
// reached the next policy in the sequence is performed" and reports Tables II and III per policy I-IV, but it
// publishes neither the goals nor the weights. Our choice, in joint space [rad], joints 1..7 (roll joints 1, 3, 5, 7
// within +-2.167 rad, pitch joints 2, 4, 6 within +-1.294 rad: 0.8 rad inside the hard limits):
//   I   the pitch joints 2, 4, 6 only: reaching forward and low, upright with the wrist back, folded;
//   II  the roll joints 1, 5, 7 only (base and wrist rotations) with a fixed bent arm, both directions;
//   III the upper-arm twist (joint 3) in both directions combined with shoulder, elbow and wrist motions;
//   IV  all seven joints together over wide ranges (the most dynamic policy; five goals).
// Each starts within 0.4 rad of KukaHomePosture(); steps between consecutive goals (and from the last back to the
// first, for cycling) are at most 1.5 rad per joint, so with KukaPolicySettings the joint speeds stay well below
// the velocity limits. Elbow joint 4 is kept negative (bent), away from the stretched-arm singularity at 0.
std::vector<Eigen::VectorXd> KukaPolicyGoals(int policy) {
  switch (policy) {
    case 1:
      return {Posture({0.0, 0.6, 0.0, -0.7, 0.0, 0.8, 0.0}), Posture({0.0, 1.1, 0.0, -0.2, 0.0, 1.2, 0.0}),
              Posture({0.0, -0.3, 0.0, -1.2, 0.0, -0.3, 0.0}), Posture({0.0, 0.4, 0.0, -1.25, 0.0, 0.1, 0.0})};
    case 2:
      return {Posture({0.3, 0.4, 0.0, -1.0, 0.2, 0.5, -0.3}), Posture({1.5, 0.4, 0.0, -1.0, 1.2, 0.5, -1.5}),
              Posture({0.1, 0.4, 0.0, -1.0, -0.1, 0.5, -0.2}), Posture({-1.0, 0.4, 0.0, -1.0, -1.0, 0.5, 0.9})};
    case 3:
      return {Posture({0.0, 0.5, 0.3, -1.0, 0.0, 0.4, 0.0}), Posture({0.4, 0.8, 1.6, -0.6, -0.5, 0.8, 0.5}),
              Posture({-0.4, 0.2, 0.3, -1.2, 0.6, 0.0, -0.4}), Posture({0.0, 0.7, -1.0, -0.8, 0.2, 0.6, 0.3})};
    case 4:
      return {Posture({0.2, 0.3, -0.2, -0.9, 0.2, 0.6, 0.2}), Posture({1.4, 1.1, 0.8, -0.2, 1.2, 1.2, 1.4}),
              Posture({0.2, -0.2, 1.6, -1.25, 0.0, 0.0, 2.0}), Posture({-1.1, 0.5, 0.5, -0.6, -1.0, 0.8, 0.8}),
              Posture({-1.0, 1.0, -0.3, -1.1, -1.2, 0.0, -0.2})};
    default:
      throw std::invalid_argument("KukaPolicyGoals: policy must be 1, 2, 3 or 4 (the paper's I-IV), got " +
                                  std::to_string(policy));
  }
}

LqrPolicySequencer::Params KukaPolicySequencerParams(int policy, const KukaPolicySettings& settings) {
  LqrPolicySequencer::Params params;
  params.goals = KukaPolicyGoals(policy);
  params.position_weight = Eigen::VectorXd::Constant(1, settings.position_weight);
  params.velocity_weight = Eigen::VectorXd::Constant(1, settings.velocity_weight);
  params.effort_weight = Eigen::VectorXd::Constant(1, settings.effort_weight);
  params.max_acceleration = Eigen::VectorXd::Constant(1, settings.max_acceleration_rad_per_s2);
  params.position_tolerance = settings.position_tolerance_rad;
  params.velocity_tolerance = settings.velocity_tolerance_rad_per_sec;
  params.timeout_sec = settings.timeout_sec;
  params.period_sec = settings.period_sec;
  params.after_last_goal = settings.after_last_goal;
  return params;
}

}  // namespace idlearn
