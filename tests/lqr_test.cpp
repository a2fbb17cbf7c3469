#include "solvers/lqr.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "tests/error_message_assertions.h"

namespace idlearn {
namespace {

/// The closed form of the double integrator's LQR gain, derived by hand from the 2x2 Riccati equation.
Eigen::RowVector2d ClosedFormDoubleIntegratorGain(double qp, double qv, double r) {
  const double k_position = std::sqrt(qp / r);
  return Eigen::RowVector2d(k_position, std::sqrt(qv / r + 2.0 * k_position));
}

Eigen::MatrixXd RiccatiResidual(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& q,
                                const Eigen::MatrixXd& r, const Eigen::MatrixXd& p) {
  return a.transpose() * p + p * a - p * b * r.inverse() * b.transpose() * p + q;
}

double MaxRealPart(const Eigen::MatrixXd& m) {
  return Eigen::EigenSolver<Eigen::MatrixXd>(m, false).eigenvalues().real().maxCoeff();
}

TEST(LqrTest, DoubleIntegratorGainMatchesTheClosedFormOverARangeOfWeights) {
  int cases = 0;
  for (const double qp : {1e-3, 0.1, 1.0, 16.0, 1e3, 1e5}) {
    for (const double qv : {0.0, 1e-2, 1.0, 8.0, 1e3}) {
      for (const double r : {1e-2, 1.0, 50.0}) {
        const Eigen::RowVector2d expected = ClosedFormDoubleIntegratorGain(qp, qv, r);
        const Eigen::RowVector2d gain = DoubleIntegratorLqrGain(qp, qv, r);
        EXPECT_LT(((gain - expected).array() / expected.array()).abs().maxCoeff(), 1e-9)
            << "qp " << qp << " qv " << qv << " r " << r << ": " << gain << " vs " << expected;
        ++cases;
      }
    }
  }
  EXPECT_EQ(cases, 90);
}

TEST(LqrTest, CriticallyDampedDoubleIntegratorWithRepeatedClosedLoopPoles) {
  // qp = 16, qv = 8, r = 1: K = [4, 4], closed loop s^2 + 4 s + 4 = (s + 2)^2 (a defective Hamiltonian).
  const Eigen::RowVector2d gain = DoubleIntegratorLqrGain(16.0, 8.0, 1.0);
  EXPECT_NEAR(gain(0), 4.0, 1e-9);
  EXPECT_NEAR(gain(1), 4.0, 1e-9);
}

TEST(LqrTest, ScalarUnstableSystemWithoutStateCostHasTheClosedFormSolution) {
  // x' = a x + b u, Q = 0: the stabilizing P = 2 a r / b^2 mirrors the unstable pole.
  const double a = 1.5, b = 2.0, r = 0.5;
  const LqrSolution solution =
      SolveContinuousAlgebraicRiccati(Eigen::MatrixXd::Constant(1, 1, a), Eigen::MatrixXd::Constant(1, 1, b),
                                      Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Constant(1, 1, r));
  EXPECT_NEAR(solution.cost_to_go(0, 0), 2.0 * a * r / (b * b), 1e-12);
  EXPECT_NEAR(a - b * solution.gain(0, 0), -a, 1e-12);
}

TEST(LqrTest, RandomStabilizableSystemsSolveTheRiccatiEquationAndCloseAHurwitzLoop) {
  std::mt19937 generator(20160901);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const auto random = [&](int rows, int cols) {
    Eigen::MatrixXd m(rows, cols);
    for (int i = 0; i < rows; ++i) {
      for (int j = 0; j < cols; ++j) m(i, j) = uniform(generator);
    }
    return m;
  };
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::MatrixXd a = 2.0 * random(4, 4);  // generally unstable
    const Eigen::MatrixXd b = random(4, 2);
    const Eigen::MatrixXd c = random(2, 4);
    const Eigen::MatrixXd q = c.transpose() * c + 0.1 * Eigen::MatrixXd::Identity(4, 4);
    const Eigen::MatrixXd s = random(2, 2);
    const Eigen::MatrixXd r = s * s.transpose() + 0.5 * Eigen::MatrixXd::Identity(2, 2);
    const LqrSolution solution = SolveContinuousAlgebraicRiccati(a, b, q, r);
    const Eigen::MatrixXd& p = solution.cost_to_go;
    EXPECT_LT(RiccatiResidual(a, b, q, r, p).norm(), 1e-10 * (1.0 + p.norm())) << "trial " << trial;
    EXPECT_LT((p - p.transpose()).cwiseAbs().maxCoeff(), 1e-12) << "trial " << trial;
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(p).eigenvalues().minCoeff(), 0.0) << "trial " << trial;
    EXPECT_LT((solution.gain - r.inverse() * b.transpose() * p).cwiseAbs().maxCoeff(), 1e-10) << "trial " << trial;
    EXPECT_LT(MaxRealPart(a - b * solution.gain), 0.0) << "trial " << trial;
  }
}

