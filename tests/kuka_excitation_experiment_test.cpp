#include "diagrams/kuka/kuka_excitation_experiment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <stdexcept>

#include "diagrams/kuka/kuka_fit.h"
#include "diagrams/kuka/kuka_policies.h"
#include "plants/kuka_lwr4_model.h"
#include "plants/provided_robots.h"
#include "solvers/rigid_body_regressor.h"
#include "tests/error_message_assertions.h"

namespace idlearn {
namespace {

/// A short, fast-exciting experiment without noise or friction.
KukaFitConfig CleanConfig() {
  KukaFitConfig config;
  config.duration_sec = 3.0;
  config.base_frequency_hz = 0.4;
  config.disturbances.friction_enabled = false;
  config.disturbances.torque_bias_nm = 0.0;
  config.disturbances.torque_noise_std_nm = 0.0;
  config.disturbances.acceleration_noise_std = 0.0;
  config.disturbances.acceleration_noise_relative_std = 0.0;
  config.integrator.relative_tolerance = 1e-10;
  config.integrator.absolute_tolerance = 1e-10;
  return config;
}

/// Per-joint RMS of the rows of `m` (joints x samples).
Eigen::VectorXd RowRms(const Eigen::MatrixXd& m) {
  return (m.array().square().rowwise().sum() / static_cast<double>(m.cols())).sqrt();
}

/// Torques of `chain` (Newton-Euler, independent of Simbody) at the samples' states, columns from `first`.
Eigen::MatrixXd Torques(const RigidBodyChain& chain, const InverseDynamicsSamples& s, int first) {
  Eigen::MatrixXd tau(s.q.rows(), s.num_samples() - first);
  for (int k = first; k < s.num_samples(); ++k) {
    tau.col(k - first) = CalcInverseDynamics(chain, s.q.col(k), s.qdot.col(k), s.qdd.col(k));
  }
  return tau;
}

TEST(KukaExcitationExperimentTest, ReferenceStaysInsideTheLimitsWithTheMargin) {
  KukaFitConfig config;
  config.amplitude_rad = 1.5;  // capped by the limits at joints 2, 4, 6
  const SinusoidalTrajectory trajectory = KukaExcitationExperiment::ExcitationTrajectory(config);
  const RigidBodyChain chain = KukaLwr4Chain();
  const Eigen::VectorXd home = KukaHomePosture();
  Eigen::VectorXd q(7), qdot(7), qdd(7), lowest = home, highest = home;
  for (double t = 0.0; t < 60.0; t += 0.01) {
    trajectory.Evaluate(t, q, qdot, qdd);
    lowest = lowest.cwiseMin(q);
    highest = highest.cwiseMax(q);
  }
  for (int i = 0; i < 7; ++i) {
    EXPECT_GE(lowest[i], chain.joints[i].position_lower + config.limit_margin_rad - 1e-12) << i;
    EXPECT_LE(highest[i], chain.joints[i].position_upper - config.limit_margin_rad + 1e-12) << i;
    EXPECT_GT(highest[i] - lowest[i], 0.8) << i;  // every joint moves
  }
}

TEST(KukaExcitationExperimentTest, CleanSamplesMatchTheTrueArmsInverseDynamics) {
  const KukaFitConfig config = CleanConfig();
  const InverseDynamicsSamples samples = KukaExcitationExperiment(config).Run();
  ASSERT_EQ(samples.num_samples(), 2999);
  ASSERT_EQ(samples.q.rows(), 7);
  // Noise-free and frictionless, the commanded torque is the applied one: the centred samples agree with an
  // independent Newton-Euler model of the true arm up to the O(dt^2) of the differences.
  const Eigen::VectorXd error = RowRms(samples.tau - Torques(KukaLwr4Chain(), samples, 0));
  const Eigen::VectorXd scale = RowRms(samples.tau);
  for (int j = 0; j < 7; ++j) EXPECT_LT(error[j], 1e-3 * scale[j] + 1e-4) << "joint " << j + 1;
}

TEST(KukaExcitationExperimentTest, CleanFitRecoversTheTrueTorquesOnHeldOutData) {
  KukaFitConfig config = CleanConfig();
  config.prior_weight = 1e-8;
  const KukaFitRunResult result = RunKukaFit(config);
  const RigidBodyFitResult& fit = result.fit;
  ASSERT_EQ(fit.num_held_out_samples, 600);
  // The held-out samples (the last 20 %), through the fitted and the true chain.
  const InverseDynamicsSamples samples = KukaExcitationExperiment(config).Run();
  const int first = fit.num_training_samples;
  const Eigen::MatrixXd truth = Torques(KukaLwr4Chain(), samples, first);
  const Eigen::VectorXd error = RowRms(Torques(fit.fitted_chain, samples, first) - truth);
  const Eigen::VectorXd scale = RowRms(truth);
  const Eigen::VectorXd start_error = RowRms(Torques(result.start_chain, samples, first) - truth);
  for (int j = 0; j < 7; ++j) {
    EXPECT_LT(error[j], 1e-3 * scale[j]) << "joint " << j + 1;
    EXPECT_LT(fit.held_out_rmse[j], 1e-3 * scale[j]) << "joint " << j + 1;
    EXPECT_NEAR(start_error[j], 0.3 * scale[j], 1e-9 * scale[j]);  // the start predicts 1.3 x the torque
  }
}

TEST(KukaExcitationExperimentTest, NoisyFitWithFrictionBeatsTheStartingModel) {
  KukaFitConfig config;  // default noise, friction on, masses x 1.3
  config.duration_sec = 3.0;
  config.base_frequency_hz = 0.4;
  const KukaFitRunResult result = RunKukaFit(config);
  const RigidBodyFitResult& fit = result.fit;
  ASSERT_EQ(fit.held_out_rmse.size(), 7);
  // Over all joints the fit wins clearly; per joint on the gravity-loaded joints 2 and 4, where the 30 % mass error
  // dominates. The distal joints' torques are dominated by the friction the model lacks, and 3 s are too short for
  // their fitted parameters to generalise (the 30 s default run improves every joint but joint 1, see the report).
  for (int j : {1, 3}) EXPECT_LT(fit.held_out_rmse[j], 0.5 * fit.nominal_held_out_rmse[j]) << "joint " << j + 1;
  EXPECT_LT(fit.held_out_rmse.norm(), 0.5 * fit.nominal_held_out_rmse.norm());
  EXPECT_GT(fit.iterations, 0);
}

TEST(KukaExcitationExperimentTest, NonFiniteSamplesAreRejectedByTheFit) {
  KukaFitConfig config = CleanConfig();
  config.duration_sec = 0.1;
  config.disturbances.acceleration_noise_relative_std = 1e308;  // overflows the measured accelerations to inf
  EXPECT_THROWS_MESSAGE(RunKukaFit(config), std::invalid_argument, "qdd", "not finite");
}

TEST(KukaExcitationExperimentTest, StartChainScalesEveryLink) {
  const RigidBodyChain nominal = KukaLwr4Chain();
  const RigidBodyChain start = KukaFitStartChain(0.5);
  for (int j = 0; j < 7; ++j) {
    EXPECT_EQ(start.joints[j].link.mass_kg, 0.5 * nominal.joints[j].link.mass_kg);
    EXPECT_EQ(start.joints[j].link.com_m, nominal.joints[j].link.com_m);
    EXPECT_EQ(start.joints[j].link.inertia_com, 0.5 * nominal.joints[j].link.inertia_com);
  }
  EXPECT_THROWS_MESSAGE(KukaFitStartChain(0.0), std::invalid_argument, "mass_scale", "> 0");
}

}  // namespace
}  // namespace idlearn

