#pragma once
/// @file
/// Least-squares fit of the inertial parameters of a RigidBodyChain to measured joint torques, with every link
/// kept physically consistent by the log-Cholesky parameterisation of its pseudo-inertia (Rucker & Wensing,
/// "Smooth Parameterization of Rigid-Body Inertia", RA-L 2022), solved with Ceres (in the .cpp only).
///
/// The map theta -> pi of one link (pi as in rigid_body_regressor.h), theta = (alpha, d1, d2, d3, s12, s23, s13,
/// t1, t2, t3):
///   U = e^alpha [[e^d1, s12, s13, t1], [0, e^d2, s23, t2], [0, 0, e^d3, t3], [0, 0, 0, 1]],   J = U U^T,
///   J = [[Sigma, h], [h^T, m]]  ->  m = J(3,3) = e^(2 alpha), h = m c = J(0:3, 3) (so c = t),
///   Sigma = J(0:3, 0:3) = integral of r r^T dm about the link origin,  I_origin = tr(Sigma) E - Sigma.
/// J = U U^T with U upper triangular and a positive diagonal is positive definite, and every positive definite J
/// has exactly one such U: the map is a smooth bijection from R^10 onto the physically consistent links
/// (m > 0; Sigma_com = Sigma - m c c^T = m V V^T positive definite, V the upper-left 3x3 of U / e^alpha, which is
/// the strict triangle inequality of the principal moments of I_com, and I_com positive definite).
/// Units: alpha, d_i are logarithms (of sqrt(kg) and of m), s_ij and t_i are lengths [m].

#include <Eigen/Core>
#include <string>
#include <vector>

#include "solvers/rigid_body_chain.h"
#include "solvers/rigid_body_regressor.h"

namespace idlearn {

/// The log-Cholesky coordinates of one link, in the order documented in this file.
using LogCholeskyParameters = Eigen::Matrix<double, kInertialParametersPerLink, 1>;

/// pi_link(theta): the standard inertial parameters of the link with log-Cholesky coordinates `theta`. Every
/// finite theta gives a physically consistent link.
LinkInertialParameters LogCholeskyToInertialParameters(const LogCholeskyParameters& theta);

/// The link with log-Cholesky coordinates `theta`, computed from U directly (m = e^(2 alpha), c = t,
/// Sigma_com = m V V^T, I_com = tr(Sigma_com) E - Sigma_com), so it is consistent to rounding even for
/// nearly degenerate bodies, where going through pi would lose digits to cancellation.
LinkInertia LogCholeskyToLinkInertia(const LogCholeskyParameters& theta);

/// The inverse: theta of a physically consistent link. Throws std::invalid_argument if the link's pseudo-inertia
/// is not positive definite (IsPhysicallyConsistent false).
LogCholeskyParameters InertialParametersToLogCholesky(const LinkInertia& link);

/// Joint-space samples for the fit: column k of each matrix is sample k, one row per joint (chain order).
/// tau [N m or N] is the measured joint torque at positions q, velocities qdot and accelerations qdd.
struct InverseDynamicsSamples {
  Eigen::MatrixXd q;
  Eigen::MatrixXd qdot;
  Eigen::MatrixXd qdd;
  Eigen::MatrixXd tau;

