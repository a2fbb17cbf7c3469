#include "blocks/kalman_acceleration_estimator.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <stdexcept>
#include <string>

#include "blocks/framework/context.h"
#include "solvers/message_number.h"

namespace idlearn {
namespace {

constexpr int kMaxDoublingSteps = 200;

void CheckPositiveFinite(const char* name, const char* units, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw std::invalid_argument(std::string("KalmanAccelerationEstimator: ") + name + " must be finite and > 0 [" +
                                units + "], got " + MessageNumber(value));
  }
}

/// The stabilising solution of the filter's Riccati equation for the model scaled to unit period and
/// unit measurement variance (z = [q, qdot dt, qdd dt^2] / sigma): the predicted covariance X of
///   X = F X F^T - F X H^T (H X H^T + 1)^-1 H X F^T + lambda M,
/// by structure-preserving doubling (quadratic convergence). Returns false if it does not converge to a
/// finite, symmetric positive definite matrix.
bool SolveScaledRiccati(double lambda, Eigen::Matrix3d& solution) {
  Eigen::Matrix3d f;
  f << 1.0, 1.0, 0.5,  //
      0.0, 1.0, 1.0,   //
      0.0, 0.0, 1.0;
  Eigen::Matrix3d m;
  m << 1.0 / 20.0, 1.0 / 8.0, 1.0 / 6.0,  //
      1.0 / 8.0, 1.0 / 3.0, 1.0 / 2.0,    //
      1.0 / 6.0, 1.0 / 2.0, 1.0;
  // The dual control equation X = A^T X (I + G X)^-1 A + Hq with A = F^T, G = H^T R^-1 H, Hq = Q.
  Eigen::Matrix3d a = f.transpose();
  Eigen::Matrix3d g = Eigen::Matrix3d::Zero();
  g(0, 0) = 1.0;
  Eigen::Matrix3d h = lambda * m;
  const Eigen::Matrix3d identity = Eigen::Matrix3d::Identity();
  for (int step = 0; step < kMaxDoublingSteps; ++step) {
    const Eigen::PartialPivLU<Eigen::Matrix3d> w(identity + g * h);
    const Eigen::Matrix3d w_inv_a = w.solve(a);
    const Eigen::Matrix3d w_inv_g = w.solve(g);
    const Eigen::Matrix3d next_h = h + a.transpose() * h * w_inv_a;
    const Eigen::Matrix3d next_g = g + a * w_inv_g * a.transpose();
    a = a * w_inv_a;
    const double change = (next_h - h).norm();
    h = 0.5 * (next_h + next_h.transpose());
    g = 0.5 * (next_g + next_g.transpose());
    if (!h.allFinite() || !g.allFinite() || !a.allFinite()) return false;
    if (change <= 1e-15 * h.norm()) {
      solution = h;
      return Eigen::LLT<Eigen::Matrix3d>(h).info() == Eigen::Success;
    }
  }
  return false;
}

}  // namespace

KalmanAccelerationEstimator::KalmanAccelerationEstimator(int num_joints, double period_sec, double measurement_std,
                                                         double jerk_psd)
    : num_joints_(num_joints), period_sec_(period_sec), measurement_std_(measurement_std), jerk_psd_(jerk_psd) {
  if (num_joints < 1) {
    throw std::invalid_argument("KalmanAccelerationEstimator: num_joints must be >= 1, got " +
                                std::to_string(num_joints));
  }
  CheckPositiveFinite("period_sec", "s", period_sec);
  CheckPositiveFinite("measurement_std", "units", measurement_std);
  CheckPositiveFinite("jerk_psd", "units^2/s^5", jerk_psd);
  const double dt = period_sec;
  const double sigma2 = measurement_std * measurement_std;
  const double lambda = jerk_psd * std::pow(dt, 5) / sigma2;
  Eigen::Matrix3d scaled_predicted;
  if (!(lambda > 0.0) || !std::isfinite(lambda) || !SolveScaledRiccati(lambda, scaled_predicted)) {
    throw std::invalid_argument(
        "KalmanAccelerationEstimator: jerk_psd * period_sec^5 / measurement_std^2 = " + MessageNumber(lambda) +
        " (jerk_psd " + MessageNumber(jerk_psd) + ", measurement_std " + MessageNumber(measurement_std) +
        ", period_sec " + MessageNumber(period_sec) + ") gives no finite steady-state Kalman gain");
  }
  transition_ << 1.0, dt, 0.5 * dt * dt,  //
      0.0, 1.0, dt,                       //
      0.0, 0.0, 1.0;
  process_covariance_ << std::pow(dt, 5) / 20.0, std::pow(dt, 4) / 8.0, std::pow(dt, 3) / 6.0,  //
      std::pow(dt, 4) / 8.0, std::pow(dt, 3) / 3.0, dt * dt / 2.0,                              //
      std::pow(dt, 3) / 6.0, dt * dt / 2.0, dt;
  process_covariance_ *= jerk_psd;

  // Gain, filtered covariance and lag-one smoother in the scaled model, then back to physical units:
  // x = sigma D z with D = diag(1, 1/dt, 1/dt^2).
  Eigen::Matrix3d scaled_f;
  scaled_f << 1.0, 1.0, 0.5,  //
      0.0, 1.0, 1.0,          //
      0.0, 0.0, 1.0;
  const Eigen::Vector3d scaled_gain = scaled_predicted.col(0) / (scaled_predicted(0, 0) + 1.0);
  Eigen::Matrix3d i_minus_kh = Eigen::Matrix3d::Identity();
  i_minus_kh.col(0) -= scaled_gain;
  Eigen::Matrix3d scaled_filtered =
      i_minus_kh * scaled_predicted * i_minus_kh.transpose() + scaled_gain * scaled_gain.transpose();  // Joseph form
  scaled_filtered = 0.5 * (scaled_filtered + scaled_filtered.transpose()).eval();
  // J = P F^T P-^-1, i.e. J^T = P-^-1 F P (Cholesky: accurate on these graded matrices).
  const Eigen::Matrix3d scaled_j =
      Eigen::LLT<Eigen::Matrix3d>(scaled_predicted).solve(scaled_f * scaled_filtered).transpose();
  Eigen::Matrix3d scaled_smoothed =
      scaled_filtered + scaled_j * (scaled_filtered - scaled_predicted) * scaled_j.transpose();
  scaled_smoothed = 0.5 * (scaled_smoothed + scaled_smoothed.transpose()).eval();

  const Eigen::Vector3d d(1.0, 1.0 / dt, 1.0 / (dt * dt));
  gain_ = d.cwiseProduct(scaled_gain);
  lag_one_gain_ = d.cwiseProduct(scaled_j * scaled_gain);
  const Eigen::Matrix3d dd = sigma2 * d * d.transpose();
  predicted_covariance_ = dd.cwiseProduct(scaled_predicted);
  covariance_ = dd.cwiseProduct(scaled_filtered);
  lag_one_covariance_ = dd.cwiseProduct(scaled_smoothed);

  q_ = DeclareInputPort("q", num_joints);
  DeclareOutputPort("qdot", num_joints, &KalmanAccelerationEstimator::CalcVelocity);
  DeclareOutputPort("qdd_actual", num_joints, &KalmanAccelerationEstimator::CalcAcceleration);
  state_ = DeclareDiscreteState("filtered_state", Eigen::VectorXd::Zero(3 * num_joints));
  rejected_samples_ = DeclareDiscreteState("rejected_samples", Eigen::VectorXd::Zero(1));
  DeclarePeriodicUpdate(period_sec, &KalmanAccelerationEstimator::Update);
}

