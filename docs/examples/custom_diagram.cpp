// A user's own diagram in C++ (no YAML): the planar point mass under CONST control, with a block of
// the user's own, a torque limiter, between the controller and the plant. Built by CMake as
// build/bin/custom_diagram_example and run by the test suite (it exits non-zero if a check fails).

#include <cstdio>
#include <memory>

#include "blocks/adder.h"
#include "blocks/finite_difference_estimator.h"
#include "blocks/framework/block.h"
#include "blocks/framework/diagram_builder.h"
#include "blocks/framework/signal_logger.h"
#include "blocks/framework/simulator.h"
#include "blocks/models/diagonal_inertia_model.h"
#include "blocks/noise_injector.h"
#include "blocks/offset_adapter.h"
#include "blocks/rbd_feedforward.h"
#include "blocks/sinusoidal_trajectory.h"
#include "blocks/tracking_policy.h"
#include "plants/planar_point_mass_plant.h"

namespace {

using namespace idlearn;

/// The user's block: clamps every torque component to [-limit, limit] (direct feedthrough, no state).
class TorqueLimiter final : public Block {
 public:
  TorqueLimiter(int size, double limit) : limit_(limit) {
    tau_in_ = DeclareInputPort("tau_in", size);
    DeclareOutputPort("tau_out", size, &TorqueLimiter::CalcLimited);
  }

 private:
  void CalcLimited(const BlockContext& context, VectorView out) const {
    out = context.input(tau_in_).cwiseMax(-limit_).cwiseMin(limit_);
  }
  double limit_;
  InputPort tau_in_;
};

}  // namespace

int main() {
  constexpr int kJoints = 2;
  constexpr double kPeriod = 0.01;  // 100 Hz
  constexpr double kLimit = 8.0;    // N
  DiagramBuilder builder;
  auto& reference = builder.Add<SinusoidalTrajectory>("reference", SinusoidalTrajectory::PlanarFigureEight());
  auto& plant = builder.Add<PlanarPointMassPlant>("plant", PlanarPointMassPlant::Params{});
  auto& noise = builder.Add<NoiseInjector>("noise", NoiseInjector::GaussianNoise(kJoints, 1e-5));
  auto& estimator = builder.Add<FiniteDifferenceEstimator>("estimator", kJoints, kPeriod);
  auto& policy = builder.Add<TrackingPolicy>("policy", kJoints, 4.0, 4.0);
  auto model = std::make_shared<DiagonalInertiaModel>(Eigen::VectorXd::Constant(kJoints, 2.5));
  auto& feedforward = builder.Add<RbdFeedforward>("feedforward", model);
  auto& offset = builder.Add<OffsetAdapter>("offset", kJoints, 0.5, 1.0, kPeriod);
  auto& sum = builder.Add<Adder>("sum", 2, kJoints);
  auto& limiter = builder.Add<TorqueLimiter>("limiter", kJoints, kLimit);

  builder.Connect(plant.output("q"), noise.input("signal"));
  builder.Connect(noise.output("corrupted"), estimator.input("q"));
  builder.Connect(reference.output("q_ref"), policy.input("q_ref"));
  builder.Connect(reference.output("qdot_ref"), policy.input("qdot_ref"));
  builder.Connect(reference.output("qdd_ref"), policy.input("qdd_ref"));
  builder.Connect(noise.output("corrupted"), policy.input("q"));
  builder.Connect(estimator.output("qdot"), policy.input("qdot"));
  builder.Connect(noise.output("corrupted"), feedforward.input("q"));
  builder.Connect(estimator.output("qdot"), feedforward.input("qdot"));
  builder.Connect(policy.output("qdd_desired"), feedforward.input("qdd_desired"));
  builder.Connect(policy.output("qdd_desired"), offset.input("qdd_desired"));
  builder.Connect(estimator.output("qdd_actual"), offset.input("qdd_actual"));
  builder.Connect(feedforward.output("tau_rbd"), sum.input("u0"));
  builder.Connect(offset.output("w"), sum.input("u1"));
  builder.Connect(sum.output("sum"), limiter.input("tau_in"));
  builder.Connect(limiter.output("tau_out"), plant.input("tau"));
  const Diagram diagram = builder.Build();  // every wiring error would surface here

  Simulator simulator(diagram);
  Context& context = simulator.context();
  Eigen::VectorXd q0(kJoints), v0(kJoints), a0(kJoints);
  reference.Evaluate(0.0, q0, v0, a0);
  plant.SetState(context, q0, v0);                  // start on the reference...
  estimator.SetInitialMotion(context, q0, v0, a0);  // ...with a matching difference history
  context.SetRandomSeed(7);

  SignalLogger log(500);
  log.AddSignal(reference.output("q_ref"), "q_ref");
  log.AddSignal(plant.output("q"), "q");
  log.AddSignal(limiter.output("tau_out"), "tau");
  simulator.AddMonitor([&log](const Context& c) { log.Record(c); });
  simulator.Initialize();
  simulator.AdvanceTo(5.0);

  const double error = (log.Signal("q_ref") - log.Signal("q")).cwiseAbs().mean();
  const double peak_torque = log.Signal("tau").cwiseAbs().maxCoeff();
  std::printf("ticks %d, mean |q_ref - q| = %.5f m, peak |tau| = %.3f N (limit %.1f N)\n", log.rows(), error,
              peak_torque, kLimit);
  const bool ok = log.rows() == 500 && peak_torque <= kLimit && error < 0.05;
  if (!ok) std::printf("FAILED: expected 500 ticks, peak |tau| <= limit and mean error < 0.05 m\n");
  return ok ? 0 : 1;
}
