// The provided scenarios with injected sensor faults (faults.*) and the measurement gate (gate.*): without
// the gate a NaN burst stops the run and +1 m spikes ruin the tracking; with it the run finishes, its error
// stays within 2x of the clean run, every bad sample is counted once by the gate and none reaches a learner.

#include <gtest/gtest.h>

#include <cstdio>

#include "diagrams/kuka/kuka_config.h"
#include "diagrams/kuka/kuka_scenario.h"
#include "diagrams/planar/planar_config.h"
#include "diagrams/planar/planar_scenario.h"

namespace idlearn {
namespace {

PlanarConfig Planar(ControllerVariant variant) {
  PlanarConfig config;
  config.variant = variant;
  config.noise_std = 1e-4;
  config.learning_rate = 0.1;
  return config;
}

/// NaN bursts and dropouts (NaN for 5 ticks) and +1 m spikes, seeded.
SensorFaultInjector::Params EveryKindOfFault() {
  SensorFaultInjector::Params faults;
  faults.nan_probability = 0.01;
  faults.spike_probability = 0.01;
  faults.spike_size = 1.0;
  faults.dropout_probability = 0.005;
  faults.dropout_ticks = 5;
  return faults;
}

MeasurementGate::Params Gate() {
  MeasurementGate::Params gate;
  gate.enabled = true;
  gate.noise_allowance = 5e-4;  // 5 noise std
  return gate;
}

TEST(SensorFaultsScenarioTest, PlanarRunsSurviveFaultsBehindTheGateWithin2xOfTheCleanError) {
  for (ControllerVariant variant : {ControllerVariant::kConst, ControllerVariant::kGpConst}) {
    SCOPED_TRACE(VariantName(variant));
    const PlanarRunResult clean = PlanarScenario(Planar(variant)).Run();
    ASSERT_TRUE(clean.status.ok());

    PlanarConfig faulty = Planar(variant);
    faulty.faults = EveryKindOfFault();
    const PlanarRunResult unguarded = PlanarScenario(faulty).Run();
    EXPECT_FALSE(unguarded.status.ok()) << "a NaN position reaches the torque without the gate";

    faulty.gate = Gate();
    const PlanarRunResult gated = PlanarScenario(faulty).Run();
    ASSERT_TRUE(gated.status.ok()) << gated.status.reason;
    EXPECT_GT(gated.gate_replaced_samples, 10);
    EXPECT_EQ(gated.rejected_samples, 0) << "no bad sample reaches a learner";
    EXPECT_LE(gated.tracking_error_position, 2.0 * clean.tracking_error_position);
    if (variant == ControllerVariant::kGpConst) {
      EXPECT_GT(gated.untrusted_samples, gated.gate_replaced_samples);
    }
    std::printf("%s: clean %.6g m, with faults behind the gate %.6g m (%lld replaced, %lld relocks)\n",
                VariantName(variant).c_str(), clean.tracking_error_position, gated.tracking_error_position,
                static_cast<long long>(gated.gate_replaced_samples), static_cast<long long>(gated.gate_relocks));
  }
}

TEST(SensorFaultsScenarioTest, PlanarSpikesOnlyRuinTheGpWithoutTheGateAndNotWithIt) {
  const PlanarRunResult clean = PlanarScenario(Planar(ControllerVariant::kGpConst)).Run();
  PlanarConfig spiky = Planar(ControllerVariant::kGpConst);
  spiky.faults.spike_probability = 0.01;
  const PlanarRunResult unguarded = PlanarScenario(spiky).Run();
  spiky.gate = Gate();
  const PlanarRunResult gated = PlanarScenario(spiky).Run();
  ASSERT_TRUE(gated.status.ok());
  if (unguarded.status.ok()) {
    EXPECT_GT(unguarded.tracking_error_position, 2.0 * clean.tracking_error_position);
  }
  std::printf("GP+CONST, +1 m spikes: clean %.6g m, without the gate %.6g m (%s), with it %.6g m\n",
              clean.tracking_error_position, unguarded.tracking_error_position,
              unguarded.status.ok() ? "ok" : "stopped", gated.tracking_error_position);
  EXPECT_LE(gated.tracking_error_position, 2.0 * clean.tracking_error_position);
  EXPECT_GT(gated.gate_replaced_samples, 0);
}

TEST(SensorFaultsScenarioTest, TheGateChangesNothingOnACleanRun) {
  PlanarConfig config = Planar(ControllerVariant::kGpConst);
  const PlanarRunResult plain = PlanarScenario(config).Run();
  config.gate = Gate();
  const PlanarRunResult gated = PlanarScenario(config).Run();
  EXPECT_EQ(gated.gate_replaced_samples, 0);
  EXPECT_EQ(gated.untrusted_samples, 0);
  EXPECT_EQ(gated.tracking_error_position, plain.tracking_error_position);  // bit for bit
  EXPECT_EQ(gated.mean_abs_gp_feedforward, plain.mean_abs_gp_feedforward);
}

TEST(SensorFaultsScenarioTest, KukaRunSurvivesNaNBurstsBehindTheGate) {
  KukaConfig config;
  config.variant = ControllerVariant::kGpConst;
  config.duration_sec = 1.0;
  const KukaRunResult clean = KukaScenario(config).Run();
  ASSERT_TRUE(clean.status.ok());
  config.faults.nan_probability = 0.01;
  config.faults.dropout_probability = 0.002;
  EXPECT_FALSE(KukaScenario(config).Run().status.ok());
  config.gate = Gate();
  config.gate.max_acceleration = 200.0;  // rad/s^2
  config.gate.noise_allowance = 1e-3;    // rad
  const KukaRunResult gated = KukaScenario(config).Run();
  ASSERT_TRUE(gated.status.ok()) << gated.status.reason;
  EXPECT_GT(gated.gate_replaced_samples, 0);
  EXPECT_EQ(gated.rejected_samples, 0);
  EXPECT_LE(gated.tracking_error_acceleration, 2.0 * clean.tracking_error_acceleration);
}

}  // namespace
}  // namespace idlearn
