#include "solvers/squared_exponential_gp.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "solvers/kernel_exp.h"

namespace idlearn {
namespace {

constexpr double kLogTwoPi = 1.8378770664093454835606594728112;  // log(2 pi)
constexpr double kInitialRelativeJitter = 1e-10;                 // times trace(K) / n
constexpr double kJitterGrowth = 10.0;
constexpr int kJitterAttempts = 7;  // 1e-10 ... 1e-4 times trace(K) / n

bool SameHyperparameters(const GpHyperparameters& a, const GpHyperparameters& b) {
  return a.noise_std == b.noise_std && a.signal_std == b.signal_std && a.length_scale == b.length_scale;
}

bool IsPositiveFinite(double value) { return std::isfinite(value) && value > 0.0; }

/// In-place left-looking Cholesky factorisation of the lower triangle of `a` (upper part untouched),
/// from column `first` on: columns < first must already hold L (rows >= first of them included).
/// Returns false if a pivot is not positive and finite.
bool CholeskyInPlace(Eigen::Ref<Eigen::MatrixXd> a, Eigen::Index first = 0) {
  const Eigen::Index n = a.rows();
  for (Eigen::Index j = first; j < n; ++j) {
    const Eigen::Index below = n - j;
    if (j > 0) {
      a.col(j).tail(below).noalias() -= a.block(j, 0, below, j) * a.row(j).head(j).transpose();
    }
    const double pivot = a(j, j);
    if (!(pivot > 0.0) || !std::isfinite(pivot)) return false;
    const double diagonal = std::sqrt(pivot);
    a(j, j) = diagonal;
    a.col(j).tail(below - 1) *= 1.0 / diagonal;
  }
  return true;
}

std::string Dimensions(Eigen::Index rows, Eigen::Index cols) {
  return std::to_string(rows) + " x " + std::to_string(cols);
}

}  // namespace

SquaredExponentialGp::SquaredExponentialGp(int capacity) : capacity_(capacity) {
  if (capacity < 1) {
    throw std::invalid_argument("SquaredExponentialGp: capacity must be >= 1, got " + std::to_string(capacity));
  }
  for (FitSlot& slot : slots_) {
    slot.factor = Eigen::MatrixXd::Zero(capacity, capacity);
    slot.length_scale_derivative = Eigen::MatrixXd::Zero(capacity, capacity);
    slot.kernel_exp = Eigen::MatrixXd::Zero(capacity, capacity);
    slot.distances = Eigen::MatrixXd::Zero(capacity, capacity);
    slot.exp_scale = std::numeric_limits<double>::quiet_NaN();
    slot.alpha = Eigen::VectorXd::Zero(capacity);
    slot.log_marginal_likelihood = -std::numeric_limits<double>::infinity();
  }
  inverse_factor_ = Eigen::MatrixXd::Zero(capacity, capacity);
  scratch_ = Eigen::VectorXd::Zero(capacity);
  last_changed_row_ = Eigen::VectorXi::Zero(capacity);
}

void SquaredExponentialGp::ComputeSquaredDistances(const Eigen::Ref<const Eigen::MatrixXd>& inputs,
                                                   Eigen::Ref<Eigen::MatrixXd> out) {
  const Eigen::Index n = inputs.cols();
  if (out.rows() != n || out.cols() != n) {
    throw std::invalid_argument("SquaredExponentialGp::ComputeSquaredDistances: out must be " + Dimensions(n, n) +
                                ", got " + Dimensions(out.rows(), out.cols()));
  }
  for (Eigen::Index j = 0; j < n; ++j) {
    out(j, j) = 0.0;
    for (Eigen::Index i = j + 1; i < n; ++i) {
      const double sum = (inputs.col(i) - inputs.col(j)).squaredNorm();
      out(i, j) = sum;
      out(j, i) = sum;
    }
  }
}

void SquaredExponentialGp::ComputeSquaredDistancesToPoint(const Eigen::Ref<const Eigen::MatrixXd>& inputs,
                                                          const Eigen::Ref<const Eigen::VectorXd>& query,
                                                          Eigen::Ref<Eigen::VectorXd> out) {
  if (query.size() != inputs.rows() || out.size() != inputs.cols()) {
    throw std::invalid_argument(
        "SquaredExponentialGp::ComputeSquaredDistancesToPoint: inputs are " + Dimensions(inputs.rows(), inputs.cols()) +
        ", so query must have size " + std::to_string(inputs.rows()) + " (got " + std::to_string(query.size()) +
        ") and out size " + std::to_string(inputs.cols()) + " (got " + std::to_string(out.size()) + ")");
  }
  for (Eigen::Index i = 0; i < inputs.cols(); ++i) out(i) = (inputs.col(i) - query).squaredNorm();
}

Eigen::Index SquaredExponentialGp::RefreshKernelExp(const Eigen::Ref<const Eigen::MatrixXd>& squared_distances,
                                                    Eigen::Index reusable_size, FitSlot& slot) {
  const Eigen::Index n = squared_distances.rows();
  const double scale = -0.5 / (slot.theta.length_scale * slot.theta.length_scale);
  const Eigen::Index memo = slot.exp_scale == scale ? std::min<Eigen::Index>(slot.exp_size, n) : 0;
  Eigen::Index first_row = n;  // first row of K that differs from the reusable factor's
  for (Eigen::Index j = 0; j < n; ++j) {
    const double* distances = squared_distances.col(j).data();
    double* exps = slot.kernel_exp.col(j).data();
    double* stored = slot.distances.col(j).data();
    Eigen::Index last_changed = -1;
    const Eigen::Index known = std::max(j, memo);  // rows j..known-1 may be reused
    for (Eigen::Index i = j; i < known; ++i) {
      if (distances[i] != stored[i]) {
        stored[i] = distances[i];
        exps[i] = KernelExp(scale * distances[i]);
        last_changed = i;
        first_row = std::min(first_row, i);
      }
    }
    if (known < n) {  // new entries: all at once
      for (Eigen::Index i = known; i < n; ++i) {
        stored[i] = distances[i];
        exps[i] = scale * distances[i];
      }
      KernelExp(exps + known, exps + known, static_cast<int>(n - known));
    }
    // Rows beyond the reusable factor are new to it, as are the new entries.
    const Eigen::Index new_from = std::max(j, std::min(known, reusable_size));
    if (new_from < n) {
      last_changed = n - 1;
      first_row = std::min(first_row, new_from);
    }
    last_changed_row_(j) = static_cast<int>(last_changed);
  }
  slot.exp_size = static_cast<int>(n);
  slot.exp_scale = scale;
  // The factor's columns < s stay valid if K changed only in row s and in columns >= s, s = first_row.
  for (Eigen::Index j = 0; j < first_row; ++j) {
    if (last_changed_row_(j) > first_row) return 0;
  }
  return first_row;
}

void SquaredExponentialGp::FormKernel(Eigen::Index n, double jitter, Eigen::Index first, FitSlot& slot) {
  const double signal_variance = slot.theta.signal_std * slot.theta.signal_std;
  const double diagonal = slot.theta.noise_std * slot.theta.noise_std + jitter;
  for (Eigen::Index j = first; j < n; ++j) {
    const double* exps = slot.kernel_exp.col(j).data();
    double* kernel = slot.factor.col(j).data();
    for (Eigen::Index i = j; i < n; ++i) kernel[i] = signal_variance * exps[i];
    kernel[j] += diagonal;
  }
}

void SquaredExponentialGp::FormLengthScaleDerivative(Eigen::Index n, Eigen::Index first, FitSlot& slot) {
  const double signal_variance = slot.theta.signal_std * slot.theta.signal_std;
  const double inverse_length_squared = 1.0 / (slot.theta.length_scale * slot.theta.length_scale);
  const auto entry = [&](Eigen::Index i, Eigen::Index j) {
    const double distance = slot.distances(i, j);
    slot.length_scale_derivative(i, j) = signal_variance * slot.kernel_exp(i, j) * distance * inverse_length_squared;
  };
  if (first >= n) return;                                    // K unchanged
  for (Eigen::Index j = 0; j < first; ++j) entry(first, j);  // row `first` left of the diagonal
  for (Eigen::Index j = first; j < n; ++j) {
    for (Eigen::Index i = j; i < n; ++i) entry(i, j);
  }
}

bool SquaredExponentialGp::Fit(const Eigen::Ref<const Eigen::MatrixXd>& squared_distances,
                               const Eigen::Ref<const Eigen::VectorXd>& targets, const GpHyperparameters& theta) {
  const Eigen::Index n = targets.size();
  if (n < 1 || n > capacity_) {
    throw std::invalid_argument("SquaredExponentialGp::Fit: number of targets must be in [1, " +
                                std::to_string(capacity_) + "], got " + std::to_string(n));
  }
  if (squared_distances.rows() != n || squared_distances.cols() != n) {
    throw std::invalid_argument("SquaredExponentialGp::Fit: squared_distances must be " + Dimensions(n, n) + ", got " +
                                Dimensions(squared_distances.rows(), squared_distances.cols()));
  }
  if (!IsPositiveFinite(theta.noise_std) || !IsPositiveFinite(theta.signal_std) ||
      !IsPositiveFinite(theta.length_scale)) {
    throw std::invalid_argument(
        "SquaredExponentialGp::Fit: noise_std, signal_std and length_scale must be "
        "finite and > 0, got " +
        std::to_string(theta.noise_std) + ", " + std::to_string(theta.signal_std) + ", " +
        std::to_string(theta.length_scale));
  }

  // Write into the slot that does not hold the checkpoint. Its previous fit (if at the same
  // hyperparameters and without jitter) keeps its Cholesky columns left of the first changed row.
  const int target_slot = (current_ == checkpoint_) ? 1 - current_ : current_;
  current_ = target_slot;
  FitSlot& slot = slots_[target_slot];
  const Eigen::Index reusable_size =
      (slot.size > 0 && slot.jitter == 0.0 && SameHyperparameters(slot.theta, theta)) ? slot.size : 0;
  slot.theta = theta;
  slot.size = 0;
  slot.log_marginal_likelihood = -std::numeric_limits<double>::infinity();
  if (!targets.allFinite()) return false;

  auto factor = slot.factor.topLeftCorner(n, n);
  const Eigen::Index first = RefreshKernelExp(squared_distances, reusable_size, slot);
  FormLengthScaleDerivative(n, first, slot);
  double jitter = 0.0;
  bool factorised = false;
  if (first > 0) {
    // Row `first` of L by forward substitution with the unchanged leading factor, then the columns from
    // `first` on (the columns left of it are those of the reused factor).
    const double signal_variance = theta.signal_std * theta.signal_std;
    if (first < n) {
      auto row = scratch_.head(first);
      for (Eigen::Index c = 0; c < first; ++c) row(c) = signal_variance * slot.kernel_exp(first, c);
      factor.topLeftCorner(first, first).triangularView<Eigen::Lower>().solveInPlace(row);
      factor.row(first).head(first) = row.transpose();
      FormKernel(n, 0.0, first, slot);
      factorised = CholeskyInPlace(factor, first);
    } else {
      factorised = true;  // K unchanged
    }
  }
  if (!factorised) {
    FormKernel(n, 0.0, 0, slot);
    factorised = CholeskyInPlace(factor);
  }
  if (!factorised) {
    // trace(K) / n of the un-jittered kernel sets the jitter scale.
    const double signal_variance = theta.signal_std * theta.signal_std;
    const double scale = -0.5 / (theta.length_scale * theta.length_scale);
    const double mean_diagonal = signal_variance * (squared_distances.diagonal().array() * scale).exp().mean() +
                                 theta.noise_std * theta.noise_std;
    jitter = kInitialRelativeJitter * mean_diagonal;
    for (int attempt = 0; attempt < kJitterAttempts; ++attempt) {
      FormKernel(n, jitter, 0, slot);
      factorised = CholeskyInPlace(factor);
      if (factorised) break;
      jitter *= kJitterGrowth;
    }
    if (!factorised) return false;
    ++jitter_recoveries_;
  }

  auto alpha = slot.alpha.head(n);
  alpha = targets;
  const auto lower = factor.triangularView<Eigen::Lower>();
  lower.solveInPlace(alpha);
  lower.transpose().solveInPlace(alpha);
  const double data_fit = targets.dot(alpha);
  const double log_determinant_half = factor.diagonal().array().log().sum();
  const double log_likelihood = -0.5 * data_fit - log_determinant_half - 0.5 * static_cast<double>(n) * kLogTwoPi;
  if (!std::isfinite(log_likelihood)) return false;

  slot.jitter = jitter;
  slot.data_fit = data_fit;
  slot.log_marginal_likelihood = log_likelihood;
  slot.size = static_cast<int>(n);
  return true;
}

Eigen::Vector3d SquaredExponentialGp::LogLikelihoodGradient() {
  const FitSlot& slot = Current();
  const Eigen::Index n = slot.size;
  if (n == 0) throw std::logic_error("SquaredExponentialGp::LogLikelihoodGradient: no successful fit");
  const auto factor = slot.factor.topLeftCorner(n, n);
  const auto derivative = slot.length_scale_derivative.topLeftCorner(n, n);
  const auto alpha = slot.alpha.head(n);
  auto inverse = inverse_factor_.topLeftCorner(n, n);

  // U = L^-T in the upper triangle: column i of U is row i of L^-1, by forward substitution
  // u_i = (e_i - sum_{k<i} L(i, k) u_k) / L(i, i) (contiguous column heads only).
  for (Eigen::Index i = 0; i < n; ++i) {
    auto column = inverse.col(i);
    column.head(i).setZero();
    for (Eigen::Index k = 0; k < i; ++k) column.head(k + 1) -= factor(i, k) * inverse.col(k).head(k + 1);
    column(i) = 1.0;
    column.head(i + 1) *= 1.0 / factor(i, i);
  }

  // K^-1 = U U^T, so tr(K^-1) = |U|_F^2 and tr(K^-1 M) = sum_k u_k^T M u_k for M = dK/dlog(lambda)
  // (symmetric, lower triangle stored); also alpha^T M alpha.
  double trace_inverse = 0.0;
  double trace_length = 0.0;
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto u = inverse.col(k).head(k + 1);
    trace_inverse += u.squaredNorm();
    double quadratic = 0.0;
    for (Eigen::Index j = 0; j <= k; ++j) {
      const Eigen::Index below = k - j;
      quadratic +=
          u(j) * (derivative(j, j) * u(j) + 2.0 * derivative.col(j).segment(j + 1, below).dot(u.segment(j + 1, below)));
    }
    trace_length += quadratic;
  }
  double quadratic_length = 0.0;
  for (Eigen::Index j = 0; j < n; ++j) {
    const Eigen::Index below = n - j - 1;
    quadratic_length +=
        alpha(j) * (derivative(j, j) * alpha(j) + 2.0 * derivative.col(j).tail(below).dot(alpha.tail(below)));
  }

