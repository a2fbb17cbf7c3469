#include "solvers/squared_exponential_gp.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "solvers/factor_update_kernels.h"
#include "solvers/kernel_exp.h"

namespace idlearn {
namespace {

constexpr double kLogTwoPi = 1.8378770664093454835606594728112;  // log(2 pi)
constexpr double kInitialRelativeJitter = 1e-10;                 // times trace(K) / n
constexpr double kJitterGrowth = 10.0;
constexpr int kJitterAttempts = 7;  // 1e-10 ... 1e-4 times trace(K) / n
/// Smallest accepted min_i L_ii / max_i L_ii of a factor, sqrt(1e-11): its square is the smallest accepted
/// pivot ratio, 1e-11. The pivots L_ii^2 lie in [lambda_min(K), lambda_max(K)], so a factor below it has
/// cond_2(K) > 1e11. The first jitter, 1e-10 trace(K) / n, lifts the ratio of a constant-diagonal K to at
/// least 1e-10, ten times the bound.
constexpr double kMinFactorDiagonalRatio = 3.1622776601683795e-06;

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
    if (below > 1 && j > 0) {  // a.col(j).tail(below) -= a.block(j, 0, below, j) * a.row(j).head(j)^T
      SubtractProduct(a.data() + j, a.outerStride(), below, j, a.data() + j, a.outerStride(), a.col(j).data() + j);
    } else if (j > 0) {  // Eigen computes a one-row product as a dot product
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

/// The singularity test of a factorised K (O(n), the diagonal of L only): false if
/// (min_i L_ii / max_i L_ii)^2 < 1e-11, i.e. K is numerically singular although it factorised (its
/// smallest pivots are at the level of rounding, e.g. duplicate inputs at tiny noise or a huge length scale).
bool FactorIsWellConditioned(const Eigen::Ref<const Eigen::MatrixXd>& factor) {
  double smallest = factor(0, 0);
  double largest = factor(0, 0);
  for (Eigen::Index j = 1; j < factor.rows(); ++j) {
    smallest = std::min(smallest, factor(j, j));
    largest = std::max(largest, factor(j, j));
  }
  return smallest >= kMinFactorDiagonalRatio * largest;
}

/// log p(y | X, theta) = -y^T alpha / 2 - sum_i log L_ii - n log(2 pi) / 2 from y^T alpha and the factor L.
double LogLikelihoodFromFactor(double data_fit, const Eigen::Ref<const Eigen::MatrixXd>& factor) {
  return -0.5 * data_fit - factor.diagonal().array().log().sum() - 0.5 * static_cast<double>(factor.rows()) * kLogTwoPi;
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
    slot.kernel_exp = Eigen::MatrixXd::Zero(capacity, capacity);
    slot.distances = Eigen::MatrixXd::Zero(capacity, capacity);
    slot.exp_scale = std::numeric_limits<double>::quiet_NaN();
    slot.alpha = Eigen::VectorXd::Zero(capacity);
    slot.forward = Eigen::VectorXd::Zero(capacity);
    slot.targets = Eigen::VectorXd::Zero(capacity);
    slot.stale_rows = Eigen::VectorXi::Zero(capacity);
    slot.row_is_stale = Eigen::VectorXi::Zero(capacity);
    slot.column_stamps = Eigen::Matrix<std::int64_t, Eigen::Dynamic, 1>::Zero(capacity);
  }
  inverse_ = Eigen::MatrixXd::Zero(capacity, capacity);
  scratch_ = Eigen::VectorXd::Zero(capacity);
  old_column_ = Eigen::VectorXd::Zero(capacity);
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
  SyncStaleRows(slot);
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

void SquaredExponentialGp::FormKernel(Eigen::Index n, double jitter, Eigen::Index first, const FitSlot& slot,
                                      Eigen::MatrixXd& out) {
  const double signal_variance = slot.theta.signal_std * slot.theta.signal_std;
  const double diagonal = slot.theta.noise_std * slot.theta.noise_std + jitter;
  for (Eigen::Index j = first; j < n; ++j) {
    const double* exps = slot.kernel_exp.col(j).data();
    double* kernel = out.col(j).data();
    for (Eigen::Index i = j; i < n; ++i) kernel[i] = signal_variance * exps[i];
    kernel[j] += diagonal;
  }
}

void SquaredExponentialGp::CheckFitArguments(const Eigen::Ref<const Eigen::MatrixXd>& squared_distances,
                                             const Eigen::Ref<const Eigen::VectorXd>& targets,
                                             const GpHyperparameters& theta) const {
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
}

bool SquaredExponentialGp::Fit(const Eigen::Ref<const Eigen::MatrixXd>& squared_distances,
                               const Eigen::Ref<const Eigen::VectorXd>& targets, const GpHyperparameters& theta) {
  CheckFitArguments(squared_distances, targets, theta);
  const Eigen::Index n = targets.size();

  // Write into the slot that does not hold the checkpoint. Its previous fit (if at the same
  // hyperparameters and without jitter) keeps its Cholesky columns left of the first changed row.
  const int target_slot = (current_ == checkpoint_) ? 1 - current_ : current_;
  current_ = target_slot;
  FitSlot& slot = slots_[target_slot];
  const Eigen::Index reusable_size =
      (slot.size > 0 && slot.jitter == 0.0 && SameHyperparameters(slot.theta, theta)) ? slot.size : 0;
  slot.theta = theta;
  slot.size = 0;
  if (!targets.allFinite()) return false;

  auto factor = slot.factor.topLeftCorner(n, n);
  const Eigen::Index first = RefreshKernelExp(squared_distances, reusable_size, slot);
  double jitter = 0.0;
  bool factorised = false;
  if (first > 0) {
    // Row `first` of L by forward substitution with the unchanged leading factor, then the columns from
    // `first` on (the columns left of it are those of the reused factor).
    if (first < n) {
      FactorRow(first, slot);
      FormKernel(n, 0.0, first, slot, slot.factor);
      factorised = CholeskyInPlace(factor, first) && FactorIsWellConditioned(factor);
    } else {
      factorised = true;  // K unchanged (the reused fit passed the singularity test)
    }
  }
  // Columns kept from the previous factor keep its count of O(n^2) updates; a full factorisation resets it.
  const bool partial = factorised;
  bool ill_conditioned = false;  // factorised, but numerically singular
  if (!factorised) {
    FormKernel(n, 0.0, 0, slot, slot.factor);
    const bool plain = CholeskyInPlace(factor);
    factorised = plain && FactorIsWellConditioned(factor);
    ill_conditioned = plain && !factorised;
  }
  if (!factorised) {
    // trace(K) / n of the un-jittered kernel sets the jitter scale.
    const double signal_variance = theta.signal_std * theta.signal_std;
    const double scale = -0.5 / (theta.length_scale * theta.length_scale);
    const double mean_diagonal = signal_variance * (squared_distances.diagonal().array() * scale).exp().mean() +
                                 theta.noise_std * theta.noise_std;
    jitter = kInitialRelativeJitter * mean_diagonal;
    for (int attempt = 0; attempt < kJitterAttempts; ++attempt) {
      FormKernel(n, jitter, 0, slot, slot.factor);
      factorised = CholeskyInPlace(factor) && FactorIsWellConditioned(factor);
      if (factorised) break;
      jitter *= kJitterGrowth;
    }
    if (!factorised) return false;
    ++jitter_recoveries_;
    if (ill_conditioned) ++ill_conditioned_recoveries_;
  }

  if (!partial) slot.updates_since_factorisation = 0;
  return FinishFit(targets, jitter, slot);
}

void SquaredExponentialGp::SyncStaleRows(FitSlot& slot) {
  for (int k = 0; k < slot.stale_count; ++k) {
    const int p = slot.stale_rows(k);
    const std::int64_t stamp = slot.column_stamps(p);
    for (Eigen::Index c = 0; c < p; ++c) {
      if (slot.column_stamps(c) > stamp) continue;  // column c, written later, holds the pair below its diagonal
      slot.distances(p, c) = slot.distances(c, p);
      slot.kernel_exp(p, c) = slot.kernel_exp(c, p);
    }
    slot.row_is_stale(p) = 0;
  }
  slot.stale_count = 0;
}

double SquaredExponentialGp::FactorRow(Eigen::Index s, FitSlot& slot, bool from_column) {
  const double signal_variance = slot.theta.signal_std * slot.theta.signal_std;
  auto row = scratch_.head(s);
  if (from_column) {
    row = signal_variance * slot.kernel_exp.col(s).head(s);
  } else {
    for (Eigen::Index c = 0; c < s; ++c) row(c) = signal_variance * slot.kernel_exp(s, c);
  }
  SolveLower(slot.factor.data(), slot.factor.outerStride(), s, row.data());  // row = L_AA^-1 k_s
  slot.factor.row(s).head(s) = row.transpose();
  return signal_variance * slot.kernel_exp(s, s) + slot.theta.noise_std * slot.theta.noise_std - row.squaredNorm();
}

bool SquaredExponentialGp::UpdateFactorForChangedPoint(Eigen::Index n, Eigen::Index s, FitSlot& slot,
                                                       const double* targets) {
  // K = [A . .; k_s^T k_ss .; B k_Bs K_BB] in the order (points < s, s, points > s): the factor's rows < s
  // and its columns < s stay. Row s follows by forward substitution; column s below the diagonal is
  // (k_Bs - L_BA l_s) / l_ss; and as K_BB = L_BA L_BA^T + l_Bs l_Bs^T + L_BB L_BB^T holds before and after,
  // the new L_BB is the Cholesky factor of L_BB L_BB^T + w w^T - v v^T (w: old column s, v: new one).
  auto& factor = slot.factor;
  const Eigen::Index below = n - s - 1;
  auto w = old_column_.head(below);
  w = factor.col(s).segment(s + 1, below);
  const double pivot = FactorRow(s, slot, true);
  if (!(pivot > 0.0) || !std::isfinite(pivot)) return false;
  const double diagonal = std::sqrt(pivot);
  factor(s, s) = diagonal;
  if (below == 0) {
    if (targets != nullptr) {
      slot.forward(s) = (targets[s] - scratch_.head(s).dot(slot.forward.head(s))) / diagonal;
    }
    return true;
  }
  const double signal_variance = slot.theta.signal_std * slot.theta.signal_std;
  auto v = factor.col(s).segment(s + 1, below);
  v = signal_variance * slot.kernel_exp.col(s).segment(s + 1, below);
  const auto left = factor.block(s + 1, 0, below, s);  // L_BA, unchanged
  auto forward = slot.forward.head(n);
  if (targets != nullptr) {
    // z_s from the new row s (still in scratch_), then the right-hand side of rows > s less the columns
    // <= s; the sweep below finishes the substitution column by column. v and that right-hand side take
    // their products with L_BA in one pass over it (Eigen's summation order, so the same bits).
    forward(s) = (targets[s] - scratch_.head(s).dot(forward.head(s))) / diagonal;
    auto rest = forward.segment(s + 1, below);
    rest = Eigen::Map<const Eigen::VectorXd>(targets + s + 1, below);
    if (below > 1) {
      SubtractTwoProducts(left.data(), left.outerStride(), below, s, scratch_.data(), forward.data(), v.data(),
                          rest.data());
    } else {  // Eigen computes a one-row product as a dot product
      v.noalias() -= left * scratch_.head(s);
      rest.noalias() -= left * forward.head(s);
    }
    v *= 1.0 / diagonal;
    rest -= forward(s) * v;
  } else {
    v.noalias() -= left * scratch_.head(s);
    v *= 1.0 / diagonal;
  }
  // One sweep over the columns of L_BB: a rank-1 update by w (Givens) then a downdate by v (hyperbolic).
  // v is copied: column s must keep it. Columns go in pairs: a pair's first column steps its first entry alone,
  // which fixes the second column's rotation, and then both columns step the rows below them in one pass.
  auto d = scratch_.head(below);
  d = v;
  const bool with_forward = targets != nullptr;
  // Column c = s + 1 + k's rotation from its diagonal and w_k, d_k (every earlier column applied); sets its
  // diagonal and, with targets, z_c. False if the downdate would not leave the factor positive definite.
  const auto rotation_at = [&](Eigen::Index k, ColumnRotation* rotation) {
    const Eigen::Index c = s + 1 + k;
    const double l = factor(c, c);
    const double updated = std::hypot(l, w(k));
    const double cos_update = updated / l, sin_update = w(k) / l;
    const double downdated_squared = (updated - d(k)) * (updated + d(k));
    if (!(downdated_squared > 0.0) || !std::isfinite(downdated_squared)) return false;
    const double downdated = std::sqrt(downdated_squared);
    const double cos_downdate = downdated / updated, sin_downdate = d(k) / updated;
    factor(c, c) = downdated;
    rotation->update = PlaneRotation{cos_update, sin_update, 1.0 / cos_update};
    rotation->downdate = PlaneRotation{cos_downdate, sin_downdate, 1.0 / cos_downdate};
    rotation->forward_pivot = 0.0;
    if (with_forward) {
      forward(c) /= downdated;
      rotation->forward_pivot = forward(c);
    }
    return true;
  };
  // Entries from row `row` of column c and of w, d and z (z only with targets).
  const auto column_at = [&](Eigen::Index c, Eigen::Index row) { return factor.col(c).data() + row; };
  const auto forward_at = [&](Eigen::Index row) { return with_forward ? forward.data() + row : nullptr; };
  const Eigen::Index base = s + 1;  // w_k, d_k belong to row base + k
  for (Eigen::Index k = 0; k < below;) {
    const Eigen::Index c = base + k;
    ColumnRotation first;
    if (!rotation_at(k, &first)) return false;
    if (k + 1 == below) break;  // the last column: nothing below its diagonal
    RotateBelowDiagonal(column_at(c, c + 1), w.data() + k + 1, d.data() + k + 1, forward_at(c + 1), first.forward_pivot,
                        1, first.update, first.downdate, nullptr);
    ColumnRotation second;
    if (!rotation_at(k + 1, &second)) return false;
    const Eigen::Index rows = below - k - 2;  // rows c + 2 .. n - 1
    if (rows > 0) {
      RotateTwoColumnsBelowDiagonal(
          column_at(c, c + 2), column_at(c + 1, c + 2), w.data() + k + 2, d.data() + k + 2, forward_at(c + 2), rows,
          first, second, c + 2 < n ? column_at(c + 2, c + 3) : nullptr, c + 3 < n ? column_at(c + 3, c + 4) : nullptr);
    }
    k += 2;
  }
  return true;
}

bool SquaredExponentialGp::FitChangedPoint(const Eigen::Ref<const Eigen::MatrixXd>& squared_distances,
                                           const Eigen::Ref<const Eigen::VectorXd>& targets,
                                           const GpHyperparameters& theta, Eigen::Index changed_point) {
  CheckFitArguments(squared_distances, targets, theta);
  const Eigen::Index n = targets.size();
  FitSlot& slot = slots_[current_];
  const Eigen::Index previous = slot.size;
  const bool updatable = checkpoint_ < 0 && previous > 0 && slot.jitter == 0.0 &&
                         SameHyperparameters(slot.theta, theta) && slot.exp_size == previous &&
                         (n == previous || (n == previous + 1 && changed_point == previous)) && changed_point >= 0 &&
                         changed_point < n && targets.allFinite();
  if (!updatable || slot.updates_since_factorisation >= capacity_) {
    // After capacity() updates the fit is factorised afresh (Fit would otherwise keep its leading columns).
    if (updatable) slot.size = 0;
    return Fit(squared_distances, targets, theta);
  }

  // Row and column `changed_point` of D and of the kernel's exponentials.
  const Eigen::Index s = changed_point;
  const double scale = slot.exp_scale;
  // Row s left of the diagonal goes into column s above it (the same pairs, one contiguous column instead of
  // a cache line per entry); the row itself is marked stale and copied over before the lower triangles are
  // next read (a full fit, the gradient, the likelihood at another jitter).
  double* exps = slot.kernel_exp.col(s).data();
  double* distance_column = slot.distances.col(s).data();
  for (Eigen::Index c = 0; c < s; ++c) {
    distance_column[c] = squared_distances(s, c);
    exps[c] = scale * distance_column[c];
  }
  KernelExp(exps, exps, static_cast<int>(s));
  slot.column_stamps(s) = ++slot.last_stamp;
  if (s > 0 && slot.row_is_stale(s) == 0) {
    slot.row_is_stale(s) = 1;
    slot.stale_rows(slot.stale_count++) = static_cast<int>(s);
  }
  for (Eigen::Index i = s; i < n; ++i) {
    slot.distances(i, s) = squared_distances(i, s);
    exps[i] = scale * squared_distances(i, s);
  }
  KernelExp(exps + s, exps + s, static_cast<int>(n - s));
  slot.exp_size = static_cast<int>(n);
  slot.size = 0;

  // z = L^-1 y keeps its first s entries if y does (L keeps its first s rows).
  const bool forward_reusable = (targets.head(s).array() == slot.targets.head(s).array()).all();
  if (!UpdateFactorForChangedPoint(n, s, slot, forward_reusable ? targets.data() : nullptr) ||
      !FactorIsWellConditioned(slot.factor.topLeftCorner(n, n))) {
    // A full factorisation (with jitter if needed, by the same rule as a fresh fit); the exponentials are
    // current, so Fit only compares D.
    return Fit(squared_distances, targets, theta);
  }
  ++slot.updates_since_factorisation;
  ++factor_updates_;
  return forward_reusable ? FinishFitFromForward(targets, 0.0, slot) : FinishFit(targets, 0.0, slot);
}

bool SquaredExponentialGp::FinishFit(const Eigen::Ref<const Eigen::VectorXd>& targets, double jitter, FitSlot& slot) {
  const Eigen::Index n = targets.size();
  const auto factor = slot.factor.topLeftCorner(n, n);
  // Column by column (the order the factor update's sweep uses): z_j = b_j / L_jj, b_i -= z_j L_ij below.
  auto forward = slot.forward.head(n);
  forward = targets;
  for (Eigen::Index j = 0; j < n; ++j) {
    forward(j) /= factor(j, j);
    forward.tail(n - j - 1) -= forward(j) * factor.col(j).tail(n - j - 1);
  }
  return FinishFitFromForward(targets, jitter, slot);
}

bool SquaredExponentialGp::FinishFitFromForward(const Eigen::Ref<const Eigen::VectorXd>& targets, double jitter,
                                                FitSlot& slot) {
  const Eigen::Index n = targets.size();
  auto alpha = slot.alpha.head(n);
  alpha = slot.forward.head(n);
  SolveTransposedLower(slot.factor.data(), slot.factor.outerStride(), n, alpha.data());  // alpha = L^-T z
  const double data_fit = targets.dot(alpha);
  // The log likelihood is finite exactly when y^T alpha is: the factor's diagonal is positive and finite.
  if (!std::isfinite(data_fit)) return false;

  slot.targets.head(n) = targets;
  slot.jitter = jitter;
  slot.data_fit = data_fit;
  slot.size = static_cast<int>(n);
  return true;
}

double SquaredExponentialGp::LogLikelihoodWithJitter(FitSlot& slot, const Eigen::Ref<const Eigen::VectorXd>& targets,
                                                     double jitter, const char* caller) {
  const Eigen::Index n = slot.size;
  if (n == 0) throw std::logic_error(std::string("SquaredExponentialGp::") + caller + ": no successful fit");
  if (targets.size() != n) {
    throw std::invalid_argument(std::string("SquaredExponentialGp::") + caller + ": expected " + std::to_string(n) +
                                " targets, got " + std::to_string(targets.size()));
  }
  if (!(jitter >= 0.0) || !std::isfinite(jitter)) {
    throw std::invalid_argument(std::string("SquaredExponentialGp::") + caller +
                                ": jitter must be finite and >= 0, got " + std::to_string(jitter));
  }
  if (jitter == slot.jitter) return LogLikelihoodFromFactor(slot.data_fit, slot.factor.topLeftCorner(n, n));
  // The fit's kernel (its exponentials are current) with the other jitter, factorised in scratch.
  FormKernel(n, jitter, 0, WithCurrentLowerTriangles(slot), inverse_);
  auto factor = inverse_.topLeftCorner(n, n);
  if (!CholeskyInPlace(factor)) return -std::numeric_limits<double>::infinity();
  auto alpha = scratch_.head(n);
  alpha = targets;
  const auto lower = factor.triangularView<Eigen::Lower>();
  lower.solveInPlace(alpha);
  lower.transpose().solveInPlace(alpha);
  const double log_likelihood = LogLikelihoodFromFactor(targets.dot(alpha), factor);
  return std::isfinite(log_likelihood) ? log_likelihood : -std::numeric_limits<double>::infinity();
}

double SquaredExponentialGp::LogMarginalLikelihoodWithJitter(const Eigen::Ref<const Eigen::VectorXd>& targets,
                                                             double jitter) {
  return LogLikelihoodWithJitter(slots_[current_], targets, jitter, "LogMarginalLikelihoodWithJitter");
}

double SquaredExponentialGp::CheckpointLogMarginalLikelihoodWithJitter(const Eigen::Ref<const Eigen::VectorXd>& targets,
                                                                       double jitter) {
  if (checkpoint_ < 0) {
    throw std::logic_error("SquaredExponentialGp::CheckpointLogMarginalLikelihoodWithJitter: no checkpoint saved");
  }
  return LogLikelihoodWithJitter(slots_[checkpoint_], targets, jitter, "CheckpointLogMarginalLikelihoodWithJitter");
}

Eigen::Vector3d SquaredExponentialGp::LogLikelihoodGradient() {
  const FitSlot& slot = WithCurrentLowerTriangles(slots_[current_]);
  const Eigen::Index n = slot.size;
  if (n == 0) throw std::logic_error("SquaredExponentialGp::LogLikelihoodGradient: no successful fit");
  const auto alpha = slot.alpha.head(n);
  auto inverse = inverse_.topLeftCorner(n, n);

  // K^-1 =: Z from the last column to the first. With L = [a 0; l L2] and Z2 = (L2 L2^T)^-1 already known,
  // Z = [(1/a - l^T z) / a, z^T; z, Z2] with z = -Z2 l / a: one symmetric matrix-vector product per
  // column, n^3 / 3 multiply-adds in all. Z is stored in full (both triangles) so that the product is a
  // plain column-major one.
  for (Eigen::Index j = n - 1; j >= 0; --j) {
    const Eigen::Index below = n - j - 1;
    const double inverse_pivot = 1.0 / slot.factor(j, j);
    if (below == 0) {
      inverse(j, j) = inverse_pivot * inverse_pivot;
      continue;
    }
    const auto l = slot.factor.col(j).segment(j + 1, below);
    auto z = inverse.col(j).segment(j + 1, below);
    if (below > 1) {  // z = Z2 l
      AssignProduct(&inverse(j + 1, j + 1), inverse.outerStride(), below, below, l.data(), z.data());
    } else {
      z.noalias() = inverse.block(j + 1, j + 1, below, below) * l;
    }
    z *= -inverse_pivot;
    inverse(j, j) = (inverse_pivot - l.dot(z)) * inverse_pivot;
    inverse.row(j).segment(j + 1, below) = z.transpose();
  }

  // With C = alpha alpha^T - K^-1 (symmetric) and K_f = sigma_f^2 E (E: the kernel's exponentials):
  //   d/dlog sigma_y = sigma_y^2 tr(C),  d/dlog sigma_f = tr(C K_f),  d/dlog lambda = tr(C (K_f .* D)) / (2 lambda^2).
  // Two columns at a time (four independent sums, each in its row order, then added in column order: the
  // bits of one column at a time).
  double trace_inverse = 0.0;
  double signal_sum = 0.0;
  double length_sum = 0.0;
  const double* alphas = alpha.data();
  const auto add_column = [&](Eigen::Index j, double column_signal, double column_length) {
    trace_inverse += inverse(j, j);
    signal_sum += 0.5 * (alphas[j] * alphas[j] - inverse(j, j)) * slot.kernel_exp(j, j);
    signal_sum += column_signal;
    length_sum += column_length;
  };
  Eigen::Index j = 0;
  for (; j + 1 < n; j += 2) {
    const double alpha0 = alphas[j], alpha1 = alphas[j + 1];
    const double *inverse0 = inverse.col(j).data(), *inverse1 = inverse.col(j + 1).data();
    const double *exps0 = slot.kernel_exp.col(j).data(), *exps1 = slot.kernel_exp.col(j + 1).data();
    const double *distances0 = slot.distances.col(j).data(), *distances1 = slot.distances.col(j + 1).data();
    // C = alpha alpha^T - K^-1 below the diagonal times E, summed; row j + 1 is column j's alone.
    const double first = (alphas[j + 1] * alpha0 - inverse0[j + 1]) * exps0[j + 1];
    double signal0 = 0.0, length0 = 0.0, signal1 = 0.0, length1 = 0.0;
    signal0 += first;
    length0 += first * distances0[j + 1];
    for (Eigen::Index i = j + 2; i < n; ++i) {
      const double c0 = (alphas[i] * alpha0 - inverse0[i]) * exps0[i];
      const double c1 = (alphas[i] * alpha1 - inverse1[i]) * exps1[i];
      signal0 += c0;
      length0 += c0 * distances0[i];
      signal1 += c1;
      length1 += c1 * distances1[i];
    }
    add_column(j, signal0, length0);
    add_column(j + 1, signal1, length1);
  }
  if (j < n) add_column(j, 0.0, 0.0);  // the last column has no rows below the diagonal
  // Off-diagonal entries count twice (C and the kernel are symmetric), the diagonal's D is 0.
  const double signal_variance = slot.theta.signal_std * slot.theta.signal_std;
  const double noise_variance = slot.theta.noise_std * slot.theta.noise_std;
  const double length_squared = slot.theta.length_scale * slot.theta.length_scale;
  Eigen::Vector3d gradient;
  gradient(0) = noise_variance * (alpha.squaredNorm() - trace_inverse);
  gradient(1) = 2.0 * signal_variance * signal_sum;
  gradient(2) = signal_variance * length_sum / length_squared;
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
  // The exponentials in chunks on the stack (vectorised, the same bits as one at a time), summed in order.
  constexpr Eigen::Index kChunk = 16;
  double exps[kChunk];
  double sum = 0.0;
  for (Eigen::Index first = 0; first < alpha.size(); first += kChunk) {
    const Eigen::Index count = std::min(kChunk, alpha.size() - first);
    for (Eigen::Index i = 0; i < count; ++i) exps[i] = scale * squared_distances_to_query(first + i);
    KernelExp(exps, exps, static_cast<int>(count));
    for (Eigen::Index i = 0; i < count; ++i) sum += exps[i] * alpha(first + i);
  }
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

double SquaredExponentialGp::log_marginal_likelihood() const {
  const FitSlot& slot = Current();
  if (slot.size == 0) return -std::numeric_limits<double>::infinity();
  return LogLikelihoodFromFactor(slot.data_fit, slot.factor.topLeftCorner(slot.size, slot.size));
}

void SquaredExponentialGp::SaveCheckpoint() { checkpoint_ = current_; }

void SquaredExponentialGp::RestoreCheckpoint() {
  if (checkpoint_ < 0) throw std::logic_error("SquaredExponentialGp::RestoreCheckpoint: no checkpoint saved");
  current_ = checkpoint_;
}

void SquaredExponentialGp::DiscardCheckpoint() { checkpoint_ = -1; }

}  // namespace idlearn
