#pragma once
/// @file
/// A desired joint trajectory made of sinusoids, with exact velocity and acceleration.

#include <Eigen/Core>
#include <vector>

#include "blocks/framework/block.h"

namespace idlearn {

/// Outputs "q_ref", "qdot_ref", "qdd_ref" at the Context's time (no inputs, no state):
///   q_ref_i(t) = offset_i + sum_j amplitude_ij sin(2 pi frequency_ij t + phase_ij)
/// and its exact first and second derivatives.
class SinusoidalTrajectory final : public Block {
 public:
  /// One sinusoid of one joint: amplitude [m or rad], frequency [Hz], phase [rad].
  struct Term {
    int joint;
    double amplitude;
    double frequency_hz;
    double phase_rad;
  };
  /// The planar study's 5 s figure eight: x = 0.4 sin(2 pi 0.2 t), y = 0.2 sin(2 pi 0.4 t) [m].
  static SinusoidalTrajectory PlanarFigureEight();

  /// Throws std::invalid_argument if a term names a joint outside [0, offsets.size()) or is not finite.
  SinusoidalTrajectory(const Eigen::VectorXd& offsets, std::vector<Term> terms);
  SinusoidalTrajectory(const SinusoidalTrajectory& other) : SinusoidalTrajectory(other.offsets_, other.terms_) {}

  /// Evaluates position, velocity and acceleration at `t_sec` (allocation-free with sized outputs).
  void Evaluate(double t_sec, Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> qdot,
                Eigen::Ref<Eigen::VectorXd> qdd) const;
  int num_joints() const { return static_cast<int>(offsets_.size()); }

 private:
  void CalcPosition(const BlockContext& context, VectorView out) const;
  void CalcVelocity(const BlockContext& context, VectorView out) const;
  void CalcAcceleration(const BlockContext& context, VectorView out) const;
  /// Derivative `order` (0, 1, 2) of the trajectory at `t_sec`.
  void EvaluateDerivative(double t_sec, int order, double* out) const;

  Eigen::VectorXd offsets_;
  std::vector<Term> terms_;
};

}  // namespace idlearn