void KalmanAccelerationEstimator::SetInitialMotion(Context& context, const Eigen::VectorXd& q0,
                                                   const Eigen::VectorXd& qdot0, const Eigen::VectorXd& qdd0) const {
  if (q0.size() != num_joints_ || qdot0.size() != num_joints_ || qdd0.size() != num_joints_) {
    throw std::invalid_argument("KalmanAccelerationEstimator::SetInitialMotion: q0, qdot0 and qdd0 must have " +
                                std::to_string(num_joints_) + " entries");
  }
  if (!q0.allFinite() || !qdot0.allFinite() || !qdd0.allFinite()) {
    throw std::invalid_argument("KalmanAccelerationEstimator::SetInitialMotion: q0, qdot0 and qdd0 must be finite");
  }
  const double dt = period_sec_;
  Eigen::VectorXd state(3 * num_joints_);
  for (int j = 0; j < num_joints_; ++j) {
    state[3 * j] = q0[j] - qdot0[j] * dt + 0.5 * qdd0[j] * dt * dt;
    state[3 * j + 1] = qdot0[j] - qdd0[j] * dt;
    state[3 * j + 2] = qdd0[j];
  }
  context.SetDiscreteState(*this, state_, state);
}

std::int64_t KalmanAccelerationEstimator::RejectedSamples(const Context& context) const {
  return static_cast<std::int64_t>(context.discrete_state(*this, rejected_samples_)[0]);
}

bool KalmanAccelerationEstimator::SampleFinite(const BlockContext& context) const {
  return context.input(q_).allFinite();
}

void KalmanAccelerationEstimator::CalcVelocity(const BlockContext& context, VectorView out) const {
  const auto q = context.input(q_);
  const auto x = context.discrete_state(state_);
  const bool finite = SampleFinite(context);
  for (int j = 0; j < num_joints_; ++j) {
    const Eigen::Vector3d predicted = transition_ * Eigen::Vector3d(x.segment<3>(3 * j));
    const double innovation = finite ? q[j] - predicted[0] : 0.0;
    out[j] = predicted[1] + gain_[1] * innovation;
  }
}

void KalmanAccelerationEstimator::CalcAcceleration(const BlockContext& context, VectorView out) const {
  const auto q = context.input(q_);
  const auto x = context.discrete_state(state_);
  const bool finite = SampleFinite(context);
  for (int j = 0; j < num_joints_; ++j) {
    const Eigen::Vector3d previous = x.segment<3>(3 * j);
    const double innovation = finite ? q[j] - transition_.row(0).dot(previous) : 0.0;
    out[j] = previous[2] + lag_one_gain_[2] * innovation;
  }
}

void KalmanAccelerationEstimator::Update(const BlockContext& context, DiscreteValues& next) const {
  const auto q = context.input(q_);
  const auto x = context.discrete_state(state_);
  const bool finite = SampleFinite(context);
  auto x_next = next.get(state_);
  for (int j = 0; j < num_joints_; ++j) {
    const Eigen::Vector3d predicted = transition_ * Eigen::Vector3d(x.segment<3>(3 * j));
    const double innovation = finite ? q[j] - predicted[0] : 0.0;
    x_next.segment<3>(3 * j) = predicted + gain_ * innovation;
  }
  if (!finite) next.get(rejected_samples_)[0] += 1.0;
}

}  // namespace idlearn
