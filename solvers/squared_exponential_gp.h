#pragma once
/// @file
/// Zero-mean Gaussian process regression of one scalar output with an isotropic squared-exponential
/// kernel, sized once for a data window of at most `capacity` points and allocation-free afterwards.

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "solvers/gp_hyperparameters.h"

namespace idlearn {

/// GP regression y = f(x) + noise, f ~ GP(0, k), k(x, x') = sigma_f^2 exp(-|x - x'|^2 / (2 lambda^2)),
/// noise ~ N(0, sigma_y^2). The kernel is evaluated from precomputed squared distances so that one
/// distance matrix can be shared by the GPs of all joints (same inputs, different targets).
///
/// All storage is allocated by the constructor; no other method allocates on the heap (error paths
/// that throw excepted). Eigen::Ref arguments must be column-major with unit inner stride (a matrix,
/// vector, or a block/segment of one); other expressions would be copied into a heap temporary.
///
/// The object holds two fit slots, so that one fit can be kept as a checkpoint while other
/// hyperparameters are tried (SaveCheckpoint / RestoreCheckpoint) without refitting.
/// Not thread-safe: use one object per thread.
class SquaredExponentialGp {
 public:
  /// Preallocates storage for up to `capacity` (>= 1) training points.
  /// Throws std::invalid_argument for capacity < 1.
  explicit SquaredExponentialGp(int capacity);

  /// Writes out(i, j) = |x_i - x_j|^2 for the columns x_i of `inputs` (dimension x n). `out` must be
  /// n x n; it is filled completely (symmetric, zero diagonal). Throws std::invalid_argument on a size
  /// mismatch.
  static void ComputeSquaredDistances(const Eigen::Ref<const Eigen::MatrixXd>& inputs, Eigen::Ref<Eigen::MatrixXd> out);
  /// Writes out(i) = |x_i - query|^2 for the columns x_i of `inputs` (dimension x n); `query` has the
  /// inputs' dimension and `out` has size n. Also updates one row/column of a distance matrix when the
  /// data window slides. Throws std::invalid_argument on a size mismatch.
  static void ComputeSquaredDistancesToPoint(const Eigen::Ref<const Eigen::MatrixXd>& inputs,
                                             const Eigen::Ref<const Eigen::VectorXd>& query,
                                             Eigen::Ref<Eigen::VectorXd> out);

  /// Fits the GP to n = targets.size() points: forms K = sigma_f^2 exp(-D / (2 lambda^2)) + sigma_y^2 I
  /// from the n x n squared distances D (only the lower triangle, diagonal included, is read),
  /// Cholesky-factorises it, and computes alpha = K^-1 y and log p(y | X, theta).
  /// Incremental where the data allow, with the same result up to rounding: the fit overwrites one slot
  /// (the current fit, or the other one while a checkpoint is saved), whose exponentials are reused for
  /// the entries of D that are bitwise unchanged at the same lambda; if that slot held a fit at the same
  /// theta (without jitter) and K changed only in one row/column s and below it (a sliding data window
  /// replacing point s, or a point appended), the factor's columns left of s are kept and only row s and
  /// the columns from s on are factorised (on average half the work; none if D is unchanged).
  /// If the factorisation fails, or succeeds with a factor that shows K to be numerically singular
  /// ((min_i L_ii / max_i L_ii)^2, the pivot ratio, below 1e-11, which implies cond_2(K) > 1e11: e.g.
  /// duplicate or nearly duplicate inputs with tiny noise, or a huge length scale; an O(n) test of the
  /// diagonal of L, see docs/performance.md), it is retried with diagonal jitter 1e-10 * trace(K) / n, growing x10 per
  /// attempt up to 1e-4 * trace(K) / n until a factor passes the same test; each fit that succeeds only thanks to
  /// jitter increments jitter_recoveries() (and ill_conditioned_recoveries() if the plain factorisation had succeeded).
  /// Returns false (and leaves size() == 0, i.e. the prior) if every attempt fails or the inputs are not
  /// finite. Throws std::invalid_argument if n < 1, n > capacity(), D is not n x n, or a hyperparameter
  /// is not finite and > 0.
  bool Fit(const Eigen::Ref<const Eigen::MatrixXd>& squared_distances, const Eigen::Ref<const Eigen::VectorXd>& targets,
           const GpHyperparameters& theta);