TEST(LqrTest, StabilizableButUncontrollableStableModeIsAccepted) {
  Eigen::MatrixXd a(2, 2);
  a << -1.0, 0.0, 0.0, 2.0;  // the stable mode -1 is not reachable from B
  const Eigen::MatrixXd b = Eigen::Vector2d(0.0, 1.0);
  const Eigen::MatrixXd q = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::MatrixXd r = Eigen::MatrixXd::Identity(1, 1);
  const LqrSolution solution = SolveContinuousAlgebraicRiccati(a, b, q, r);
  EXPECT_LT(RiccatiResidual(a, b, q, r, solution.cost_to_go).norm(), 1e-10);
  EXPECT_LT(MaxRealPart(a - b * solution.gain), 0.0);
  // Decoupled closed forms: p11 = 1/2 (Lyapunov of the stable mode), p22 = 2 + sqrt(5) (scalar Riccati).
  EXPECT_NEAR(solution.cost_to_go(0, 0), 0.5, 1e-10);
  EXPECT_NEAR(solution.cost_to_go(1, 1), 2.0 + std::sqrt(5.0), 1e-10);
}

TEST(LqrTest, ErrorsNameTheProblem) {
  const Eigen::MatrixXd a2 = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::MatrixXd b2 = Eigen::MatrixXd::Ones(2, 1);
  const Eigen::MatrixXd q2 = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::MatrixXd r1 = Eigen::MatrixXd::Identity(1, 1);
  EXPECT_THROWS_MESSAGE(SolveContinuousAlgebraicRiccati(Eigen::MatrixXd::Zero(2, 3), b2, q2, r1), std::invalid_argument,
                        "A must be square", "2x3");
  EXPECT_THROWS_MESSAGE(SolveContinuousAlgebraicRiccati(a2, Eigen::MatrixXd::Ones(3, 1), q2, r1), std::invalid_argument,
                        "B must have as many rows as A (2)", "3x1");
  EXPECT_THROWS_MESSAGE(SolveContinuousAlgebraicRiccati(a2, b2, Eigen::MatrixXd::Identity(3, 3), r1),
                        std::invalid_argument, "Q must be 2x2", "3x3");
  EXPECT_THROWS_MESSAGE(SolveContinuousAlgebraicRiccati(a2, b2, q2, Eigen::MatrixXd::Identity(2, 2)),
                        std::invalid_argument, "R must be 1x1", "2x2");
  Eigen::MatrixXd q_nonsymmetric = q2;
  q_nonsymmetric(0, 1) = 0.5;
  EXPECT_THROWS_MESSAGE(SolveContinuousAlgebraicRiccati(a2, b2, q_nonsymmetric, r1), std::invalid_argument,
                        "Q must be symmetric");
  const Eigen::MatrixXd q_indefinite = Eigen::Vector2d(1.0, -1.0).asDiagonal();
  EXPECT_THROWS_MESSAGE(SolveContinuousAlgebraicRiccati(a2, b2, q_indefinite, r1), std::invalid_argument,
                        "Q must be positive semidefinite", "indefinite", "-1");
  EXPECT_THROWS_MESSAGE(SolveContinuousAlgebraicRiccati(a2, b2, q2, Eigen::MatrixXd::Zero(1, 1)), std::invalid_argument,
                        "R must be positive definite");
  EXPECT_THROWS_MESSAGE(SolveContinuousAlgebraicRiccati(a2, b2, q2, -r1), std::invalid_argument,
                        "R must be positive definite", "-1");
  Eigen::MatrixXd a_nan = a2;
  a_nan(1, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROWS_MESSAGE(SolveContinuousAlgebraicRiccati(a_nan, b2, q2, r1), std::invalid_argument,
                        "A has a non-finite entry");
  // The unstable mode at 1 is not reachable from B.
  const Eigen::MatrixXd a_split = Eigen::Vector2d(1.0, -1.0).asDiagonal();
  EXPECT_THROWS_MESSAGE(SolveContinuousAlgebraicRiccati(a_split, Eigen::MatrixXd(Eigen::Vector2d(0.0, 1.0)), q2, r1),
                        std::invalid_argument, "not stabilizable", "eigenvalue 1+0i");
  // x' = u with no state cost: the integrator mode at 0 is invisible to Q, K = 0 does not stabilize.
  EXPECT_THROWS_MESSAGE(
      SolveContinuousAlgebraicRiccati(Eigen::MatrixXd::Zero(1, 1), r1, Eigen::MatrixXd::Zero(1, 1), r1),
      std::invalid_argument, "no stabilizing solution", "not observable from Q");
}

TEST(LqrTest, DoubleIntegratorGainErrorsNameTheWeight) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROWS_MESSAGE(DoubleIntegratorLqrGain(0.0, 1.0, 1.0), std::invalid_argument, "position_weight", "> 0");
  EXPECT_THROWS_MESSAGE(DoubleIntegratorLqrGain(nan, 1.0, 1.0), std::invalid_argument, "position_weight", "finite");
  EXPECT_THROWS_MESSAGE(DoubleIntegratorLqrGain(1.0, -1.0, 1.0), std::invalid_argument, "velocity_weight", ">= 0");
  EXPECT_THROWS_MESSAGE(DoubleIntegratorLqrGain(1.0, 1.0, 0.0), std::invalid_argument, "effort_weight", "> 0");
  EXPECT_THROWS_MESSAGE(DoubleIntegratorLqrGain(1.0, 1.0, std::numeric_limits<double>::infinity()),
                        std::invalid_argument, "effort_weight", "finite");
}

}  // namespace
}  // namespace idlearn
