#include "solvers/rigid_body_parameter_fit.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <stdexcept>

#include "solvers/rigid_body_regressor.h"
#include "tests/error_message_assertions.h"
#include "tests/rigid_body_test_chains.h"

namespace idlearn {
namespace {

using testing::KukaLwr4Chain;
using testing::RandomJointState;
using testing::RandomRotation;
using testing::RandomState;

/// Physical consistency checked from first principles (not with IsPhysicallyConsistent): m > 0 and the principal
/// moments of the inertia about the COM positive and satisfying the triangle inequality I_a + I_b > I_c, or, with
/// `to_rounding`, I_a + I_b >= I_c (1 - 1e-12) (a body on the boundary: a plate or a rod).
::testing::AssertionResult IsConsistentLink(const LinkInertia& link, bool to_rounding = false) {
  if (!(link.mass_kg > 0.0)) return ::testing::AssertionFailure() << "mass " << link.mass_kg;
  if ((link.inertia_com - link.inertia_com.transpose()).norm() > 1e-12 * link.inertia_com.norm()) {
    return ::testing::AssertionFailure() << "inertia not symmetric";
  }
  const Eigen::Vector3d moments = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(link.inertia_com).eigenvalues();
  if (!(moments(0) > 0.0)) return ::testing::AssertionFailure() << "principal moments " << moments.transpose();
  // Sorted ascending: the binding triangle inequality is I_0 + I_1 >= I_2.
  const bool triangle =
      to_rounding ? moments(0) + moments(1) >= moments(2) * (1.0 - 1e-12) : moments(0) + moments(1) > moments(2);
  if (!triangle) {
    return ::testing::AssertionFailure() << "triangle inequality violated: " << moments.transpose();
  }
  return ::testing::AssertionSuccess();
}

/// The nominal chain with every link changed by 10-30%: mass, inertia scale, COM shift, principal axes turned.
RigidBodyChain PerturbedChain(const RigidBodyChain& nominal, std::mt19937& rng) {
  std::uniform_real_distribution<double> size(0.1, 0.3), unit(-1.0, 1.0);
  std::bernoulli_distribution heads;
  const auto factor = [&] { return 1.0 + (heads(rng) ? 1.0 : -1.0) * size(rng); };
  RigidBodyChain chain = nominal;
  for (ChainJoint& joint : chain.joints) {
    LinkInertia& link = joint.link;
    link.mass_kg *= factor();
    link.com_m += 0.02 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng)) + (factor() - 1.0) * link.com_m;
    const Eigen::Matrix3d turn = Eigen::AngleAxisd(0.3 * unit(rng), RandomRotation(rng).col(0)).toRotationMatrix();
    link.inertia_com = factor() * turn * link.inertia_com * turn.transpose();
    link.inertia_com = 0.5 * (link.inertia_com + link.inertia_com.transpose()).eval();
  }
  return chain;
}

/// `count` samples at random states with Newton-Euler torques of `chain` plus Gaussian noise of std `noise`(j).
InverseDynamicsSamples MakeSamples(const RigidBodyChain& chain, std::mt19937& rng, int count,
                                   const Eigen::VectorXd& noise) {
  const int n = chain.num_joints();
  InverseDynamicsSamples samples{Eigen::MatrixXd(n, count), Eigen::MatrixXd(n, count), Eigen::MatrixXd(n, count),
                                 Eigen::MatrixXd(n, count)};
  std::normal_distribution<double> normal;
  for (int k = 0; k < count; ++k) {
    const RandomJointState state = RandomState(chain, rng);
    samples.q.col(k) = state.q;
    samples.qdot.col(k) = state.qdot;
    samples.qdd.col(k) = state.qdd;
    samples.tau.col(k) = CalcInverseDynamics(chain, state.q, state.qdot, state.qdd);
    for (int j = 0; j < n; ++j) samples.tau(j, k) += noise(j) * normal(rng);
  }
  return samples;
}

