#include "solvers/rigid_body_parameter_fit.h"

#include <ceres/ceres.h>
#include <ceres/jet.h>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace idlearn {
namespace {

constexpr int kP = kInertialParametersPerLink;
/// Training samples per QR compression step (bounds the scratch to (10 n + 32 n) x 10 n).
constexpr int kCompressionChunk = 32;
constexpr int kMinTrainingSamples = 10;
/// Prior continuation: the first stage's weight is the nominal model's data cost, each next one 100x smaller,
/// down to the configured weight (or to 1e-14 of the first, then the configured weight).
constexpr double kContinuationFactor = 1e-2;
constexpr double kStageFunctionTolerance = 1e-6;
constexpr double kContinuationFloor = 1e-14;

/// pi_link(theta) (see the header), templated for Ceres' automatic differentiation.
template <typename T>
void LogCholeskyToPi(const T* theta, T* pi) {
  using std::exp;
  const T scale = exp(theta[0]);
  const T u00 = scale * exp(theta[1]), u11 = scale * exp(theta[2]), u22 = scale * exp(theta[3]);
  const T u01 = scale * theta[4], u12 = scale * theta[5], u02 = scale * theta[6];
  const T u03 = scale * theta[7], u13 = scale * theta[8], u23 = scale * theta[9], u33 = scale;
  // J = U U^T, U upper triangular: J_ij = sum over k >= max(i, j) of U_ik U_jk.
  const T j00 = u00 * u00 + u01 * u01 + u02 * u02 + u03 * u03;
  const T j11 = u11 * u11 + u12 * u12 + u13 * u13;
  const T j22 = u22 * u22 + u23 * u23;
  const T j01 = u01 * u11 + u02 * u12 + u03 * u13;
  const T j02 = u02 * u22 + u03 * u23;
  const T j12 = u12 * u22 + u13 * u23;
  pi[0] = u33 * u33;  // m
  pi[1] = u03 * u33;  // m c_x
  pi[2] = u13 * u33;  // m c_y
  pi[3] = u23 * u33;  // m c_z
  pi[4] = j11 + j22;  // I_xx = Sigma_yy + Sigma_zz
  pi[5] = -j01;       // I_xy = -Sigma_xy
  pi[6] = -j02;       // I_xz
  pi[7] = j00 + j22;  // I_yy
  pi[8] = -j12;       // I_yz
  pi[9] = j00 + j11;  // I_zz
}

using LinkJacobian = Eigen::Matrix<double, kP, kP>;  // d pi_link / d theta_link

/// pi_link(theta) and its Jacobian, by forward-mode automatic differentiation.
LinkInertialParameters LogCholeskyToPiWithJacobian(const double* theta, LinkJacobian* jacobian) {
  using Jet = ceres::Jet<double, kP>;
  Jet theta_jet[kP];
  Jet pi_jet[kP];
  for (int k = 0; k < kP; ++k) theta_jet[k] = Jet(theta[k], k);
  LogCholeskyToPi(theta_jet, pi_jet);
  LinkInertialParameters pi;
  for (int row = 0; row < kP; ++row) {
    pi(row) = pi_jet[row].a;
    jacobian->row(row) = pi_jet[row].v.transpose();
  }
  return pi;
}

/// The weighted training equations sqrt(w) Y pi = sqrt(w) tau, compressed by QR to R pi = b (10 n rows) plus
/// the constant residual |sqrt(w) tau|^2 - |b|^2 that no pi can remove: same minimiser, same Gauss-Newton steps,
/// and a cost independent of the number of samples.
struct CompressedEquations {
  Eigen::MatrixXd r;
  Eigen::VectorXd b;
  double constant_residual_squared = 0.0;
};

CompressedEquations Compress(const RigidBodyChain& chain, const InverseDynamicsSamples& samples, int first, int count,
                             const Eigen::VectorXd& sqrt_weights) {
  const int n = chain.num_joints();
  const int p = kP * n;
  CompressedEquations compressed{Eigen::MatrixXd::Zero(p, p), Eigen::VectorXd::Zero(p), 0.0};
  Eigen::MatrixXd regressor(n, p);
  for (int start = 0; start < count; start += kCompressionChunk) {
    const int chunk = std::min(kCompressionChunk, count - start);
    Eigen::MatrixXd stacked(p + chunk * n, p);
    Eigen::VectorXd rhs(p + chunk * n);
    stacked.topRows(p) = compressed.r;
    rhs.head(p) = compressed.b;
    for (int s = 0; s < chunk; ++s) {
      const int k = first + start + s;
      CalcRegressor(chain, samples.q.col(k), samples.qdot.col(k), samples.qdd.col(k), regressor);
      stacked.middleRows(p + s * n, n) = sqrt_weights.asDiagonal() * regressor;
      rhs.segment(p + s * n, n) = sqrt_weights.asDiagonal() * samples.tau.col(k);
    }
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(stacked);
    const Eigen::VectorXd rotated = qr.householderQ().adjoint() * rhs;
    compressed.r = qr.matrixQR().topRows(p).triangularView<Eigen::Upper>();
    compressed.b = rotated.head(p);
    compressed.constant_residual_squared += rotated.tail(chunk * n).squaredNorm();
  }
  return compressed;
}

/// Residual R pi(theta) - b over one parameter block (theta of one link) per link.
class CompressedTorqueCost final : public ceres::CostFunction {
 public:
  CompressedTorqueCost(CompressedEquations equations, int num_links)
      : equations_(std::move(equations)), num_links_(num_links) {
    set_num_residuals(kP * num_links);
    for (int i = 0; i < num_links; ++i) mutable_parameter_block_sizes()->push_back(kP);
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const int p = kP * num_links_;
    Eigen::VectorXd pi(p);
    std::vector<LinkJacobian> link_jacobians(num_links_);
    for (int i = 0; i < num_links_; ++i) {
      pi.segment<kP>(kP * i) = LogCholeskyToPiWithJacobian(parameters[i], &link_jacobians[i]);
    }
    Eigen::Map<Eigen::VectorXd>(residuals, p) = equations_.r * pi - equations_.b;
    if (jacobians != nullptr) {
      for (int i = 0; i < num_links_; ++i) {
        if (jacobians[i] == nullptr) continue;
        Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, kP, Eigen::RowMajor>>(jacobians[i], p, kP) =
            equations_.r.middleCols<kP>(kP * i) * link_jacobians[i];
      }
    }
    return pi.allFinite();
  }

