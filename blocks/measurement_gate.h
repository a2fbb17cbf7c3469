#pragma once
/// @file
/// A gate in front of everything that reads measured positions: non-finite samples and samples whose
/// jump the acceleration limits make impossible are replaced by the prediction from the last good ones.

#include <Eigen/Core>
#include <cstdint>

#include "blocks/framework/block.h"

namespace idlearn {

/// Passes measured positions (input "q", n joints, every `period_sec` = dt) to output "q" unchanged when
/// they are plausible, and otherwise replaces the whole sample by a prediction; output "fault" is 1 on a
/// tick whose sample was replaced, else 0; output "sample_trusted" is 1 when the acceleration a
/// finite-difference estimator computes from the output this tick is a measurement (see below), else 0.
/// All three outputs feed through from "q".
///
/// The rule at tick k. The gate keeps its last two accepted samples, A (accepted j ticks ago) and B
/// (accepted d ticks before A). The prediction is the line through them (constant velocity):
///   p = A + (j / d) (A - B)
/// and the sample u = q[k] is bad if any entry is non-finite, or, for any joint i,
///   |u_i - p_i| > 0.5 a_max dt^2 j (j + d) + 2 (1 + j / d) delta
/// with a_max = max_acceleration [units/s^2] and delta = noise_allowance [units]. The bound is exact: a
/// motion whose acceleration never exceeds a_max in magnitude, measured with noise never exceeding delta,
/// is never rejected (Taylor's theorem bounds its deviation from the line by 0.5 a_max dt^2 j (j + d),
/// and the noise of u, A and B adds at most (1 + (1 + j/d) + j/d) delta). In steady state j = d = 1:
/// |u - (2 q[k-1] - q[k-2])| > a_max dt^2 + 4 delta. For Gaussian noise of std sigma, delta = 5 sigma
/// almost never rejects a good sample.
/// A good sample is output bit for bit and becomes A (the old A becomes B). A bad one is replaced by p
/// (the whole vector: one sample is one frame, and one motion model keeps the joints consistent),
/// counted once in RejectedSamples(), and leaves A and B unchanged, so j grows through a burst: the
/// replacements of a burst lie on the line through the last two good samples, and the first good sample
/// after it is tested against the threshold grown with j.
///
/// Lock: after `max_consecutive_replacements` (M) replacements in a row the extrapolation is no longer
/// trusted. The gate then holds its last output (p at j = M) while the samples stay non-finite, and
/// accepts the next finite sample whatever its jump (a relock, counted in Relocks()); as at start-up,
/// the sample after a relock is accepted if finite, and the rule applies from the one after that. So a
/// finite outlier is replaced at most M times in a row, and a non-finite sample never passes.
///
/// Start-up: the test needs two accepted samples. SetInitialMotion() provides them (tick 0 is then
/// tested); otherwise the first two finite samples are accepted untested, and a non-finite sample is
/// replaced by the last accepted one (by zero before any).
///
/// Trust: a tick's sample is *vouched for* if it passed the test above (accepted with two accepted
/// samples to test it against). Replaced samples, a relock's sample and the untested samples of start-up
/// and after a relock are not; the history set by SetInitialMotion() counts as two vouched samples. The
/// finite-difference stencil of tick k is q[k], q[k-1], q[k-2], so
///   sample_trusted[k] = 1  iff the samples of ticks k, k-1 and k-2 were all vouched for.
/// One replaced tick makes 3 ticks untrusted, a burst of b replaced ticks b + 2; a dropout that ends in a
/// relock at tick r every tick from its first replaced one to r + 3 (the relock's sample and the untested
/// one after it are in the stencils up to r + 3).
/// Learners that read the output (OffsetAdapter, GaussianProcessErrorModel) skip those ticks.
class MeasurementGate final : public Block {
 public:
  /// Limits of the gate (units of the measured positions: m for the planar study, rad for the KUKA arm).
  struct Params {
    bool enabled = false;                   ///< whether a scenario puts the gate into its measurement path
    double max_acceleration = 50.0;         ///< a_max [units/s^2], finite and > 0: the largest |qdd| expected
    double noise_allowance = 1e-3;          ///< delta [units], finite and >= 0: the largest noise of a sample
    int max_consecutive_replacements = 10;  ///< M, in [1, kMaxConsecutiveReplacements]
  };
  static constexpr int kMaxConsecutiveReplacements = 1000000;

  /// `num_joints` >= 1, `period_sec` > 0 (finite), and `params` as documented in Params (`enabled` is
  /// not read). Throws std::invalid_argument naming the parameter, its allowed range and the value.
  MeasurementGate(int num_joints, const Params& params, double period_sec);

  /// Fills the history as if the joints had moved with constant acceleration `qdd0` through (q0, qdot0)
  /// at t = 0 (as FiniteDifferenceEstimator::SetInitialMotion), so tick 0 is already tested. Throws
  /// std::invalid_argument for vectors not of size num_joints().
  void SetInitialMotion(Context& context, const Eigen::VectorXd& q0, const Eigen::VectorXd& qdot0,
                        const Eigen::VectorXd& qdd0) const;

  /// Ticks whose sample was replaced (non-finite or outlier), once per tick whatever the number of joints.
  std::int64_t RejectedSamples(const Context& context) const;
  /// Finite samples accepted after the lock was lost (more than M replacements in a row).
  std::int64_t Relocks(const Context& context) const;
  /// The largest |u_i - p_i| accepted `j` >= 1 ticks after the newest accepted sample A when A was
  /// accepted `d` >= 1 ticks after B: 0.5 a_max dt^2 j (j + d) + 2 (1 + j / d) delta [units].
  double Threshold(double j, double d) const;

  int num_joints() const { return num_joints_; }
  const Params& params() const { return params_; }
  double period_sec() const { return period_sec_; }

 private:
  enum class Verdict { kAccept, kRelock, kExtrapolate, kHold };
  /// This tick's verdict from the input and the state (what both the outputs and the update act on).
  Verdict Judge(const BlockContext& context) const;
  /// Writes the gate's output for `verdict` into `out` (size num_joints()).
  void WriteOutput(const BlockContext& context, Verdict verdict, double* out) const;
  /// The prediction of joint `i`: the line through B and A, `j` ticks after A.
  double Predict(const BlockContext& context, int i, double j) const;
  void CalcPosition(const BlockContext& context, VectorView out) const;
  void CalcFault(const BlockContext& context, VectorView out) const;
  void CalcSampleTrusted(const BlockContext& context, VectorView out) const;
  /// Whether this tick's sample, judged `verdict`, passed the test (accepted with two samples to test on).
  bool Vouched(const BlockContext& context, Verdict verdict) const;
  void Update(const BlockContext& context, DiscreteValues& next) const;

  int num_joints_;
  Params params_;
  double period_sec_;
  InputPort q_;
  DiscreteStateIndex newest_;       // A, the last accepted sample
  DiscreteStateIndex older_;        // B, the accepted sample before A
  DiscreteStateIndex spacing_;      // d, ticks from B to A
  DiscreteStateIndex history_;      // accepted samples since start or relock, capped at 2
  DiscreteStateIndex consecutive_;  // replacements since A (j - 1)
  DiscreteStateIndex rejected_samples_;
  DiscreteStateIndex relocks_;
  DiscreteStateIndex vouched_streak_;  // vouched samples in a row up to the previous tick, capped at 2
};

}  // namespace idlearn