InverseDynamicsSamples NoiseFreeSamples(const RigidBodyChain& chain, std::mt19937& rng, int count) {
  return MakeSamples(chain, rng, count, Eigen::VectorXd::Zero(chain.num_joints()));
}

Eigen::MatrixXd MassMatrix(const RigidBodyChain& chain, const Eigen::VectorXd& q) {
  const int n = chain.num_joints();
  RigidBodyChain no_gravity = chain;
  no_gravity.gravity_m_per_s2.setZero();
  Eigen::MatrixXd mass(n, n);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  for (int j = 0; j < n; ++j) mass.col(j) = CalcInverseDynamics(no_gravity, q, zero, Eigen::VectorXd::Unit(n, j));
  return mass;
}

void Report(const char* test, const RigidBodyFitResult& result) {
  std::cout << "[ fit      ] " << test << ": " << result.num_training_samples << " training / "
            << result.num_held_out_samples << " held-out samples, " << result.iterations << " iterations, "
            << result.wall_time_s * 1e3 << " ms, " << result.termination << "\n";
}

// ---- The log-Cholesky map ----

TEST(RigidBodyParameterFitTest, LogCholeskyMapMatchesItsClosedFormAndRoundTrips) {
  // theta = 0: U = E, J = E: m = 1, c = 0, Sigma = E, I_origin = tr(Sigma) E - Sigma = 2 E.
  const LinkInertialParameters at_zero = LogCholeskyToInertialParameters(LogCholeskyParameters::Zero());
  LinkInertialParameters expected;
  expected << 1, 0, 0, 0, 2, 0, 0, 2, 0, 2;
  EXPECT_LT((at_zero - expected).cwiseAbs().maxCoeff(), 1e-15);
  // m = e^(2 alpha), c = t.
  LogCholeskyParameters theta;
  theta << 0.4, -1.0, -2.0, -1.5, 0.01, -0.02, 0.03, 0.1, -0.2, 0.3;
  const LinkInertia link = ToLinkInertia(LogCholeskyToInertialParameters(theta));
  EXPECT_NEAR(link.mass_kg, std::exp(0.8), 1e-14);
  EXPECT_LT((link.com_m - Eigen::Vector3d(0.1, -0.2, 0.3)).norm(), 1e-14);
  EXPECT_LT((InertialParametersToLogCholesky(link) - theta).cwiseAbs().maxCoeff(), 1e-12);

  for (const ChainJoint& joint : KukaLwr4Chain().joints) {
    const LinkInertialParameters pi = InertialParameters(joint.link);
    const LinkInertialParameters back = LogCholeskyToInertialParameters(InertialParametersToLogCholesky(joint.link));
    EXPECT_LT((back - pi).cwiseAbs().maxCoeff(), 1e-14 * pi.cwiseAbs().maxCoeff()) << joint.name;
  }
}

TEST(RigidBodyParameterFitTest, EveryLogCholeskyVectorIsAPhysicallyConsistentLink) {
  std::mt19937 rng(4);
  std::normal_distribution<double> normal(0.0, 2.0);
  for (int trial = 0; trial < 200; ++trial) {
    LogCholeskyParameters theta;
    for (int k = 0; k < 10; ++k) theta(k) = normal(rng);
    EXPECT_TRUE(IsConsistentLink(ToLinkInertia(LogCholeskyToInertialParameters(theta)))) << theta.transpose();
  }
  LinkInertia violating;
  violating.mass_kg = 1.0;
  violating.inertia_com = Eigen::Vector3d(1.0, 1.0, 2.5).asDiagonal();
  EXPECT_THROWS_MESSAGE(InertialParametersToLogCholesky(violating), std::invalid_argument, "not physically consistent");
}

// ---- Fits ----

