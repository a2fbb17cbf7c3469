#pragma once
/// @file
/// Continuous-time LQR: the algebraic Riccati equation of small systems, and the per-joint double integrator.

#include <Eigen/Core>

namespace idlearn {

/// The stabilizing solution of a continuous-time algebraic Riccati equation and its LQR gain.
struct LqrSolution {
  /// Symmetric positive semidefinite P with A - B K Hurwitz (n x n).
  Eigen::MatrixXd cost_to_go;
  /// Optimal state feedback K = R^-1 B^T P (m x n): u = -K x.
  Eigen::MatrixXd gain;
};

/// Solves A^T P + P A - P B R^-1 B^T P + Q = 0 for the stabilizing P (the one with A - B K Hurwitz), the
/// infinite-horizon LQR of x' = A x + B u with cost integral of x^T Q x + u^T R u.
///
/// Method (for small systems, n up to a few tens: it costs O(n^3) per iteration and O(n^6) per refinement):
/// the stable invariant subspace span [I; P] of the Hamiltonian H = [A, -B R^-1 B^T; -Q, -A^T] from the matrix
/// sign function W = sign(H) (Newton iteration Z <- (Z / c + c Z^-1) / 2 with determinant scaling c; W v = -v on
/// the stable subspace, so [W12; W22 + I] P = -[W11 + I; W21], solved in the least-squares sense), then up to
/// three Newton-Kleinman refinements (a Lyapunov solve each) while they reduce the residual. Unlike an
/// eigenvector basis, the sign function is insensitive to repeated closed-loop eigenvalues.
///
/// Preconditions, each checked: A n x n (n >= 1), B n x m (m >= 1), Q n x n symmetric positive semidefinite,
/// R m x m symmetric positive definite, all entries finite, (A, B) stabilizable (PBH rank test on every eigenvalue
/// of A with real part >= 0), and H without eigenvalues on the imaginary axis (no unobservable mode of (Q, A) on
/// it). Throws std::invalid_argument naming the matrix and the violated condition (a non-stabilizable pair names
/// the uncontrollable eigenvalue); std::runtime_error if the iteration fails numerically (ill-conditioned H).
LqrSolution SolveContinuousAlgebraicRiccati(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                            const Eigen::MatrixXd& q, const Eigen::MatrixXd& r);

/// LQR gain K = [k_position, k_velocity] (1 x 2) of one joint as a double integrator: x = [q - q_goal; qdot],
/// u = qdd, cost integral of qp (q - q_goal)^2 + qv qdot^2 + r qdd^2; the command is qdd = -K x.
/// Computed by SolveContinuousAlgebraicRiccati (its closed form is K = [sqrt(qp/r), sqrt(qv/r + 2 sqrt(qp/r))]:
/// k_position in 1/s^2, k_velocity in 1/s). Throws std::invalid_argument unless qp > 0, qv >= 0, r > 0, all finite
/// (qp = 0 leaves the position unobservable and no stabilizing solution).
Eigen::Matrix<double, 1, 2> DoubleIntegratorLqrGain(double position_weight, double velocity_weight,
                                                    double effort_weight);

}  // namespace idlearn