  int num_samples() const { return static_cast<int>(q.cols()); }
};

/// Settings of FitRigidBodyParameters. The fit minimises
///   sum_k sum_j w_j (Y(q_k, qdot_k, qdd_k) pi(theta) - tau_k)_j^2 + prior_weight * sum_links |theta_i - theta_i^nom|^2
/// over the training samples k, from theta = theta^nom (the nominal chain's links), by Levenberg-Marquardt
/// (Ceres, dense QR) on the training equations compressed by QR to 10 n rows (same minimiser and steps).
/// Continuation: the log-Cholesky map flattens towards the boundary of consistency, where a direct start stalls;
/// so the fit solves first with prior_weight = the nominal model's data cost, then 100x smaller per stage (warm-
/// started, loose tolerances) down to the configured weight, which the last stage solves with the tolerances
/// below. With prior_weight = 0 and noisy or poorly exciting data the best fit can lie on the boundary (a
/// degenerate body such as a rod or a plate); the fit then approaches it from inside (consistent to rounding)
/// and may stop at max_iterations: use a small prior (e.g. 1e-4 to 1e-2) on measured data.
struct RigidBodyFitSettings {
  int max_iterations = 200;            ///< Levenberg-Marquardt iterations per continuation stage, >= 1
  double function_tolerance = 1e-14;   ///< Ceres: relative cost decrease to stop at, >= 0
  double gradient_tolerance = 1e-16;   ///< Ceres: max-norm of the projected gradient to stop at, >= 0
  double parameter_tolerance = 1e-12;  ///< Ceres: relative step size to stop at, >= 0
  /// Weight of the quadratic prior on theta [(N m)^2 per unit of theta^2], >= 0. Keeps the parameters the
  /// torques cannot identify near their nominal values; 0 lets them drift (the torques do not care).
  double prior_weight = 0.0;
  /// Per-joint weights w_j > 0 of the squared torque residuals (empty: all 1), e.g. 1 / sigma_j^2.
  Eigen::VectorXd joint_torque_weights;
  int num_threads = 1;  ///< Ceres threads, >= 1 (1: deterministic)
  /// Fraction in [0, 1) of the samples held out of the fit to measure prediction error: the LAST
  /// round(fraction * N) samples (the end of a recorded trajectory). Ignored when held-out samples are given.
  double held_out_fraction = 0.2;
};

/// The outcome of FitRigidBodyParameters. RMSEs are per joint [N m or N], unweighted.
struct RigidBodyFitResult {
  RigidBodyChain fitted_chain;              ///< the nominal chain with the fitted links
  std::vector<LinkInertia> link_inertias;   ///< the fitted links, chain order (all physically consistent)
  Eigen::VectorXd inertial_parameters;      ///< pi of the fitted links (10 n)
  Eigen::VectorXd log_cholesky_parameters;  ///< theta of the fitted links (10 n)
  Eigen::VectorXd training_rmse;            ///< fitted model on the training samples
  Eigen::VectorXd held_out_rmse;            ///< fitted model on the held-out samples (empty if there are none)
  Eigen::VectorXd nominal_held_out_rmse;    ///< nominal model on the held-out samples (empty if there are none)
  int num_training_samples = 0;
  int num_held_out_samples = 0;
  int iterations = 0;           ///< Ceres iterations (successful and unsuccessful steps), all stages
  int continuation_stages = 0;  ///< solves of the prior continuation (see RigidBodyFitSettings)
  std::string termination;      ///< Ceres termination type and message, e.g. "CONVERGENCE: Function tolerance ..."
  bool converged = false;       ///< Ceres reported CONVERGENCE
  double initial_cost = 0.0;    ///< the objective above at the nominal parameters
  double final_cost = 0.0;      ///< the objective above at the fitted parameters
  double wall_time_s = 0.0;     ///< the whole call: regressors, solve and RMSEs
};

/// Fits the inertial parameters of `nominal`'s links to `samples` (kinematics and gravity from `nominal`),
/// holding out the last settings.held_out_fraction of them. Deterministic for num_threads = 1.
/// Throws std::invalid_argument, before fitting anything, if: a sample value is not finite (the message names
/// the sample's index and field, e.g. "sample 17: qdot(3) is not finite (nan)"); the four matrices do not all have one
/// row per joint and the same number of columns; fewer than 10 samples are left for training; a setting is out of
/// range; or a nominal link is not physically consistent (naming its joint).
RigidBodyFitResult FitRigidBodyParameters(const RigidBodyChain& nominal, const InverseDynamicsSamples& samples,
                                          const RigidBodyFitSettings& settings);

/// As above, with explicit held-out samples (settings.held_out_fraction is ignored; all of `training` is
/// fitted). `held_out` may have no columns; its errors are named "held-out sample k".
RigidBodyFitResult FitRigidBodyParameters(const RigidBodyChain& nominal, const InverseDynamicsSamples& training,
                                          const InverseDynamicsSamples& held_out, const RigidBodyFitSettings& settings);

}  // namespace idlearn