TEST(RigidBodyParameterFitTest, RecoversTheIdentifiableDynamicsFromNoiseFreeData) {
  std::mt19937 rng(2016);
  const RigidBodyChain nominal = KukaLwr4Chain();
  const RigidBodyChain truth = PerturbedChain(nominal, rng);
  for (const ChainJoint& joint : truth.joints) ASSERT_TRUE(IsConsistentLink(joint.link)) << joint.name;
  const InverseDynamicsSamples samples = NoiseFreeSamples(truth, rng, 400);
  RigidBodyFitSettings settings;
  settings.held_out_fraction = 0.25;
  const RigidBodyFitResult result = FitRigidBodyParameters(nominal, samples, settings);
  Report("noise-free", result);
  ASSERT_EQ(result.num_training_samples, 300);
  ASSERT_EQ(result.num_held_out_samples, 100);

  // Held-out torques, relative to each joint's torque RMS; the nominal model is far off.
  const Eigen::VectorXd torque_rms = (samples.tau.rightCols(100).cwiseAbs2().rowwise().mean()).cwiseSqrt();
  const double worst_relative = (result.held_out_rmse.array() / torque_rms.array()).maxCoeff();
  const double nominal_relative = (result.nominal_held_out_rmse.array() / torque_rms.array()).minCoeff();
  std::cout << "[ fit      ] held-out relative RMSE: fitted " << worst_relative << " (worst joint), nominal "
            << nominal_relative << " (best joint)\n";
  EXPECT_LT(worst_relative, 1e-8);
  EXPECT_GT(nominal_relative, 1e-2);

  // Mass matrices at fresh states.
  double worst_mass = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = RandomState(truth, rng).q;
    const Eigen::MatrixXd mass_true = MassMatrix(truth, q);
    worst_mass = std::max(worst_mass, (MassMatrix(result.fitted_chain, q) - mass_true).norm() / mass_true.norm());
  }
  std::cout << "[ fit      ] mass matrix relative error " << worst_mass << "\n";
  EXPECT_LT(worst_mass, 1e-8);

  // The identifiable part of pi (its projection on the row space of the stacked regressor) is recovered, and so
  // is every individual parameter that lies in that space; the others are not expected to be.
  Eigen::MatrixXd stacked(7 * 300, 70);
  for (int k = 0; k < 300; ++k) {
    stacked.middleRows(7 * k, 7) = CalcRegressor(nominal, samples.q.col(k), samples.qdot.col(k), samples.qdd.col(k));
  }
  const Eigen::BDCSVD<Eigen::MatrixXd> svd(stacked, Eigen::ComputeThinV);
  const Eigen::VectorXd& singular = svd.singularValues();
  const int rank = static_cast<int>((singular.array() > 1e-10 * singular(0)).count());
  const Eigen::MatrixXd row_space = svd.matrixV().leftCols(rank);
  const Eigen::VectorXd pi_true = InertialParameterVector(truth);
  const Eigen::VectorXd difference = result.inertial_parameters - pi_true;
  EXPECT_LT((row_space.transpose() * difference).norm(), 1e-8 * (row_space.transpose() * pi_true).norm());
  int individually_identifiable = 0;
  for (int j = 0; j < 70; ++j) {
    if ((row_space * row_space.row(j).transpose() - Eigen::VectorXd::Unit(70, j)).norm() > 1e-9) continue;
    ++individually_identifiable;
    EXPECT_NEAR(result.inertial_parameters(j), pi_true(j), 1e-7 * std::max(1e-3, std::abs(pi_true(j)))) << j;
  }
  std::cout << "[ fit      ] regressor rank " << rank << " of 70, individually identifiable parameters "
            << individually_identifiable << ", |pi_fit - pi_true| = " << difference.norm() << "\n";
  EXPECT_LT(rank, 70);
  EXPECT_GT(individually_identifiable, 0);
  for (const LinkInertia& link : result.link_inertias) EXPECT_TRUE(IsConsistentLink(link));
}