  // dK/dlog sigma_y = 2 sigma_y^2 I; dK/dlog sigma_f = 2 K_f = 2 (K - s I), s = sigma_y^2 + jitter.
  const double noise_variance = slot.theta.noise_std * slot.theta.noise_std;
  const double diagonal = noise_variance + slot.jitter;
  const double alpha_squared = alpha.squaredNorm();
  Eigen::Vector3d gradient;
  gradient(0) = noise_variance * (alpha_squared - trace_inverse);
  gradient(1) = (slot.data_fit - diagonal * alpha_squared) - (static_cast<double>(n) - diagonal * trace_inverse);
  gradient(2) = 0.5 * (quadratic_length - trace_length);
  return gradient;
}

double SquaredExponentialGp::Predict(const Eigen::Ref<const Eigen::VectorXd>& squared_distances_to_query) const {
  const FitSlot& slot = Current();
  const Eigen::Index n = slot.size;
  if (n == 0) return 0.0;
  if (squared_distances_to_query.size() != n) {
    throw std::invalid_argument("SquaredExponentialGp::Predict: expected " + std::to_string(n) +
                                " squared distances, got " + std::to_string(squared_distances_to_query.size()));
  }
  return PredictMean(squared_distances_to_query, slot.alpha.head(n), slot.theta);
}