namespace idlearn {
namespace {

TEST(KukaExcitationExperimentTest, TheShippedFittedModelPredictsAFreshExperimentNearlyAsWellAsTheTrueRigidBody) {
  // A new experiment (another seed and frequency than the fit's) on the true arm with friction and noise.
  KukaFitConfig config;
  config.duration_sec = 3.0;
  config.base_frequency_hz = 0.3;
  config.seed = 7;
  const InverseDynamicsSamples samples = KukaExcitationExperiment(config).Run();
  const auto rms = [&samples](const RigidBodyChain& chain) { return RowRms(samples.tau - Torques(chain, samples, 0)); };
  const RigidBodyChain fitted = LoadRobotChain("kuka_lwr4_fitted");
  const Eigen::VectorXd fitted_rms = rms(fitted);
  const Eigen::VectorXd start_rms = rms(KukaFitStartChain(config.model_mass_scale));
  const Eigen::VectorXd true_rms = rms(KukaLwr4Chain());  // friction, bias and noise only
  std::cout << "torque RMS [N m] fitted " << fitted_rms.transpose() << "\n  start " << start_rms.transpose()
            << "\n  true rigid body " << true_rms.transpose() << "\n";
  EXPECT_LT(fitted_rms.norm(), 0.5 * start_rms.norm());
  EXPECT_LT(fitted_rms.norm(), 1.25 * true_rms.norm());
  // Same kinematics as the arm, physically consistent links not equal to the arm's.
  const RigidBodyChain arm = KukaLwr4Chain();
  ASSERT_EQ(fitted.num_joints(), 7);
  for (int j = 0; j < 7; ++j) {
    EXPECT_EQ(fitted.joints[j].name, arm.joints[j].name);
    EXPECT_GT(fitted.joints[j].link.mass_kg, 0.1 * arm.joints[j].link.mass_kg) << "joint " << j + 1;
    EXPECT_NE(fitted.joints[j].link.mass_kg, arm.joints[j].link.mass_kg);
  }
}

}  // namespace
}  // namespace idlearn