TEST(RigidBodyParameterFitTest, HeldOutErrorWithNoisyTorquesIsCloseToTheNoise) {
  std::mt19937 rng(77);
  const RigidBodyChain nominal = KukaLwr4Chain();
  const RigidBodyChain truth = PerturbedChain(nominal, rng);
  const double noise = 0.05;  // N m
  const Eigen::VectorXd noise_std = Eigen::VectorXd::Constant(7, noise);
  const InverseDynamicsSamples training = MakeSamples(truth, rng, 600, noise_std);
  const InverseDynamicsSamples held_out = MakeSamples(truth, rng, 300, noise_std);
  RigidBodyFitSettings settings;
  settings.prior_weight = 1e-4;
  const RigidBodyFitResult result = FitRigidBodyParameters(nominal, training, held_out, settings);
  Report("noisy", result);
  std::cout << "[ fit      ] held-out RMSE / noise: " << (result.held_out_rmse / noise).transpose()
            << "\n[ fit      ] nominal held-out RMSE / noise: " << (result.nominal_held_out_rmse / noise).transpose()
            << "\n";
  for (int j = 0; j < 7; ++j) {
    EXPECT_GT(result.held_out_rmse(j), 0.85 * noise) << j;
    EXPECT_LT(result.held_out_rmse(j), 1.15 * noise) << j;
    EXPECT_LT(result.training_rmse(j), 1.05 * noise) << j;
    // The light wrist (joint 7) is within noise of the nominal model; the others are far off.
    EXPECT_GT(result.nominal_held_out_rmse(j), result.held_out_rmse(j)) << j;
  }
  EXPECT_GT(result.nominal_held_out_rmse.norm(), 10.0 * result.held_out_rmse.norm());
  for (const LinkInertia& link : result.link_inertias) EXPECT_TRUE(IsConsistentLink(link));
}

TEST(RigidBodyParameterFitTest, FittedLinksStayPhysicallyConsistentWhereUnconstrainedLeastSquaresDoesNot) {
  // Few, very noisy samples and a true last link on the edge of consistency (a flat disc: I_zz ~ I_xx + I_yy).
  std::mt19937 rng(9);
  const RigidBodyChain nominal = KukaLwr4Chain();
  RigidBodyChain truth = PerturbedChain(nominal, rng);
  LinkInertia& disc = truth.joints[6].link;
  disc.inertia_com = Eigen::Vector3d(0.0012, 0.0012, 0.0024 * (1.0 - 1e-4)).asDiagonal();
  const InverseDynamicsSamples samples = MakeSamples(truth, rng, 40, Eigen::VectorXd::Constant(7, 0.5));

  // Unconstrained (minimum-norm) linear least squares on the same data gives links no body can have.
  Eigen::MatrixXd stacked(7 * 40, 70);
  Eigen::VectorXd torques(7 * 40);
  for (int k = 0; k < 40; ++k) {
    stacked.middleRows(7 * k, 7) = CalcRegressor(nominal, samples.q.col(k), samples.qdot.col(k), samples.qdd.col(k));
    torques.segment(7 * k, 7) = samples.tau.col(k);
  }
  const Eigen::VectorXd unconstrained = stacked.completeOrthogonalDecomposition().solve(torques);
  int inconsistent = 0;
  for (int i = 0; i < 7; ++i) {
    const LinkInertialParameters pi = unconstrained.segment<10>(10 * i);
    if (pi(0) <= 0.0 || !IsConsistentLink(ToLinkInertia(pi))) ++inconsistent;
  }
  EXPECT_GT(inconsistent, 0);

  // Without a prior the best fit of such data lies on the boundary (a degenerate body), which the fit approaches
  // from inside: consistent to rounding. With any prior the optimum is strictly inside.
  for (const double prior_weight : {0.0, 1e-2, 1e2}) {
    RigidBodyFitSettings settings;
    settings.held_out_fraction = 0.0;
    settings.prior_weight = prior_weight;
    const RigidBodyFitResult result = FitRigidBodyParameters(nominal, samples, settings);
    Report(prior_weight == 0.0 ? "few noisy, no prior" : "few noisy, prior", result);
    EXPECT_TRUE(result.held_out_rmse.size() == 0);
    for (int i = 0; i < 7; ++i) {
      EXPECT_TRUE(IsConsistentLink(result.link_inertias[i], prior_weight == 0.0))
          << "prior " << prior_weight << " link " << i;
    }
  }
  std::cout << "[ fit      ] unconstrained least squares: " << inconsistent << " of 7 links inconsistent\n";
}