 private:
  CompressedEquations equations_;
  int num_links_;
};

/// The prior sqrt(w) (theta_link - theta_link^nominal), with sqrt(w) read through a pointer so that the
/// continuation can change it between solves.
class LogCholeskyPriorCost final : public ceres::SizedCostFunction<kP, kP> {
 public:
  LogCholeskyPriorCost(const double* nominal_theta, const double* sqrt_weight)
      : nominal_theta_(nominal_theta), sqrt_weight_(sqrt_weight) {}

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    for (int k = 0; k < kP; ++k) residuals[k] = *sqrt_weight_ * (parameters[0][k] - nominal_theta_[k]);
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      Eigen::Map<Eigen::Matrix<double, kP, kP, Eigen::RowMajor>> jacobian(jacobians[0]);
      jacobian = *sqrt_weight_ * Eigen::Matrix<double, kP, kP>::Identity();
    }
    return true;
  }

 private:
  const double* nominal_theta_;
  const double* sqrt_weight_;
};

std::string FormatNonFinite(double value) {
  if (std::isnan(value)) return "nan";
  return value > 0 ? "inf" : "-inf";
}

void CheckSamples(const RigidBodyChain& chain, const InverseDynamicsSamples& samples, const std::string& label) {
  const int n = chain.num_joints();
  if (samples.q.cols() == 0 && samples.qdot.cols() == 0 && samples.qdd.cols() == 0 && samples.tau.cols() == 0) return;
  const struct {
    const char* name;
    const Eigen::MatrixXd* values;
  } fields[] = {{"q", &samples.q}, {"qdot", &samples.qdot}, {"qdd", &samples.qdd}, {"tau", &samples.tau}};
  for (const auto& field : fields) {
    if (field.values->rows() != n) {
      throw std::invalid_argument("FitRigidBodyParameters: " + label + "s: " + field.name + " has " +
                                  std::to_string(field.values->rows()) + " rows, the chain has " + std::to_string(n) +
                                  " joints (one row per joint, one column per sample)");
    }
    if (field.values->cols() != samples.q.cols()) {
      throw std::invalid_argument("FitRigidBodyParameters: " + label + "s: " + field.name + " has " +
                                  std::to_string(field.values->cols()) + " columns (samples), q has " +
                                  std::to_string(samples.q.cols()));
    }
  }
  for (int k = 0; k < samples.num_samples(); ++k) {
    for (const auto& field : fields) {
      for (int j = 0; j < n; ++j) {
        const double value = (*field.values)(j, k);
        if (!std::isfinite(value)) {
          throw std::invalid_argument("FitRigidBodyParameters: " + label + " " + std::to_string(k) + ": " + field.name +
                                      "(" + std::to_string(j) + ") is not finite (" + FormatNonFinite(value) + ")");
        }
      }
    }
  }
}

