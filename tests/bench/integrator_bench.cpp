/// @file
/// Cost of one control interval (Reset + IntegrateTo) for each SUNDIALS method.

#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <memory>

#include "solvers/ode_integrator.h"

namespace idlearn {
namespace {

IntegratorSettings SettingsFor(IntegratorKind kind) {
  IntegratorSettings settings;
  settings.kind = kind;
  settings.relative_tolerance = 1e-8;
  settings.absolute_tolerance = 1e-8;
  return settings;
}

// Runs `interval_sec` intervals of the system held by `rhs` with torques set by `set_input(k)` before each.
template <int kSize, typename SetInput>
void RunIntervals(benchmark::State& state, IntegratorKind kind, const OdeRightHandSide& rhs,
                  std::array<double, kSize> x, double interval_sec, SetInput set_input) {
  std::unique_ptr<OdeIntegrator> integrator = MakeOdeIntegrator(kSize, rhs, SettingsFor(kind));
  std::int64_t k = 0;
  for (auto _ : state) {
    set_input(k);
    const double t = static_cast<double>(k) * interval_sec;
    integrator->Reset(t, x.data());
    integrator->IntegrateTo(t + interval_sec, x.data());
    benchmark::DoNotOptimize(x.data());
    ++k;
  }
  const IntegratorStatistics statistics = integrator->statistics();
  state.counters["steps"] = benchmark::Counter(static_cast<double>(statistics.steps) / static_cast<double>(k));
  state.counters["rhs"] = benchmark::Counter(static_cast<double>(statistics.rhs_evaluations) / static_cast<double>(k));
}

// 7 pendulums coupled to their neighbours by springs, damped, with a held torque each (14 states).
void BM_CoupledPendulums1ms(benchmark::State& state, IntegratorKind kind) {
  constexpr int kCount = 7;
  std::array<double, kCount> torque{};
  const OdeRightHandSide rhs = [&torque](double, const double* x, double* xdot) {
    for (int i = 0; i < kCount; ++i) {
      const double left = i > 0 ? x[i - 1] : 0.0;
      const double right = i + 1 < kCount ? x[i + 1] : 0.0;
      xdot[i] = x[kCount + i];
      xdot[kCount + i] = -9.81 * std::sin(x[i]) + 4.0 * (left - 2.0 * x[i] + right) - 0.3 * x[kCount + i] + torque[i];
    }
    return true;
  };
  std::array<double, 2 * kCount> x{};
  for (int i = 0; i < kCount; ++i) x[i] = 0.2 * (i + 1);
  RunIntervals<2 * kCount>(state, kind, rhs, x, 1e-3, [&torque](std::int64_t k) {
    for (int i = 0; i < kCount; ++i) torque[i] = 2.0 * std::sin(1e-3 * static_cast<double>(k) + i);
  });
}

// Planar point mass with viscous and smooth Coulomb friction per axis (4 states):
// v' = (u - 2 v - 1.0 tanh(v / 0.01)) / 5.
void BM_PlanarFriction10ms(benchmark::State& state, IntegratorKind kind) {
  std::array<double, 2> force{};
  const OdeRightHandSide rhs = [&force](double, const double* x, double* xdot) {
    for (int axis = 0; axis < 2; ++axis) {
      const double v = x[2 + axis];
      xdot[axis] = v;
      xdot[2 + axis] = (force[axis] - 2.0 * v - 1.0 * std::tanh(v / 0.01)) / 5.0;
    }
    return true;
  };
  RunIntervals<4>(state, kind, rhs, {0.0, 0.0, 0.0, 0.0}, 1e-2, [&force](std::int64_t k) {
    const double t = 1e-2 * static_cast<double>(k);
    force = {3.0 * std::cos(t), 3.0 * std::sin(2.0 * t)};
  });
}

BENCHMARK_CAPTURE(BM_CoupledPendulums1ms, arkode, IntegratorKind::kArkodeExplicit);
BENCHMARK_CAPTURE(BM_CoupledPendulums1ms, cvode_adams, IntegratorKind::kCvodeAdams);
BENCHMARK_CAPTURE(BM_CoupledPendulums1ms, cvode_bdf, IntegratorKind::kCvodeBdf);
BENCHMARK_CAPTURE(BM_PlanarFriction10ms, arkode, IntegratorKind::kArkodeExplicit);
BENCHMARK_CAPTURE(BM_PlanarFriction10ms, cvode_adams, IntegratorKind::kCvodeAdams);
BENCHMARK_CAPTURE(BM_PlanarFriction10ms, cvode_bdf, IntegratorKind::kCvodeBdf);

}  // namespace
}  // namespace idlearn
