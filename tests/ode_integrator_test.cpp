#include "solvers/ode_integrator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "solvers/arkode_explicit_integrator.h"
#include "solvers/cvode_integrator.h"
#include "tests/allocation_counter.h"
#include "tests/error_message_assertions.h"

namespace idlearn {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTickSec = 1e-3;

IntegratorSettings SettingsFor(IntegratorKind kind, double tolerance = 1e-8) {
  IntegratorSettings settings;
  settings.kind = kind;
  settings.relative_tolerance = tolerance;
  settings.absolute_tolerance = tolerance;
  return settings;
}

// Seven pendulums coupled by springs to their neighbours, with damping and a held torque u[i]:
// theta_i'' = -(g/l) sin(theta_i) + k (theta_{i-1} - 2 theta_i + theta_{i+1}) - c theta_i' + u_i.
struct CoupledPendulums {
  static constexpr int kCount = 7;
  std::array<double, kCount> torque{};
  void operator()(const double* x, double* xdot) const {
    for (int i = 0; i < kCount; ++i) {
      const double left = i > 0 ? x[i - 1] : 0.0;
      const double right = i + 1 < kCount ? x[i + 1] : 0.0;
      xdot[i] = x[kCount + i];
      xdot[kCount + i] = -9.81 * std::sin(x[i]) + 4.0 * (left - 2.0 * x[i] + right) - 0.3 * x[kCount + i] + torque[i];
    }
  }
};

class OdeIntegratorKindTest : public ::testing::TestWithParam<IntegratorKind> {};

// x'' = -w^2 x with x(0) = 1, x'(0) = 0 has the closed form x = cos(w t), x' = -w sin(w t).
TEST_P(OdeIntegratorKindTest, HarmonicOscillatorMatchesClosedFormWithResetEachTick) {
  const double w = 2.0 * kPi;
  auto integrator = MakeOdeIntegrator(
      2,
      [w](double, const double* x, double* xdot) {
        xdot[0] = x[1];
        xdot[1] = -w * w * x[0];
        return true;
      },
      SettingsFor(GetParam()));
  ASSERT_EQ(integrator->size(), 2);
  double x[2] = {1.0, 0.0};
  double max_error = 0.0;
  const int ticks = 10000;  // 10 s
  for (int k = 0; k < ticks; ++k) {
    integrator->Reset(k * kTickSec, x);
    const double t = (k + 1) * kTickSec;
    integrator->IntegrateTo(t, x);
    max_error = std::max(max_error, std::abs(x[0] - std::cos(w * t)));
    max_error = std::max(max_error, std::abs(x[1] + w * std::sin(w * t)) / w);
  }
  // Measured on 10 s: ARKODE 2e-13 (one step per tick); CVODE restarts at order 1 at every tick and
  // takes 6 (Adams) or 10 (BDF) steps per tick, accumulating 9e-5 (Adams) and 2.6e-4 (BDF).
  const double bound = GetParam() == IntegratorKind::kArkodeExplicit ? 1e-9
                       : GetParam() == IntegratorKind::kCvodeAdams   ? 3e-4
                                                                     : 1e-3;
  EXPECT_LT(max_error, bound) << IntegratorKindName(GetParam());
}

// x'' = u_k held over [k h, (k+1) h): exact solution is the piecewise quadratic
// x_{k+1} = x_k + v_k h + u_k h^2 / 2, v_{k+1} = v_k + u_k h.
TEST_P(OdeIntegratorKindTest, ZeroOrderHoldForcingMatchesPiecewiseQuadratic) {
  double held_input = 0.0;
  auto integrator = MakeOdeIntegrator(
      2,
      [&held_input](double, const double* x, double* xdot) {
        xdot[0] = x[1];
        xdot[1] = held_input;
        return true;
      },
      SettingsFor(GetParam()));
  double x[2] = {0.25, -0.5};
  long double exact_position = 0.25L;
  long double exact_velocity = -0.5L;
  const long double h = kTickSec;
  double max_error = 0.0;
  for (int k = 0; k < 10000; ++k) {
    held_input = std::sin(static_cast<double>(k));
    integrator->Reset(k * kTickSec, x);
    integrator->IntegrateTo((k + 1) * kTickSec, x);
    exact_position += exact_velocity * h + 0.5L * held_input * h * h;
    exact_velocity += held_input * h;
    max_error = std::max(max_error, static_cast<double>(std::abs(x[0] - exact_position)));
    max_error = std::max(max_error, static_cast<double>(std::abs(x[1] - exact_velocity)));
  }
  // Dormand-Prince is exact on quadratics (measured 3e-14, roundoff); CVODE measured 3e-8 (Adams), 3e-7 (BDF).
  const double bound = GetParam() == IntegratorKind::kArkodeExplicit ? 1e-9 : 1e-6;
  EXPECT_LT(max_error, bound) << IntegratorKindName(GetParam());
}

TEST_P(OdeIntegratorKindTest, RhsReturningFalseThrowsRuntimeErrorNamingMethod) {
  // The right-hand side fails from `failure_sec` on: at the first call, then in the middle of the tick.
  double failure_sec = 0.0;
  auto integrator = MakeOdeIntegrator(
      1,
      [&failure_sec](double t, const double* x, double* xdot) {
        xdot[0] = -x[0];
        return t < failure_sec;
      },
      SettingsFor(GetParam()));
  const std::string method = GetParam() == IntegratorKind::kArkodeExplicit ? "ARKODE" : "CVODE";
  for (double failure : {2.0, 2.0 + 0.5 * kTickSec}) {
    failure_sec = failure;
    double x[1] = {1.0};
    integrator->Reset(2.0, x);
    EXPECT_THROWS_MESSAGE(integrator->IntegrateTo(2.0 + kTickSec, x), std::runtime_error, method, "t = 2.00",
                          "returned false")
        << "right-hand side failing from t = " << failure;
  }
  // The integrator recovers after a Reset: x' = -x from x = 1 over one tick.
  failure_sec = 1e9;
  double x[1] = {1.0};
  integrator->Reset(3.0, x);
  integrator->IntegrateTo(3.0 + kTickSec, x);
  EXPECT_NEAR(x[0], std::exp(-kTickSec), 1e-7);
}

TEST_P(OdeIntegratorKindTest, RhsThrowingBecomesRuntimeError) {
  auto integrator = MakeOdeIntegrator(
      1, [](double, const double*, double*) -> bool { throw std::domain_error("plant exploded"); },
      SettingsFor(GetParam()));
  double x[1] = {1.0};
  integrator->Reset(0.0, x);
  ASSERT_THROWS_MESSAGE(integrator->IntegrateTo(kTickSec, x), std::runtime_error, "plant exploded");
}

TEST_P(OdeIntegratorKindTest, IntegrateToRejectsTimeNotAfterCurrentTime) {
  auto integrator = MakeOdeIntegrator(
      1,
      [](double, const double*, double* xdot) {
        xdot[0] = 1.0;
        return true;
      },
      SettingsFor(GetParam()));
  double x[1] = {0.0};
  integrator->Reset(1.0, x);
  EXPECT_THROW(integrator->IntegrateTo(1.0, x), std::invalid_argument);
  EXPECT_THROW(integrator->IntegrateTo(0.5, x), std::invalid_argument);
  integrator->IntegrateTo(1.5, x);
  EXPECT_NEAR(x[0], 0.5, 1e-12);
  // Continuing without a Reset is allowed.
  integrator->IntegrateTo(2.0, x);
  EXPECT_NEAR(x[0], 1.0, 1e-12);
}

TEST_P(OdeIntegratorKindTest, NoHeapAllocationInResetAndIntegrateTo) {
  CoupledPendulums pendulums;
  const OdeRightHandSide rhs = [&pendulums](double, const double* x, double* xdot) {
    pendulums(x, xdot);
    return true;
  };
  auto integrator = MakeOdeIntegrator(2 * CoupledPendulums::kCount, rhs, SettingsFor(GetParam()));
  std::array<double, 2 * CoupledPendulums::kCount> x{};
  for (int i = 0; i < CoupledPendulums::kCount; ++i) x[i] = 0.1 * (i + 1);
  std::int64_t allocations = 0;
  {
    testing::ScopedAllocationCounter counter;
    for (int k = 0; k < 100; ++k) {
      for (int i = 0; i < CoupledPendulums::kCount; ++i) pendulums.torque[i] = std::sin(0.1 * k + i);
      integrator->Reset(k * kTickSec, x.data());
      integrator->IntegrateTo((k + 1) * kTickSec, x.data());
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0) << IntegratorKindName(GetParam());
  EXPECT_TRUE(std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); }));
}

