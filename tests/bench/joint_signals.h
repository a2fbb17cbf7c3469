#pragma once
/// @file
/// Recorded joint signals of the kind the KUKA study feeds its learners, and a block that replays them.

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <memory>
#include <random>

#include "blocks/framework/block.h"
#include "blocks/framework/block_context.h"
#include "blocks/models/inverse_dynamics_model.h"

namespace idlearn::bench {

constexpr double kSignalTickSec = 0.001;  // 1 kHz, as the KUKA loop
constexpr int kSignalSamples = 4000;      // 4 s of signals, cycled

/// Sinusoidal joint motion at 1 kHz, a noisy measured acceleration, and the applied torque = model torque
/// + friction/gravity-like error + noise (joints x samples each). tau[k] is what the point of tick k pairs
/// with the acceleration measured at tick k + 1.
struct JointSignals {
  Eigen::MatrixXd q, qdot, qdd_desired, qdd_actual, tau;

  JointSignals(const InverseDynamicsModel& model, int samples = kSignalSamples) {
    const int j = model.num_joints(), s = samples;
    std::mt19937 rng(7);
    std::normal_distribution<double> noise(0.0, 1.0);
    q.resize(j, s), qdot.resize(j, s), qdd_desired.resize(j, s), qdd_actual.resize(j, s), tau.resize(j, s);
    for (int k = 0; k < s; ++k) {
      const double t = k * kSignalTickSec;
      for (int i = 0; i < j; ++i) {
        const double w = 1.0 + 0.3 * i, phase = 0.4 * i, amplitude = 0.5;
        q(i, k) = amplitude * std::sin(w * t + phase);
        qdot(i, k) = amplitude * w * std::cos(w * t + phase);
        qdd_desired(i, k) = -amplitude * w * w * std::sin(w * t + phase);
        qdd_actual(i, k) = qdd_desired(i, k) * 1.05 + 0.1 * noise(rng);
      }
    }
    std::unique_ptr<BlockWorkspace> workspace = model.MakeWorkspace();
    Eigen::VectorXd torque(j);
    for (int k = 0; k < s; ++k) {
      model.CalcTorque(q.col(k), qdot.col(k), qdd_actual.col((k + 1) % s), torque, workspace.get());
      for (int i = 0; i < j; ++i) {
        tau(i, k) = torque(i) + 2.0 * std::tanh(20.0 * qdot(i, k)) + 0.5 * std::sin(q(i, k)) + 0.05 * noise(rng);
      }
    }
  }
  int joints() const { return static_cast<int>(q.rows()); }
  int samples() const { return static_cast<int>(q.cols()); }
};

/// Outputs "q", "qdot", "qdd_desired", "qdd_actual", "tau": column (tick mod samples) of the signals.
class SignalSource final : public Block {
 public:
  explicit SignalSource(const JointSignals& signals) {
    for (const auto& [name, table] :
         {std::pair{"q", &signals.q}, std::pair{"qdot", &signals.qdot}, std::pair{"qdd_desired", &signals.qdd_desired},
          std::pair{"qdd_actual", &signals.qdd_actual}, std::pair{"tau", &signals.tau}}) {
      const Eigen::MatrixXd* t = table;
      DeclareOutputPort(
          name, static_cast<int>(t->rows()),
          [t](const BlockContext& c, VectorView out) { out = t->col(static_cast<int>(c.tick() % t->cols())); },
          DependsOn::Nothing());
    }
  }
};

}  // namespace idlearn::bench