  /// The same fit as Fit, in O(n^2), for a data window that differs from the current fit's in one point:
  /// `changed_point` < size() was replaced (a sliding window), or `changed_point` == size() was appended.
  /// The caller guarantees that `squared_distances` equals the current fit's distances outside row and
  /// column `changed_point` (only that row and column are read). The Cholesky factor is updated in place:
  /// row `changed_point` by forward substitution, the block below it by one rank-1 update and one rank-1
  /// downdate. Falls back to Fit (same result up to rounding) when the update does not apply: no current
  /// fit, a checkpoint saved, other hyperparameters, a jittered fit, a downdate that loses positive
  /// definiteness, an updated factor that fails Fit's singularity test (so that Fit adds the jitter a fresh
  /// fit would), or after `capacity()` consecutive updates (a fresh factorisation bounds the rounding that
  /// updates accumulate). Returns and throws as Fit.
  bool FitChangedPoint(const Eigen::Ref<const Eigen::MatrixXd>& squared_distances,
                       const Eigen::Ref<const Eigen::VectorXd>& targets, const GpHyperparameters& theta,
                       Eigen::Index changed_point);

  /// log p(y | X, theta) of the current fit's points and hyperparameters with diagonal jitter `jitter`
  /// (>= 0) in place of jitter(), so that two fits can be compared at the same jitter: the fit's kernel
  /// (no exponentials) plus jitter, factorised in scratch (n^3 / 6) and solved; the fit is unchanged.
  /// `targets` must be the fit's targets. Returns log_marginal_likelihood() if jitter == jitter(),
  /// -infinity if K + jitter I does not factorise. Throws std::logic_error if size() == 0 and
  /// std::invalid_argument if targets.size() != size() or jitter is negative or not finite.
  double LogMarginalLikelihoodWithJitter(const Eigen::Ref<const Eigen::VectorXd>& targets, double jitter);
  /// LogMarginalLikelihoodWithJitter of the checkpointed fit (throws std::logic_error without a checkpoint).
  double CheckpointLogMarginalLikelihoodWithJitter(const Eigen::Ref<const Eigen::VectorXd>& targets, double jitter);

  /// Gradient of log p(y | X, theta) of the current fit with respect to
  /// (log sigma_y, log sigma_f, log lambda): 1/2 tr((alpha alpha^T - K^-1) dK/dphi) with
  /// dK/dlog sigma_y = 2 sigma_y^2 I, dK/dlog sigma_f = 2 K_f and dK/dlog lambda = K_f .* D / lambda^2
  /// (K_f = K - (sigma_y^2 + jitter) I), each trace summed directly over the entries of K^-1 (no
  /// difference of nearly equal totals). K^-1 = L^-T L^-1 costs n^3 / 3 multiply-adds.
  /// Throws std::logic_error if there is no successful fit (size() == 0).
  Eigen::Vector3d LogLikelihoodGradient();

  /// Posterior mean k_*^T alpha at a query point given its squared distances (size()) to the training
  /// inputs, in the same order as in Fit. Returns the prior mean 0 if size() == 0 (any argument size).
  /// Throws std::invalid_argument on a size mismatch otherwise.
  double Predict(const Eigen::Ref<const Eigen::VectorXd>& squared_distances_to_query) const;
  /// Posterior mean sigma_f^2 sum_i exp(-d_i / (2 lambda^2)) alpha_i from a stored alpha = K^-1 y (of the
  /// same n points and hyperparameters `theta`), for callers that keep alpha elsewhere (e.g. in a
  /// Context's state). `squared_distances_to_query` must have at least alpha.size() entries.
  static double PredictMean(const Eigen::Ref<const Eigen::VectorXd>& squared_distances_to_query,
                            const Eigen::Ref<const Eigen::VectorXd>& alpha, const GpHyperparameters& theta);
  /// Posterior variance of the latent f at the query point, sigma_f^2 - k_*^T K^-1 k_*, clamped at 0;
  /// add noise_std^2 for the variance of a new observation. Returns sigma_f^2 if size() == 0.
  /// Uses internal scratch (hence non-const). Throws std::invalid_argument on a size mismatch.
  double PredictiveVariance(const Eigen::Ref<const Eigen::VectorXd>& squared_distances_to_query);

