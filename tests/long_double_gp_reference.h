#pragma once
/// @file
/// A GP fit in long double (64-bit mantissa), the reference that SquaredExponentialGp is checked against where
/// double rounding is the question (tests/squared_exponential_gp_test.cpp, tests/hyperparameter_update_test.cpp):
/// log p(y | X, theta), its gradient and the Cholesky pivots of K, with an optional diagonal jitter.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "solvers/gp_hyperparameters.h"

namespace idlearn::testing {

/// The reference's results for K = sigma_f^2 exp(-D / (2 lambda^2)) + (sigma_y^2 + jitter) I.
struct LongDoubleGpFit {
  /// d log p(y | X, theta) / d(log sigma_y, log sigma_f, log lambda), the jitter held fixed.
  Eigen::Vector3d gradient;
  double log_likelihood = 0.0;  ///< log p(y | X, theta) (nats)
  /// min_i / max_i of the pivots L_ii^2 of the unpivoted Cholesky factorisation of K, in the points' order
  /// (0 if a pivot is not positive).
  double pivot_ratio = 0.0;
};

/// Computes the fit from the raw inputs (dimension x n), independently of SquaredExponentialGp: distances and
/// kernel in long double, K^-1 and log|K| by Gauss-Jordan elimination with partial pivoting, the traces of
/// 1/2 tr((alpha alpha^T - K^-1) dK/dphi) summed entry by entry, the pivots by a separate Cholesky
/// factorisation.
inline LongDoubleGpFit LongDoubleGpReference(const Eigen::MatrixXd& inputs, const Eigen::VectorXd& y,
                                             const GpHyperparameters& theta, double jitter = 0.0) {
  using Real = long double;
  const int n = static_cast<int>(y.size());
  const Real sy2 = static_cast<Real>(theta.noise_std) * theta.noise_std;
  const Real sf2 = static_cast<Real>(theta.signal_std) * theta.signal_std;
  const Real l2 = static_cast<Real>(theta.length_scale) * theta.length_scale;
  std::vector<Real> e(n * n), dist(n * n), a(n * n), inv(n * n, 0.0L);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      Real sum = 0.0L;
      for (int k = 0; k < inputs.rows(); ++k) {
        const Real diff = static_cast<Real>(inputs(k, i)) - inputs(k, j);
        sum += diff * diff;
      }
      dist[i * n + j] = sum;
      e[i * n + j] = std::exp(-sum / (2.0L * l2));
      a[i * n + j] = sf2 * e[i * n + j] + (i == j ? sy2 + static_cast<Real>(jitter) : 0.0L);
    }
    inv[i * n + i] = 1.0L;
  }
  LongDoubleGpFit fit;
  // Cholesky pivots of K (unpivoted, as the code under test factorises it).
  {
    std::vector<Real> l = a;
    Real smallest = 0.0L, largest = 0.0L;
    bool positive = true;
    for (int j = 0; j < n && positive; ++j) {
      for (int k = 0; k < j; ++k) l[j * n + j] -= l[j * n + k] * l[j * n + k];
      const Real pivot = l[j * n + j];
      if (!(pivot > 0.0L)) {
        positive = false;
        break;
      }
      smallest = j == 0 ? pivot : std::min(smallest, pivot);
      largest = std::max(largest, pivot);
      const Real diagonal = std::sqrt(pivot);
      l[j * n + j] = diagonal;
      for (int i = j + 1; i < n; ++i) {
        for (int k = 0; k < j; ++k) l[i * n + j] -= l[i * n + k] * l[j * n + k];
        l[i * n + j] /= diagonal;
      }
    }
    fit.pivot_ratio = positive ? static_cast<double>(smallest / largest) : 0.0;
  }
  // K^-1 and log|K| by Gauss-Jordan elimination.
  Real log_determinant = 0.0L;
  for (int c = 0; c < n; ++c) {
    int pivot = c;
    for (int r = c + 1; r < n; ++r)
      if (std::fabs(a[r * n + c]) > std::fabs(a[pivot * n + c])) pivot = r;
    for (int k = 0; k < n; ++k) {
      std::swap(a[c * n + k], a[pivot * n + k]);
      std::swap(inv[c * n + k], inv[pivot * n + k]);
    }
    log_determinant += std::log(std::fabs(a[c * n + c]));
    const Real scale = 1.0L / a[c * n + c];
    for (int k = 0; k < n; ++k) {
      a[c * n + k] *= scale;
      inv[c * n + k] *= scale;
    }
    for (int r = 0; r < n; ++r) {
      if (r == c) continue;
      const Real f = a[r * n + c];
      for (int k = 0; k < n; ++k) {
        a[r * n + k] -= f * a[c * n + k];
        inv[r * n + k] -= f * inv[c * n + k];
      }
    }
  }
  std::vector<Real> alpha(n, 0.0L);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) alpha[i] += inv[i * n + j] * y(j);
  Real data_fit = 0.0L;
  for (int i = 0; i < n; ++i) data_fit += alpha[i] * y(i);
  const Real log_two_pi = 1.8378770664093454835606594728112353L;
  fit.log_likelihood = static_cast<double>(-0.5L * data_fit - 0.5L * log_determinant - 0.5L * n * log_two_pi);
  Real g0 = 0.0L, g1 = 0.0L, g2 = 0.0L;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const Real c = alpha[i] * alpha[j] - inv[i * n + j];
      if (i == j) g0 += c * sy2;
      g1 += c * sf2 * e[i * n + j];
      g2 += 0.5L * c * sf2 * e[i * n + j] * dist[i * n + j] / l2;
    }
  }
  fit.gradient = Eigen::Vector3d(static_cast<double>(g0), static_cast<double>(g1), static_cast<double>(g2));
  return fit;
}

}  // namespace idlearn::testing
