#include "blocks/savitzky_golay_estimator.h"

#include <Eigen/QR>
#include <cmath>
#include <stdexcept>
#include <string>

#include "blocks/framework/context.h"
#include "solvers/message_number.h"

namespace idlearn {
namespace {

void CheckWindow(int window_size, int polynomial_order) {
  if (window_size < SavitzkyGolayEstimator::kMinWindowSize || window_size > SavitzkyGolayEstimator::kMaxWindowSize) {
    throw std::invalid_argument("SavitzkyGolayEstimator: window_size must be in [" +
                                std::to_string(SavitzkyGolayEstimator::kMinWindowSize) + ", " +
                                std::to_string(SavitzkyGolayEstimator::kMaxWindowSize) + "] samples, got " +
                                std::to_string(window_size));
  }
  if (polynomial_order < SavitzkyGolayEstimator::kMinPolynomialOrder || polynomial_order > window_size - 1) {
    throw std::invalid_argument("SavitzkyGolayEstimator: polynomial_order must be in [" +
                                std::to_string(SavitzkyGolayEstimator::kMinPolynomialOrder) + ", window_size - 1 = " +
                                std::to_string(window_size - 1) + "], got " + std::to_string(polynomial_order));
  }
}

void CheckPeriod(double period_sec) {
  if (!(period_sec > 0.0) || !std::isfinite(period_sec)) {
    throw std::invalid_argument("SavitzkyGolayEstimator: period_sec must be finite and > 0 [s], got " +
                                MessageNumber(period_sec));
  }
}

}  // namespace

Eigen::VectorXd SavitzkyGolayEstimator::FitWeights(int window_size, int polynomial_order, int derivative,
                                                   double lag_ticks, double period_sec) {
  CheckWindow(window_size, polynomial_order);
  CheckPeriod(period_sec);
  if (derivative < 0 || derivative > polynomial_order) {
    throw std::invalid_argument("SavitzkyGolayEstimator: derivative must be in [0, polynomial_order = " +
                                std::to_string(polynomial_order) + "], got " + std::to_string(derivative));
  }
  if (!std::isfinite(lag_ticks)) {
    throw std::invalid_argument("SavitzkyGolayEstimator: lag_ticks must be finite, got " + MessageNumber(lag_ticks));
  }
  const int m = window_size;
  const int n = polynomial_order + 1;
  // Sample i (0 = oldest) lies (m - 1 - i) ticks before the newest; s maps the window onto [-1, 1].
  const double half = 0.5 * (m - 1);
  const auto scaled = [half, m](double ticks_before_newest) { return (m - 1 - ticks_before_newest - half) / half; };
  // Chebyshev basis T_j(s_i) (orthogonal enough on equispaced points to keep the QR well conditioned).
  Eigen::MatrixXd basis(m, n);
  for (int i = 0; i < m; ++i) {
    const double s = scaled(m - 1 - i);
    basis(i, 0) = 1.0;
    basis(i, 1) = s;
    for (int j = 2; j < n; ++j) basis(i, j) = 2.0 * s * basis(i, j - 1) - basis(i, j - 2);
  }
  // The derivative-th derivatives of T_j at the evaluation point, by differentiating the recurrence
  // T_{j+1} = 2 s T_j - T_{j-1}: T^(d)_{j+1} = 2 d T^(d-1)_j + 2 s T^(d)_j - T^(d)_{j-1}.
  const double s0 = scaled(lag_ticks);
  Eigen::MatrixXd values = Eigen::MatrixXd::Zero(derivative + 1, n);  // row d: T^(d)_j(s0)
  values(0, 0) = 1.0;
  values(0, 1) = s0;
  if (derivative >= 1) values(1, 1) = 1.0;
  for (int j = 1; j + 1 < n; ++j) {
    for (int d = 0; d <= derivative; ++d) {
      values(d, j + 1) = 2.0 * s0 * values(d, j) - values(d, j - 1) + (d > 0 ? 2.0 * d * values(d - 1, j) : 0.0);
    }
  }
  // Least squares: coefficients c = R^-1 Q^T q, derivative b^T c with b = values.row(derivative); so the
  // weights are w = Q R^-T b, scaled from s to seconds (ds/dt = 1 / (half dt)).
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(basis);
  const Eigen::VectorXd b = values.row(derivative).transpose();
  const Eigen::VectorXd z = qr.matrixQR().topLeftCorner(n, n).triangularView<Eigen::Upper>().transpose().solve(b);
  const Eigen::MatrixXd thin_q = qr.householderQ() * Eigen::MatrixXd::Identity(m, n);
  return thin_q * z / std::pow(half * period_sec, derivative);
}

SavitzkyGolayEstimator::SavitzkyGolayEstimator(int num_joints, double period_sec, int window_size, int polynomial_order)
    : num_joints_(num_joints), period_sec_(period_sec), window_size_(window_size), polynomial_order_(polynomial_order) {
  if (num_joints < 1) {
    throw std::invalid_argument("SavitzkyGolayEstimator: num_joints must be >= 1, got " + std::to_string(num_joints));
  }
  CheckPeriod(period_sec);
  CheckWindow(window_size, polynomial_order);
  velocity_weights_ = FitWeights(window_size, polynomial_order, 1, kVelocityLagTicks, period_sec);
  acceleration_weights_ = FitWeights(window_size, polynomial_order, 2, kAccelerationLagTicks, period_sec);
  q_ = DeclareInputPort("q", num_joints);
  DeclareOutputPort("qdot", num_joints, &SavitzkyGolayEstimator::CalcVelocity);
  DeclareOutputPort("qdd_actual", num_joints, &SavitzkyGolayEstimator::CalcAcceleration);
  history_ = DeclareDiscreteState("q_history", Eigen::VectorXd::Zero(num_joints * (window_size - 1)));
  head_ = DeclareDiscreteState("history_head", Eigen::VectorXd::Zero(1));
  DeclarePeriodicUpdate(period_sec, &SavitzkyGolayEstimator::Update);
}

void SavitzkyGolayEstimator::SetInitialMotion(Context& context, const Eigen::VectorXd& q0, const Eigen::VectorXd& qdot0,
                                              const Eigen::VectorXd& qdd0) const {
  if (q0.size() != num_joints_ || qdot0.size() != num_joints_ || qdd0.size() != num_joints_) {
    throw std::invalid_argument("SavitzkyGolayEstimator::SetInitialMotion: q0, qdot0 and qdd0 must have " +
                                std::to_string(num_joints_) + " entries");
  }
  if (!q0.allFinite() || !qdot0.allFinite() || !qdd0.allFinite()) {
    throw std::invalid_argument("SavitzkyGolayEstimator::SetInitialMotion: q0, qdot0 and qdd0 must be finite");
  }
  const int slots = window_size_ - 1;
  Eigen::VectorXd history(num_joints_ * slots);
  for (int slot = 0; slot < slots; ++slot) {
    const double t = -(slots - slot) * period_sec_;  // slot 0 is the oldest (head 0)
    for (int j = 0; j < num_joints_; ++j) history[j * slots + slot] = q0[j] + qdot0[j] * t + 0.5 * qdd0[j] * t * t;
  }
  context.SetDiscreteState(*this, history_, history);
  context.SetDiscreteState(*this, head_, Eigen::VectorXd::Zero(1));
}

void SavitzkyGolayEstimator::Filter(const BlockContext& context, const Eigen::VectorXd& weights, VectorView out) const {
  const int slots = window_size_ - 1;
  const auto q = context.input(q_);
  const double* history = context.discrete_state(history_).data();
  const int head = static_cast<int>(context.discrete_state(head_)[0]);
  const double* w = weights.data();
  for (int j = 0; j < num_joints_; ++j) {
    const double* ring = history + j * slots;
    // Oldest first: slots head..slots-1, then 0..head-1, then the current sample.
    double sum = 0.0;
    int i = 0;
    for (int slot = head; slot < slots; ++slot) sum += w[i++] * ring[slot];
    for (int slot = 0; slot < head; ++slot) sum += w[i++] * ring[slot];
    out[j] = sum + w[slots] * q[j];
  }
}

void SavitzkyGolayEstimator::CalcVelocity(const BlockContext& context, VectorView out) const {
  Filter(context, velocity_weights_, out);
}

void SavitzkyGolayEstimator::CalcAcceleration(const BlockContext& context, VectorView out) const {
  Filter(context, acceleration_weights_, out);
}

void SavitzkyGolayEstimator::Update(const BlockContext& context, DiscreteValues& next) const {
  const int slots = window_size_ - 1;
  const int head = static_cast<int>(context.discrete_state(head_)[0]);
  const auto q = context.input(q_);
  auto history = next.get(history_);
  for (int j = 0; j < num_joints_; ++j) history[j * slots + head] = q[j];
  next.get(head_)[0] = static_cast<double>(head + 1 == slots ? 0 : head + 1);
}

}  // namespace idlearn