TEST(RigidBodyParameterFitTest, AStrongPriorKeepsTheNominalParameters) {
  std::mt19937 rng(31);
  const RigidBodyChain nominal = KukaLwr4Chain();
  const InverseDynamicsSamples samples = MakeSamples(PerturbedChain(nominal, rng), rng, 100, Eigen::VectorXd::Zero(7));
  RigidBodyFitSettings settings;
  settings.prior_weight = 1e10;
  const RigidBodyFitResult pulled = FitRigidBodyParameters(nominal, samples, settings);
  const Eigen::VectorXd pi_nominal = InertialParameterVector(nominal);
  EXPECT_LT((pulled.inertial_parameters - pi_nominal).norm(), 1e-4 * pi_nominal.norm());
  settings.prior_weight = 0.0;
  const RigidBodyFitResult free = FitRigidBodyParameters(nominal, samples, settings);
  EXPECT_GT((free.inertial_parameters - pi_nominal).norm(), 1e-2 * pi_nominal.norm());
  EXPECT_LT(free.final_cost, 1e-6 * free.initial_cost);
  EXPECT_GT(pulled.final_cost, 0.5 * pulled.initial_cost);
}

TEST(RigidBodyParameterFitTest, JointTorqueWeightsFavourTheAccurateJoints) {
  // Joint 1's torque sensor is 40x noisier than the others; weighting by 1/sigma^2 fits the others better.
  std::mt19937 rng(58);
  const RigidBodyChain nominal = KukaLwr4Chain();
  const RigidBodyChain truth = PerturbedChain(nominal, rng);
  Eigen::VectorXd noise_std = Eigen::VectorXd::Constant(7, 0.02);
  noise_std(0) = 0.8;
  const InverseDynamicsSamples training = MakeSamples(truth, rng, 150, noise_std);
  const InverseDynamicsSamples held_out = MakeSamples(truth, rng, 200, Eigen::VectorXd::Zero(7));
  RigidBodyFitSettings settings;
  settings.prior_weight = 1e-4;
  const RigidBodyFitResult unweighted = FitRigidBodyParameters(nominal, training, held_out, settings);
  settings.joint_torque_weights = noise_std.cwiseAbs2().cwiseInverse();
  const RigidBodyFitResult weighted = FitRigidBodyParameters(nominal, training, held_out, settings);
  std::cout << "[ fit      ] noise-free held-out RMSE, unweighted: " << unweighted.held_out_rmse.transpose()
            << "\n[ fit      ] weighted:                          " << weighted.held_out_rmse.transpose() << "\n";
  EXPECT_LT(weighted.held_out_rmse.tail(6).norm(), unweighted.held_out_rmse.tail(6).norm());
}

TEST(RigidBodyParameterFitTest, IsDeterministicAndFast) {
  std::mt19937 rng(123);
  const RigidBodyChain nominal = KukaLwr4Chain();
  const InverseDynamicsSamples samples =
      MakeSamples(PerturbedChain(nominal, rng), rng, 1000, Eigen::VectorXd::Constant(7, 0.05));
  RigidBodyFitSettings settings;
  settings.prior_weight = 1e-3;
  const RigidBodyFitResult first = FitRigidBodyParameters(nominal, samples, settings);
  const RigidBodyFitResult second = FitRigidBodyParameters(nominal, samples, settings);
  Report("1000 samples", first);
  EXPECT_TRUE(first.converged) << first.termination;
  EXPECT_EQ(first.iterations, second.iterations);
  for (int k = 0; k < 70; ++k) EXPECT_EQ(first.inertial_parameters(k), second.inertial_parameters(k)) << k;
  EXPECT_LT(first.wall_time_s, 2.0);
}

// ---- Errors ----