double SquaredExponentialGp::PredictMean(const Eigen::Ref<const Eigen::VectorXd>& squared_distances_to_query,
                                         const Eigen::Ref<const Eigen::VectorXd>& alpha,
                                         const GpHyperparameters& theta) {
  const double signal_variance = theta.signal_std * theta.signal_std;
  const double scale = -0.5 / (theta.length_scale * theta.length_scale);
  double sum = 0.0;
  for (Eigen::Index i = 0; i < alpha.size(); ++i) sum += KernelExp(scale * squared_distances_to_query(i)) * alpha(i);
  return signal_variance * sum;
}

double SquaredExponentialGp::PredictiveVariance(const Eigen::Ref<const Eigen::VectorXd>& squared_distances_to_query) {
  const FitSlot& slot = Current();
  const Eigen::Index n = slot.size;
  const double signal_variance = slot.theta.signal_std * slot.theta.signal_std;
  if (n == 0) return signal_variance;
  if (squared_distances_to_query.size() != n) {
    throw std::invalid_argument("SquaredExponentialGp::PredictiveVariance: expected " + std::to_string(n) +
                                " squared distances, got " + std::to_string(squared_distances_to_query.size()));
  }
  const double scale = -0.5 / (slot.theta.length_scale * slot.theta.length_scale);
  auto v = scratch_.head(n);
  for (Eigen::Index i = 0; i < n; ++i) v(i) = signal_variance * std::exp(scale * squared_distances_to_query(i));
  slot.factor.topLeftCorner(n, n).triangularView<Eigen::Lower>().solveInPlace(v);
  const double variance = signal_variance - v.squaredNorm();
  return variance > 0.0 ? variance : 0.0;
}

void SquaredExponentialGp::SaveCheckpoint() { checkpoint_ = current_; }

void SquaredExponentialGp::RestoreCheckpoint() {
  if (checkpoint_ < 0) throw std::logic_error("SquaredExponentialGp::RestoreCheckpoint: no checkpoint saved");
  current_ = checkpoint_;
}

void SquaredExponentialGp::DiscardCheckpoint() { checkpoint_ = -1; }

}  // namespace idlearn
