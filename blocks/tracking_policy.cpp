#include "blocks/tracking_policy.h"

#include <cmath>
#include <stdexcept>

namespace idlearn {

TrackingPolicy::TrackingPolicy(int num_joints, double kp, double kd) : kp_(kp), kd_(kd) {
  if (!(kp >= 0.0) || !(kd >= 0.0) || !std::isfinite(kp) || !std::isfinite(kd)) {
    throw std::invalid_argument("TrackingPolicy: kp and kd must be finite and >= 0");
  }
  q_ref_ = DeclareInputPort("q_ref", num_joints);
  qdot_ref_ = DeclareInputPort("qdot_ref", num_joints);
  qdd_ref_ = DeclareInputPort("qdd_ref", num_joints);
  q_ = DeclareInputPort("q", num_joints);
  qdot_ = DeclareInputPort("qdot", num_joints);
  DeclareOutputPort("qdd_desired", num_joints, &TrackingPolicy::CalcDesiredAcceleration);
}

void TrackingPolicy::CalcDesiredAcceleration(const BlockContext& context, VectorView out) const {
  out = context.input(qdd_ref_) + kp_ * (context.input(q_ref_) - context.input(q_)) +
        kd_ * (context.input(qdot_ref_) - context.input(qdot_));
}

}  // namespace idlearn