  /// Marks the current fit as a checkpoint: subsequent fits use the other slot and leave it intact.
  void SaveCheckpoint();
  /// Makes the checkpointed fit current again (the checkpoint stays saved).
  /// Throws std::logic_error if no checkpoint is saved.
  void RestoreCheckpoint();
  /// Forgets the checkpoint; the current fit is unchanged.
  void DiscardCheckpoint();
  /// True if a checkpoint is saved.
  bool has_checkpoint() const { return checkpoint_ >= 0; }

  /// log p(y | X, theta) of the current fit (nats); -infinity if size() == 0. Evaluated from the factor on
  /// each call (size() logarithms), so that fits whose likelihood nobody reads (the amortised mode's
  /// updates between hyperparameter steps) do not pay for it.
  double log_marginal_likelihood() const;
  /// alpha = K^-1 y of the current fit (size()).
  Eigen::Ref<const Eigen::VectorXd> alpha() const { return Current().alpha.head(Current().size); }
  /// Lower Cholesky factor L of K (+ jitter) of the current fit, size() x size() (upper part unspecified).
  Eigen::Ref<const Eigen::MatrixXd> cholesky_factor() const {
    return Current().factor.topLeftCorner(Current().size, Current().size);
  }
  /// Hyperparameters of the current fit (or of the last attempted fit if it failed).
  const GpHyperparameters& hyperparameters() const { return Current().theta; }
  /// Diagonal jitter added to K in the current fit (0 unless the plain factorisation failed or was
  /// numerically singular).
  double jitter() const { return Current().jitter; }
  /// Number of training points of the current fit; 0 before the first fit and after a failed one.
  int size() const { return Current().size; }
  /// Maximum number of training points.
  int capacity() const { return capacity_; }
  /// Number of fits since construction that needed diagonal jitter to succeed.
  std::int64_t jitter_recoveries() const { return jitter_recoveries_; }
  /// Number of those fits whose plain factorisation succeeded but failed the singularity test.
  std::int64_t ill_conditioned_recoveries() const { return ill_conditioned_recoveries_; }
  /// Number of FitChangedPoint calls since construction that updated the factor in O(n^2).
  std::int64_t factor_updates() const { return factor_updates_; }

 private:
  /// Everything a fit produces; two of them allow checkpointing without copies.
  struct FitSlot {
    Eigen::MatrixXd factor;      ///< Lower triangle: Cholesky factor L of K.
    Eigen::MatrixXd kernel_exp;  ///< Lower triangle: exp(exp_scale * distances).
    Eigen::MatrixXd distances;   ///< Lower triangle: the D that kernel_exp was computed from.
    int exp_size = 0;            ///< kernel_exp and distances hold exp_size points.
    double exp_scale = 0.0;      ///< -1 / (2 lambda^2) of kernel_exp (NaN: none yet).
    Eigen::VectorXd alpha;       ///< K^-1 y.
    Eigen::VectorXd forward;     ///< z = L^-1 y, so that alpha = L^-T z.
    Eigen::VectorXd targets;     ///< y of the fit (z's first entries stay valid while y's do).
    GpHyperparameters theta{1.0, 1.0, 1.0};
    int size = 0;
    double data_fit = 0.0;                ///< y^T alpha.
    double jitter = 0.0;                  ///< Jitter added to the diagonal.
    int updates_since_factorisation = 0;  ///< O(n^2) factor updates since the last full factorisation.
    /// FitChangedPoint writes a point's whole column of kernel_exp and distances (contiguous; the part above
    /// the diagonal holds the pairs of the point's row by symmetry) and leaves the row left of the diagonal
    /// stale: these points, copied over by SyncStaleRows before the lower triangles are next read (by a full
    /// fit's RefreshKernelExp, or through WithCurrentLowerTriangles by the gradient and by the likelihood at
    /// another jitter).
    Eigen::VectorXi stale_rows;
    int stale_count = 0;
    Eigen::VectorXi row_is_stale;  ///< 1 for the points in stale_rows.
    /// When FitChangedPoint last wrote each point's column (0: not since construction); the pair (i, j) is
    /// current in the column of the later one.
    Eigen::Matrix<std::int64_t, Eigen::Dynamic, 1> column_stamps;
    std::int64_t last_stamp = 0;
  };