void CheckSettings(const RigidBodyFitSettings& settings, int num_joints) {
  const auto fail = [](const std::string& what) {
    throw std::invalid_argument("FitRigidBodyParameters: settings: " + what);
  };
  if (settings.max_iterations < 1) fail("max_iterations must be >= 1, got " + std::to_string(settings.max_iterations));
  const struct {
    const char* name;
    double value;
  } non_negative[] = {{"function_tolerance", settings.function_tolerance},
                      {"gradient_tolerance", settings.gradient_tolerance},
                      {"parameter_tolerance", settings.parameter_tolerance},
                      {"prior_weight", settings.prior_weight}};
  for (const auto& setting : non_negative) {
    if (!std::isfinite(setting.value) || setting.value < 0.0) {
      fail(std::string(setting.name) + " must be finite and >= 0, got " + std::to_string(setting.value));
    }
  }
  if (settings.num_threads < 1) fail("num_threads must be >= 1, got " + std::to_string(settings.num_threads));
  if (!(settings.held_out_fraction >= 0.0 && settings.held_out_fraction < 1.0)) {
    fail("held_out_fraction must be in [0, 1), got " + std::to_string(settings.held_out_fraction));
  }
  const Eigen::VectorXd& weights = settings.joint_torque_weights;
  if (weights.size() != 0 && weights.size() != num_joints) {
    fail("joint_torque_weights must be empty or have one entry per joint (" + std::to_string(num_joints) + "), got " +
         std::to_string(weights.size()));
  }
  for (Eigen::Index j = 0; j < weights.size(); ++j) {
    if (!std::isfinite(weights(j)) || weights(j) <= 0.0) {
      fail("joint_torque_weights(" + std::to_string(j) + ") must be finite and > 0, got " + std::to_string(weights(j)));
    }
  }
}

/// Per-joint RMSE of `chain`'s Newton-Euler torques on samples [first, first + count); empty if count == 0.
Eigen::VectorXd TorqueRmse(const RigidBodyChain& chain, const InverseDynamicsSamples& samples, int first, int count) {
  if (count == 0) return Eigen::VectorXd();
  Eigen::VectorXd sum_squared = Eigen::VectorXd::Zero(chain.num_joints());
  for (int k = first; k < first + count; ++k) {
    const Eigen::VectorXd error =
        CalcInverseDynamics(chain, samples.q.col(k), samples.qdot.col(k), samples.qdd.col(k)) - samples.tau.col(k);
    sum_squared += error.cwiseAbs2();
  }
  return (sum_squared / count).cwiseSqrt();
}