TEST_P(OdeIntegratorKindTest, StatisticsAccumulateAcrossResets) {
  auto integrator = MakeOdeIntegrator(
      2,
      [](double, const double* x, double* xdot) {
        xdot[0] = x[1];
        xdot[1] = -x[0];
        return true;
      },
      SettingsFor(GetParam()));
  const IntegratorStatistics initial = integrator->statistics();
  EXPECT_EQ(initial.steps, 0);
  EXPECT_EQ(initial.rhs_evaluations, 0);
  EXPECT_EQ(initial.resets, 0);
  double x[2] = {1.0, 0.0};
  IntegratorStatistics previous = initial;
  for (int k = 0; k < 50; ++k) {
    integrator->Reset(k * kTickSec, x);
    const IntegratorStatistics after_reset = integrator->statistics();
    EXPECT_EQ(after_reset.resets, k + 1);
    EXPECT_EQ(after_reset.steps, previous.steps);  // a reset neither adds nor clears steps
    EXPECT_EQ(after_reset.rhs_evaluations, previous.rhs_evaluations);
    integrator->IntegrateTo((k + 1) * kTickSec, x);
    const IntegratorStatistics current = integrator->statistics();
    EXPECT_GT(current.steps, previous.steps);
    EXPECT_GT(current.rhs_evaluations, previous.rhs_evaluations);
    previous = current;
  }
  EXPECT_GE(previous.steps, 50);
  EXPECT_GE(previous.rhs_evaluations, previous.steps);
}

