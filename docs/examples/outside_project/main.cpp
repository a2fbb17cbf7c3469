// A block of its own in a small diagram, built against the installed idlearn package: a first-order
// low-pass filter y[k+1] = y[k] + a (u[k] - y[k]) driven by a unit step, checked against the closed form
// y[k] = 1 - (1 - a)^k, and a first-order plant x' = (u - x) / T (continuous state) fed by the filter.

#include <idlearn/idlearn.h>

#include <cmath>
#include <cstdio>
#include <vector>

namespace {

using idlearn::Block;
using idlearn::BlockContext;
using idlearn::DependsOn;
using idlearn::DiscreteValues;
using idlearn::VectorView;

/// y[k+1] = y[k] + a (u[k] - y[k]), output y[k] (no direct feedthrough).
class LowPassFilter final : public Block {
 public:
  LowPassFilter(double gain, double period_sec) : gain_(gain) {
    u_ = DeclareInputPort("u", 1);
    y_ = DeclareDiscreteState("y", Eigen::VectorXd::Zero(1));
    DeclareOutputPort("y", 1, &LowPassFilter::CalcOutput, DependsOn::Nothing());
    DeclarePeriodicUpdate(period_sec, &LowPassFilter::Update);
  }

 private:
  void CalcOutput(const BlockContext& context, VectorView y) const { y = context.discrete_state(y_); }
  void Update(const BlockContext& context, DiscreteValues& next) const {
    const double y = context.discrete_state(y_)[0];
    next.get(y_)[0] = y + gain_ * (context.input(u_)[0] - y);
  }
  double gain_;
  idlearn::InputPort u_;
  idlearn::DiscreteStateIndex y_;
};

/// x' = (u - x) / T, output x.
class FirstOrderLag final : public Block {
 public:
  explicit FirstOrderLag(double time_constant_sec) : time_constant_sec_(time_constant_sec) {
    u_ = DeclareInputPort("u", 1);
    DeclareContinuousState(Eigen::VectorXd::Zero(1));
    DeclareTimeDerivatives(&FirstOrderLag::CalcDerivatives);
    DeclareOutputPort(
        "x", 1, [](const BlockContext& c, VectorView x) { x = c.continuous_state(); }, DependsOn::Nothing());
  }

 private:
  void CalcDerivatives(const BlockContext& context, VectorView xdot) const {
    xdot[0] = (context.input(u_)[0] - context.continuous_state()[0]) / time_constant_sec_;
  }
  double time_constant_sec_;
  idlearn::InputPort u_;
};

}  // namespace

int main() {
  constexpr double kPeriod = 0.01, kGain = 0.2, kTimeConstant = 0.5;
  idlearn::DiagramBuilder builder;
  auto& step = builder.Add<idlearn::ConstantSource>("step", Eigen::VectorXd::Ones(1));
  auto& filter = builder.Add<LowPassFilter>("filter", kGain, kPeriod);
  auto& lag = builder.Add<FirstOrderLag>("lag", kTimeConstant);
  builder.Connect(step.output("value"), filter.input("u"));
  builder.Connect(filter.output("y"), lag.input("u"));
  const idlearn::Diagram diagram = builder.Build();

  idlearn::Simulator simulator(diagram);
  idlearn::SignalLogger log(101);
  log.AddSignal(filter.output("y"), "y");
  log.AddSignal(lag.output("x"), "x");
  simulator.AddMonitor([&log](const idlearn::Context& context) { log.Record(context); });
  simulator.Initialize();
  simulator.AdvanceTo(1.0);

  double worst = 0.0;
  for (int k = 0; k < log.rows(); ++k) {
    worst = std::fmax(worst, std::fabs(log.Signal("y")(k, 0) - (1.0 - std::pow(1.0 - kGain, k))));
  }
  const double x_final = log.Signal("x")(log.rows() - 1, 0);
  std::printf("rows %d (t = 0 .. %.2f s), max |y - closed form| = %.3g, x(1 s) = %.6f\n", log.rows(),
              log.data()(log.rows() - 1, 0), worst, x_final);
  const bool ok = log.rows() == 101 && worst < 1e-12 && x_final > 0.5 && x_final < 1.0;
  std::printf("low-pass filter: %s\n", ok ? "OK" : "MISMATCH");
  return ok ? 0 : 1;
}