/// The fit on training samples [0, num_training) of `training`; RMSEs on `held_out`'s samples
/// [held_out_first, held_out_first + num_held_out).
RigidBodyFitResult Fit(const RigidBodyChain& nominal, const InverseDynamicsSamples& training, int num_training,
                       const InverseDynamicsSamples& held_out, int held_out_first, int num_held_out,
                       const RigidBodyFitSettings& settings) {
  const auto start_time = std::chrono::steady_clock::now();
  const int n = nominal.num_joints();
  if (num_training < kMinTrainingSamples) {
    throw std::invalid_argument("FitRigidBodyParameters: needs at least " + std::to_string(kMinTrainingSamples) +
                                " training samples, got " + std::to_string(num_training) + " (after holding out " +
                                std::to_string(num_held_out) + ")");
  }
  std::vector<double> theta(kP * n);
  std::vector<double> nominal_theta(kP * n);
  for (int i = 0; i < n; ++i) {
    const ChainJoint& joint = nominal.joints[i];
    if (!IsPhysicallyConsistent(joint.link)) {
      throw std::invalid_argument("FitRigidBodyParameters: the nominal link '" + joint.link_name + "' of joint '" +
                                  joint.name + "' (index " + std::to_string(i) +
                                  ") is not physically consistent (mass > 0, inertia about the COM positive "
                                  "definite with the triangle inequality); the fit starts from it");
    }
    Eigen::Map<LogCholeskyParameters>(nominal_theta.data() + kP * i) = InertialParametersToLogCholesky(joint.link);
  }
  theta = nominal_theta;

  const Eigen::VectorXd sqrt_weights = settings.joint_torque_weights.size() == 0
                                           ? Eigen::VectorXd::Ones(n)
                                           : Eigen::VectorXd(settings.joint_torque_weights.cwiseSqrt());
  CompressedEquations equations = Compress(nominal, training, 0, num_training, sqrt_weights);
  const double constant_residual_squared = equations.constant_residual_squared;

  // Sum of squared weighted torque residuals of the nominal model: the scale of the prior continuation.
  const double nominal_data_cost =
      (equations.r * InertialParameterVector(nominal) - equations.b).squaredNorm() + constant_residual_squared;

  double prior_sqrt_weight = 0.0;  // read by the prior's residual blocks at every evaluation
  ceres::Problem problem;
  std::vector<double*> blocks;
  for (int i = 0; i < n; ++i) blocks.push_back(theta.data() + kP * i);
  problem.AddResidualBlock(new CompressedTorqueCost(std::move(equations), n), nullptr, blocks);
  for (int i = 0; i < n; ++i) {
    problem.AddResidualBlock(new LogCholeskyPriorCost(nominal_theta.data() + kP * i, &prior_sqrt_weight), nullptr,
                             blocks[i]);
  }
  ceres::Solver::Options options;
  options.minimizer_type = ceres::TRUST_REGION;
  options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = settings.max_iterations;
  options.function_tolerance = settings.function_tolerance;
  options.gradient_tolerance = settings.gradient_tolerance;
  options.parameter_tolerance = settings.parameter_tolerance;
  options.num_threads = settings.num_threads;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;

  // Continuation: the log-Cholesky map flattens towards the boundary of consistency (d_i -> -inf), and a direct
  // start lets Levenberg-Marquardt step into that region along the directions the torques cannot see and stall
  // there. So the fit first solves with a prior as strong as the data, then relaxes it 100x per stage, warm-
  // started, down to the configured weight; every stage's optimum is interior, and the path leads to the
  // configured problem's optimum.
  std::vector<double> stage_weights;
  for (double weight = nominal_data_cost;
       weight > settings.prior_weight && weight > kContinuationFloor * nominal_data_cost;
       weight *= kContinuationFactor) {
    stage_weights.push_back(weight);
  }
  stage_weights.push_back(settings.prior_weight);
  ceres::Solver::Summary summary;
  int iterations = 0;
  for (size_t stage = 0; stage < stage_weights.size(); ++stage) {
    prior_sqrt_weight = std::sqrt(stage_weights[stage]);
    const bool last = stage + 1 == stage_weights.size();
    // The intermediate stages only need to bring the start of the next one near the path.
    options.function_tolerance = last ? settings.function_tolerance : kStageFunctionTolerance;
    options.parameter_tolerance = last ? settings.parameter_tolerance : kStageFunctionTolerance;
    ceres::Solve(options, &problem, &summary);
    iterations += summary.num_successful_steps + summary.num_unsuccessful_steps;
  }

  RigidBodyFitResult result;
  result.log_cholesky_parameters = Eigen::Map<const Eigen::VectorXd>(theta.data(), kP * n);
  result.inertial_parameters.resize(kP * n);
  for (int i = 0; i < n; ++i) {
    result.inertial_parameters.segment<kP>(kP * i) =
        LogCholeskyToInertialParameters(result.log_cholesky_parameters.segment<kP>(kP * i));
  }
  result.fitted_chain = nominal;
  for (int i = 0; i < n; ++i) {
    result.fitted_chain.joints[i].link = LogCholeskyToLinkInertia(result.log_cholesky_parameters.segment<kP>(kP * i));
    result.link_inertias.push_back(result.fitted_chain.joints[i].link);
  }
  result.num_training_samples = num_training;
  result.num_held_out_samples = num_held_out;
  result.training_rmse = TorqueRmse(result.fitted_chain, training, 0, num_training);
  result.held_out_rmse = TorqueRmse(result.fitted_chain, held_out, held_out_first, num_held_out);
  result.nominal_held_out_rmse = TorqueRmse(nominal, held_out, held_out_first, num_held_out);
  result.iterations = iterations;
  result.continuation_stages = static_cast<int>(stage_weights.size());
  result.termination = std::string(ceres::TerminationTypeToString(summary.termination_type)) + ": " + summary.message;
  result.converged = summary.termination_type == ceres::CONVERGENCE;
  // Ceres' cost is half the sum of squares, without the constant the compression removed. At the nominal
  // parameters the prior term is zero.
  result.initial_cost = nominal_data_cost;
  result.final_cost = 2.0 * summary.final_cost + constant_residual_squared;
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return result;
}

}  // namespace