INSTANTIATE_TEST_SUITE_P(OdeIntegrator, OdeIntegratorKindTest,
                         ::testing::Values(IntegratorKind::kArkodeExplicit, IntegratorKind::kCvodeAdams,
                                           IntegratorKind::kCvodeBdf),
                         [](const ::testing::TestParamInfo<IntegratorKind>& info) {
                           return IntegratorKindName(info.param);
                         });

// x' = A x with A = [[-5000.5, 4999.5], [4999.5, -5000.5]] has eigenvalues -1 (along (1, 1)) and -1e4
// (along (1, -1)); from x(0) = (2, 0): x1 = e^-t + e^-1e4t, x2 = e^-t - e^-1e4t.
OdeRightHandSide StiffLinearRhs() {
  return [](double, const double* x, double* xdot) {
    xdot[0] = -5000.5 * x[0] + 4999.5 * x[1];
    xdot[1] = 4999.5 * x[0] - 5000.5 * x[1];
    return true;
  };
}

double StiffError(double t, const double* x) {
  const double slow = std::exp(-t);
  const double fast = std::exp(-1e4 * t);
  return std::max(std::abs(x[0] - (slow + fast)), std::abs(x[1] - (slow - fast)));
}

TEST(OdeIntegratorStiffTest, BdfIntegratesStiffLinearSystemWithFewSteps) {
  auto bdf = MakeOdeIntegrator(2, StiffLinearRhs(), SettingsFor(IntegratorKind::kCvodeBdf));
  auto explicit_rk = MakeOdeIntegrator(2, StiffLinearRhs(), SettingsFor(IntegratorKind::kArkodeExplicit));
  double x_bdf[2] = {2.0, 0.0};
  double x_rk[2] = {2.0, 0.0};
  bdf->Reset(0.0, x_bdf);
  explicit_rk->Reset(0.0, x_rk);
  double max_error = 0.0;
  for (int k = 1; k <= 100; ++k) {  // 10 s in outputs of 0.1 s, without restarting
    const double t = 0.1 * k;
    bdf->IntegrateTo(t, x_bdf);
    explicit_rk->IntegrateTo(t, x_rk);
    max_error = std::max(max_error, StiffError(t, x_bdf));
  }
  EXPECT_LT(max_error, 1e-6);
  EXPECT_LT(StiffError(10.0, x_rk), 1e-6);
  // Dormand-Prince's real stability interval is about [-3.3, 0], so h < 3.3e-4 s (3e4 steps); BDF is
  // not stability-limited (measured 416 steps and 514 right-hand sides, error 9e-8).
  EXPECT_LT(bdf->statistics().steps, 1000);
  EXPECT_GT(explicit_rk->statistics().steps, 25000);
}