  const FitSlot& Current() const { return slots_[current_]; }
  /// Brings slot.kernel_exp up to date with `squared_distances` at slot.theta (exponentials only where D
  /// changed or lambda did). Returns the first column s of a factorisation that can keep the columns < s
  /// of the slot's factor for its first `reusable_size` points: n if K is unchanged, 0 for a full one.
  Eigen::Index RefreshKernelExp(const Eigen::Ref<const Eigen::MatrixXd>& squared_distances, Eigen::Index reusable_size,
                                FitSlot& slot);
  /// Writes K + jitter I (lower triangle, columns >= first) of the slot's first n points into `out`.
  static void FormKernel(Eigen::Index n, double jitter, Eigen::Index first, const FitSlot& slot, Eigen::MatrixXd& out);
  /// Checks Fit's arguments (throws std::invalid_argument).
  void CheckFitArguments(const Eigen::Ref<const Eigen::MatrixXd>& squared_distances,
                         const Eigen::Ref<const Eigen::VectorXd>& targets, const GpHyperparameters& theta) const;
  /// Row `s` of L from row `s` of K (forward substitution with the leading s x s factor); returns the
  /// remaining pivot K(s, s) - |L(s, 0:s)|^2 (not yet square-rooted). The row's exponentials are read from
  /// row s left of the diagonal, or with `from_column` from column s above it (FitChangedPoint's copy).
  double FactorRow(Eigen::Index s, FitSlot& slot, bool from_column = false);
  /// Copies the stale rows of slot.kernel_exp and slot.distances over from the columns that hold them.
  static void SyncStaleRows(FitSlot& slot);
  /// `slot` with current lower triangles of kernel_exp and distances (SyncStaleRows first): how the readers
  /// of those triangles (the gradient, the likelihood at another jitter) reach a slot.
  static const FitSlot& WithCurrentLowerTriangles(FitSlot& slot) {
    SyncStaleRows(slot);
    return slot;
  }
  /// Replaces point s of the slot's factor of n points (see FitChangedPoint). With `targets` (not null;
  /// their first s entries those of the slot's previous fit), also completes slot.forward = L^-1 y from its
  /// unchanged first s entries, each column's step as soon as the sweep has finished that column. Returns
  /// false if the update loses positive definiteness (the factor and slot.forward are then unspecified).
  bool UpdateFactorForChangedPoint(Eigen::Index n, Eigen::Index s, FitSlot& slot, const double* targets);
  /// LogMarginalLikelihoodWithJitter of `slot` (`caller` names the public method in errors).
  double LogLikelihoodWithJitter(FitSlot& slot, const Eigen::Ref<const Eigen::VectorXd>& targets, double jitter,
                                 const char* caller);
  /// z = L^-1 y by forward substitution, then FinishFitFromForward.
  bool FinishFit(const Eigen::Ref<const Eigen::VectorXd>& targets, double jitter, FitSlot& slot);
  /// alpha = L^-T z from the slot's forward z and y^T alpha; keeps y; sets size on success.
  bool FinishFitFromForward(const Eigen::Ref<const Eigen::VectorXd>& targets, double jitter, FitSlot& slot);

  int capacity_;
  std::array<FitSlot, 2> slots_;
  int current_ = 0;
  int checkpoint_ = -1;
  Eigen::MatrixXd inverse_;           ///< Scratch: K^-1; a factor at another jitter.
  Eigen::VectorXd scratch_;           ///< Scratch: L^-1 k_*, a row of L, alpha at another jitter.
  Eigen::VectorXd old_column_;        ///< Scratch of a factor update: the replaced column below the point.
  Eigen::VectorXi last_changed_row_;  ///< Scratch of RefreshKernelExp: per column, last row of K that changed.
  std::int64_t jitter_recoveries_ = 0;
  std::int64_t ill_conditioned_recoveries_ = 0;
  std::int64_t factor_updates_ = 0;
};

}  // namespace idlearn
