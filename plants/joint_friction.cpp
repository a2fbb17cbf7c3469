#include "plants/joint_friction.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace idlearn {
namespace {

std::string FieldName(const std::string& field, const std::string& joint) {
  return "JointFriction::Params" + joint + "." + field;
}

void Validate(const JointFriction::Params& p, const std::string& joint) {
  const auto require = [&joint](double value, bool ok, const char* field, const char* range) {
    if (!ok || !std::isfinite(value)) {
      throw std::invalid_argument(FieldName(field, joint) + " = " + std::to_string(value) + " must be finite and " +
                                  range);
    }
  };
  require(p.viscous, p.viscous >= 0.0, "viscous", ">= 0 (N s/m)");
  require(p.coulomb, p.coulomb >= 0.0, "coulomb", ">= 0 (N)");
  require(p.static_friction, p.static_friction >= p.coulomb, "static_friction",
          (">= coulomb = " + std::to_string(p.coulomb) + " (N)").c_str());
  require(p.stribeck_velocity, p.stribeck_velocity > 0.0, "stribeck_velocity", "> 0 (m/s)");
  require(p.smoothing_velocity, p.smoothing_velocity > 0.0, "smoothing_velocity", "> 0 (m/s)");
}

}  // namespace

JointFriction::JointFriction() : JointFriction(Params{}) {}

JointFriction::JointFriction(const Params& params) : params_{params}, shared_(true) { Validate(params, ""); }

JointFriction::JointFriction(std::vector<Params> per_joint) : params_(std::move(per_joint)), shared_(false) {
  if (params_.empty()) throw std::invalid_argument("JointFriction: the per-joint coefficient list must not be empty");
  for (std::size_t j = 0; j < params_.size(); ++j) Validate(params_[j], "[joint " + std::to_string(j) + "]");
}

const JointFriction::Params& JointFriction::params(int joint) const {
  if (shared_) return params_.front();
  if (joint < 0 || joint >= static_cast<int>(params_.size())) {
    throw std::out_of_range("JointFriction::params: joint " + std::to_string(joint) + " outside [0, " +
                            std::to_string(params_.size()) + ")");
  }
  return params_[joint];
}

double JointFriction::Evaluate(const Params& p, double v) {
  const double r = v / p.stribeck_velocity;
  return p.viscous * v +
         (p.coulomb + (p.static_friction - p.coulomb) * std::exp(-r * r)) * std::tanh(v / p.smoothing_velocity);
}

void JointFriction::Calc(const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Ref<Eigen::VectorXd> force) const {
  if (force.size() != v.size() || (!shared_ && v.size() != static_cast<Eigen::Index>(params_.size()))) {
    throw std::invalid_argument(
        "JointFriction::Calc: velocity size " + std::to_string(v.size()) + " and force size " +
        std::to_string(force.size()) + " must be equal" +
        (shared_ ? std::string()
                 : " and equal to the " + std::to_string(params_.size()) + " joints with coefficients"));
  }
  if (shared_) {
    const Params& p = params_.front();
    for (Eigen::Index i = 0; i < v.size(); ++i) force[i] = Evaluate(p, v[i]);
  } else {
    for (Eigen::Index i = 0; i < v.size(); ++i) force[i] = Evaluate(params_[i], v[i]);
  }
}

}  // namespace idlearn