TEST(OdeIntegratorStiffTest, BdfWithResetEachTickStaysAccurateAndCheap) {
  auto bdf = MakeOdeIntegrator(2, StiffLinearRhs(), SettingsFor(IntegratorKind::kCvodeBdf));
  double x[2] = {2.0, 0.0};
  double max_error = 0.0;
  const int ticks = 1000;  // 1 s
  for (int k = 0; k < ticks; ++k) {
    bdf->Reset(k * kTickSec, x);
    const double t = (k + 1) * kTickSec;
    bdf->IntegrateTo(t, x);
    max_error = std::max(max_error, StiffError(t, x));
  }
  // Measured: error 9e-6 (during the fast transient), 5.8 steps per tick.
  EXPECT_LT(max_error, 5e-5);
  EXPECT_LT(bdf->statistics().steps, 15 * ticks);
}

TEST(OdeIntegratorKindNameTest, ParseRoundTripsEveryKind) {
  EXPECT_EQ(ParseIntegratorKind("arkode"), IntegratorKind::kArkodeExplicit);
  EXPECT_EQ(ParseIntegratorKind("cvode_adams"), IntegratorKind::kCvodeAdams);
  EXPECT_EQ(ParseIntegratorKind("cvode_bdf"), IntegratorKind::kCvodeBdf);
  for (IntegratorKind kind :
       {IntegratorKind::kArkodeExplicit, IntegratorKind::kCvodeAdams, IntegratorKind::kCvodeBdf}) {
    EXPECT_EQ(ParseIntegratorKind(IntegratorKindName(kind)), kind);
  }
}

TEST(OdeIntegratorKindNameTest, ParseRejectsUnknownNameListingAllowedNames) {
  ASSERT_THROWS_MESSAGE(ParseIntegratorKind("rk4"), std::invalid_argument, "rk4", "arkode", "cvode_adams", "cvode_bdf");
}

// Expects MakeOdeIntegrator to throw std::invalid_argument mentioning `parameter`.
void ExpectRejected(int size, OdeRightHandSide rhs, const IntegratorSettings& settings, const std::string& parameter) {
  EXPECT_THROWS_MESSAGE(MakeOdeIntegrator(size, std::move(rhs), settings), std::invalid_argument, parameter);
}

TEST(OdeIntegratorFactoryTest, RejectsInvalidArgumentsNamingTheParameter) {
  const OdeRightHandSide rhs = [](double, const double*, double* xdot) {
    xdot[0] = 0.0;
    return true;
  };
  for (IntegratorKind kind :
       {IntegratorKind::kArkodeExplicit, IntegratorKind::kCvodeAdams, IntegratorKind::kCvodeBdf}) {
    const IntegratorSettings good = SettingsFor(kind);
    ExpectRejected(0, rhs, good, "size");
    ExpectRejected(-3, rhs, good, "size");
    ExpectRejected(1, OdeRightHandSide(), good, "rhs");
    for (double bad : {0.0, -1e-8, std::nan("")}) {
      IntegratorSettings settings = good;
      settings.relative_tolerance = bad;
      ExpectRejected(1, rhs, settings, "relative_tolerance");
      settings = good;
      settings.absolute_tolerance = bad;
      ExpectRejected(1, rhs, settings, "absolute_tolerance");
    }
    IntegratorSettings settings = good;
    settings.max_steps_per_interval = 0;
    ExpectRejected(1, rhs, settings, "max_steps_per_interval");
    EXPECT_EQ(MakeOdeIntegrator(3, rhs, good)->size(), 3);
  }
}

TEST(OdeIntegratorFactoryTest, MakesTheRequestedClass) {
  const OdeRightHandSide rhs = [](double, const double*, double* xdot) {
    xdot[0] = 0.0;
    return true;
  };
  EXPECT_NE(dynamic_cast<ArkodeExplicitIntegrator*>(
                MakeOdeIntegrator(1, rhs, SettingsFor(IntegratorKind::kArkodeExplicit)).get()),
            nullptr);
  EXPECT_NE(dynamic_cast<CvodeIntegrator*>(MakeOdeIntegrator(1, rhs, SettingsFor(IntegratorKind::kCvodeAdams)).get()),
            nullptr);
  EXPECT_NE(dynamic_cast<CvodeIntegrator*>(MakeOdeIntegrator(1, rhs, SettingsFor(IntegratorKind::kCvodeBdf)).get()),
            nullptr);
}

}  // namespace
}  // namespace idlearn
