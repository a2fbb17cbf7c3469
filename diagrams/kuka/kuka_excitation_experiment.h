#pragma once
/// @file
/// The excitation experiment of the KUKA rigid-body fit: the arm tracks a sum of sines per joint and its measured
/// motion and commanded torque become samples for FitRigidBodyParameters.

#include <memory>

#include "blocks/finite_difference_estimator.h"
#include "blocks/framework/diagram.h"
#include "blocks/sinusoidal_trajectory.h"
#include "diagrams/kuka/kuka_fit_config.h"
#include "plants/chain_plant.h"
#include "solvers/rigid_body_parameter_fit.h"

namespace idlearn {

/// The excitation diagram, one control tick:
///   sum-of-sines reference (SinusoidalTrajectory, see KukaFitConfig) -> tracking law (TrackingPolicy on the
///   measured q, qdot) -> qdd_d -> rigid-body feedforward of the NOMINAL model KukaLwr4Chain() -> commanded torque
///   -> torque bias + noise -> true arm (KukaLwr4Chain(), friction per plant.friction.*) -> encoder noise -> finite
///   differences -> acceleration noise (std a + b |qdd|).
class KukaExcitationExperiment {
 public:
  /// Builds the diagram for `config` (throws std::invalid_argument for invalid parameters).
  explicit KukaExcitationExperiment(const KukaFitConfig& config);

  const Diagram& diagram() const { return *diagram_; }
  /// The reference trajectory of `config` (joint limits from KukaLwr4Chain()).
  static SinusoidalTrajectory ExcitationTrajectory(const KukaFitConfig& config);

  /// Simulates config.duration_sec (K ticks, the arm starting on the reference at t = 0) and returns K - 1 samples,
  /// sample s centred at tick k = s + 1: q = measured q[k], qdot = (q[k+1] - q[k-1]) / (2 dt), qdd = the measured
  /// (noisy) second difference (q[k+1] - 2 q[k] + q[k-1]) / dt^2 (which the estimator outputs at tick k + 1), and
  /// tau = (tau_c[k-1] + tau_c[k]) / 2 of the commanded torque tau_c (held over [t_k, t_k+1]), so that every field
  /// is centred at t_k (second-order consistent). Units rad, rad/s, rad/s^2, N m.
  InverseDynamicsSamples Run() const;

 private:
  KukaFitConfig config_;
  std::unique_ptr<Diagram> diagram_;
  const ChainPlant* plant_ = nullptr;
  const FiniteDifferenceEstimator* estimator_ = nullptr;
  const SinusoidalTrajectory* trajectory_ = nullptr;
  OutputPort measured_q_, measured_acceleration_, commanded_torque_;
};

}  // namespace idlearn