TEST(RigidBodyParameterFitTest, NonFiniteSamplesAreRejectedNamingTheSampleAndField) {
  std::mt19937 rng(1);
  const RigidBodyChain nominal = KukaLwr4Chain();
  const InverseDynamicsSamples clean = NoiseFreeSamples(nominal, rng, 100);
  const RigidBodyFitSettings settings;
  InverseDynamicsSamples bad = clean;
  bad.qdot(3, 17) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROWS_MESSAGE(FitRigidBodyParameters(nominal, bad, settings), std::invalid_argument, "sample 17", "qdot(3)",
                        "nan");
  bad = clean;
  bad.tau(0, 95) = std::numeric_limits<double>::infinity();  // in the held-out part: still rejected
  EXPECT_THROWS_MESSAGE(FitRigidBodyParameters(nominal, bad, settings), std::invalid_argument, "sample 95", "tau(0)",
                        "inf");
  bad = clean;
  bad.qdd(6, 2) = -std::numeric_limits<double>::infinity();
  EXPECT_THROWS_MESSAGE(FitRigidBodyParameters(nominal, clean, bad, settings), std::invalid_argument,
                        "held-out sample 2", "qdd(6)", "-inf");
}

TEST(RigidBodyParameterFitTest, MismatchedSizesTooFewSamplesAndBadSettingsAreReported) {
  std::mt19937 rng(2);
  const RigidBodyChain nominal = KukaLwr4Chain();
  const InverseDynamicsSamples clean = NoiseFreeSamples(nominal, rng, 30);
  const RigidBodyFitSettings settings;
  InverseDynamicsSamples bad = clean;
  bad.tau = clean.tau.topRows(6);
  EXPECT_THROWS_MESSAGE(FitRigidBodyParameters(nominal, bad, settings), std::invalid_argument, "tau has 6 rows",
                        "7 joints");
  bad = clean;
  bad.qdd = clean.qdd.leftCols(29);
  EXPECT_THROWS_MESSAGE(FitRigidBodyParameters(nominal, bad, settings), std::invalid_argument, "qdd has 29 columns",
                        "q has 30");
  InverseDynamicsSamples few = clean;
  for (Eigen::MatrixXd* m : {&few.q, &few.qdot, &few.qdd, &few.tau}) *m = m->leftCols(11).eval();
  EXPECT_THROWS_MESSAGE(FitRigidBodyParameters(nominal, few, settings), std::invalid_argument,
                        "at least 10 training samples", "got 9");

  RigidBodyFitSettings wrong = settings;
  wrong.prior_weight = -1.0;
  EXPECT_THROWS_MESSAGE(FitRigidBodyParameters(nominal, clean, wrong), std::invalid_argument, "prior_weight");
  wrong = settings;
  wrong.held_out_fraction = 1.0;
  EXPECT_THROWS_MESSAGE(FitRigidBodyParameters(nominal, clean, wrong), std::invalid_argument, "held_out_fraction",
                        "[0, 1)");
  wrong = settings;
  wrong.joint_torque_weights = Eigen::VectorXd::Ones(6);
  EXPECT_THROWS_MESSAGE(FitRigidBodyParameters(nominal, clean, wrong), std::invalid_argument, "joint_torque_weights",
                        "7");
  wrong.joint_torque_weights = Eigen::VectorXd::Ones(7);
  wrong.joint_torque_weights(4) = 0.0;
  EXPECT_THROWS_MESSAGE(FitRigidBodyParameters(nominal, clean, wrong), std::invalid_argument, "joint_torque_weights(4)",
                        "> 0");
  wrong = settings;
  wrong.num_threads = 0;
  EXPECT_THROWS_MESSAGE(FitRigidBodyParameters(nominal, clean, wrong), std::invalid_argument, "num_threads");

  RigidBodyChain inconsistent = nominal;
  inconsistent.joints[2].link.inertia_com(2, 2) = 0.04;  // > I_xx + I_yy
  EXPECT_THROWS_MESSAGE(FitRigidBodyParameters(inconsistent, clean, settings), std::invalid_argument, "lwr_link_3",
                        "lwr_joint_3", "not physically consistent");
}

}  // namespace
}  // namespace idlearn