LinkInertialParameters LogCholeskyToInertialParameters(const LogCholeskyParameters& theta) {
  LinkInertialParameters pi;
  LogCholeskyToPi(theta.data(), pi.data());
  return pi;
}

LinkInertia LogCholeskyToLinkInertia(const LogCholeskyParameters& theta) {
  // Straight from U, without the cancellation of I_com = I_origin - m (c^T c E - c c^T): m = e^(2 alpha),
  // c = t, Sigma_com = m V V^T, I_com = tr(Sigma_com) E - Sigma_com.
  Eigen::Matrix3d v;
  v << std::exp(theta(1)), theta(4), theta(6), 0.0, std::exp(theta(2)), theta(5), 0.0, 0.0, std::exp(theta(3));
  LinkInertia link;
  link.mass_kg = std::exp(2.0 * theta(0));
  link.com_m = theta.tail<3>();
  const Eigen::Matrix3d sigma_com = link.mass_kg * v * v.transpose();
  link.inertia_com = sigma_com.trace() * Eigen::Matrix3d::Identity() - sigma_com;
  return link;
}

LogCholeskyParameters InertialParametersToLogCholesky(const LinkInertia& link) {
  if (!IsPhysicallyConsistent(link)) {
    throw std::invalid_argument(
        "InertialParametersToLogCholesky: the link is not physically consistent (its pseudo-inertia is not positive "
        "definite)");
  }
  // J = U U^T with U upper triangular: a Cholesky factorisation run from the last row and column backwards.
  const Eigen::Matrix4d j = PseudoInertia(link);
  Eigen::Matrix4d u = Eigen::Matrix4d::Zero();
  for (int col = 3; col >= 0; --col) {
    const double pivot = j(col, col) - u.row(col).tail(3 - col).squaredNorm();
    if (!(pivot > 0.0)) {
      throw std::invalid_argument(
          "InertialParametersToLogCholesky: the pseudo-inertia is not numerically positive "
          "definite");
    }
    u(col, col) = std::sqrt(pivot);
    for (int row = 0; row < col; ++row) {
      u(row, col) = (j(row, col) - u.row(row).tail(3 - col).dot(u.row(col).tail(3 - col))) / u(col, col);
    }
  }
  const Eigen::Matrix4d v = u / u(3, 3);
  LogCholeskyParameters theta;
  theta << std::log(u(3, 3)), std::log(v(0, 0)), std::log(v(1, 1)), std::log(v(2, 2)), v(0, 1), v(1, 2), v(0, 2),
      v(0, 3), v(1, 3), v(2, 3);
  return theta;
}

RigidBodyFitResult FitRigidBodyParameters(const RigidBodyChain& nominal, const InverseDynamicsSamples& samples,
                                          const RigidBodyFitSettings& settings) {
  CheckSettings(settings, nominal.num_joints());
  CheckSamples(nominal, samples, "sample");
  const int total = samples.num_samples();
  const int num_held_out = static_cast<int>(std::lround(settings.held_out_fraction * total));
  return Fit(nominal, samples, total - num_held_out, samples, total - num_held_out, num_held_out, settings);
}

RigidBodyFitResult FitRigidBodyParameters(const RigidBodyChain& nominal, const InverseDynamicsSamples& training,
                                          const InverseDynamicsSamples& held_out,
                                          const RigidBodyFitSettings& settings) {
  CheckSettings(settings, nominal.num_joints());
  CheckSamples(nominal, training, "sample");
  CheckSamples(nominal, held_out, "held-out sample");
  return Fit(nominal, training, training.num_samples(), held_out, 0, held_out.num_samples(), settings);
}

}  // namespace idlearn
