#pragma once
/// @file
/// The drifting sliding-window GP that learns the rigid-body model's torque error (Section III,
/// Algorithm 1 lines 2, 6 and 7).

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "blocks/framework/block.h"
#include "blocks/models/inverse_dynamics_model.h"
#include "solvers/gp_hyperparameters.h"
#include "solvers/hyperparameter_update.h"

namespace idlearn {

/// One zero-mean squared-exponential GP per joint on a window of the N latest points
///   x = (q, qdot, qdd_a) (3 J inputs),   y = tau - tau_rbd(q, qdot, qdd_a)   (Algorithm 1, line 6),
/// with hyperparameters theta = (sigma_y, sigma_f, lambda) per joint, smoothed and accepted only if the
/// log likelihood rose (Section III-B), and the kappa-smoothed prediction at (q, qdot, qdd_desired):
///   Psi[k] = (1 - kappa) Psi[k-1] + kappa f(q[k], qdot[k], qdd_d[k]).
///
/// Inputs: "q", "qdot", "qdd_desired" (this tick), "qdd_actual" (the previous tick's actual
/// acceleration, from the finite-difference estimator) and "tau" (the torque applied this tick).
/// Output "psi" [torque units] reads q, qdot and qdd_desired only, so feeding it into the torque that
/// comes back on "tau" is no algebraic loop.
///
/// Timing within the sampled loop (documented in docs/paper_to_code.md): the update at tick k forms the
/// point of tick k-1 (its acceleration is measurable only now), slides the window, takes the
/// hyperparameter step and refits; the output at tick k predicts with the model fitted at tick k-1,
/// whose newest point is from tick k-2.
///
/// Target (Params::target, an option beyond the paper): with kDesiredAcceleration the point of tick k-1 is
///   x = (q, qdot, qdd_d) (3 J inputs),   y = tau - tau_rbd(q, qdot, qdd_d),
/// the desired acceleration of that tick (held in the state) instead of the measured one. In a diagram where
/// tau = tau_rbd(q, qdot, qdd_d) + w + Psi, y is the correction w + Psi the controller applied: the GP
/// learns the correction as a function of the state and the desired acceleration, the quantity it is
/// queried with, and the noisy measured acceleration enters neither its inputs nor its targets (only the
/// offset adapter's step, through w). "qdd_actual" is then not read (its non-finite values are not
/// rejected samples).
///
/// Trusted samples only (Params::reads_sample_trusted, off by default): adds the input "sample_trusted"
/// (1 value, e.g. MeasurementGate's output of that name), read by the update together with "qdd_actual"
/// of the same tick. When it is not > 0.5 (0, or NaN) the update forms no point: nothing is added, the
/// window does not slide, no hyperparameter step is taken and the fit is kept; the tick is counted in
/// UntrustedSamples() (not in RejectedSamples, its values are not read). The prediction goes on, and the
/// tick's q, qdot and tau are stored as usual for the next point, so the window is the same as if that
/// point had never been presented.
///
/// Input weights (Params::input_weights, all 1 by default = the paper's isotropic GP): the GP's input is
/// (w_q q, w_qdot qdot, w_qdd qdd) for the window's points and the queries alike, i.e. one fixed length
/// scale per group, lambda / w (a fixed ARD over the three groups of mixed units). The window state
/// "window_inputs" holds the weighted inputs; the targets use the unweighted ones. With all weights 1 no
/// multiplication is done (the same bits as without the option).
///
/// Per-joint noise floors (Params::noise_floor_per_joint, empty by default = one bound for every joint): the
/// joints' torques differ by orders of magnitude (a shoulder's target noise is its acceleration noise times
/// an inertia of kg m^2, a wrist's little more than the torque noise), so one lower bound of sigma_y is either
/// below the shoulder's noise or far above the wrist's. Joint k's hyperparameter step and fits then use the
/// bounds of hyperparameters with lower.noise_std replaced by its entry (each joint's GP is its own problem).
/// The initial sigma_y must lie within every joint's bounds.
///
/// Predictive variance (Params::computes_predictive_variance, off by default): adds the output
/// "predictive_variance_ratio" (J values in [0, 1], reading q, qdot and qdd_desired like "psi"): per joint,
/// the latent posterior variance at this tick's query divided by the prior's, (sigma_f^2 - k_*^T K^-1 k_*) /
/// sigma_f^2, from the fit the prediction uses (the last update's, kept in the Context's workspace); 1 (the
/// prior) while fewer than min_points are in the window, after a failed fit or for a non-finite query.
/// Costs one triangular solve (N^2) per joint and tick.
///
/// A point with a non-finite value is rejected and counted (RejectedSamples), never ingested; a kernel
/// matrix that needs diagonal jitter (it does not factorise, or is numerically singular) is counted
/// (JitterRecoveries), and so is a hyperparameter step whose likelihood comparison had to evaluate one
/// side again at the other's jitter (JitterMatchedComparisons).
///
/// Cost per update with N points: the paper's algorithm takes, per joint, an O(N^2) update of the fit at
/// theta_s for the slid window, the gradient (K^-1, N^3 / 3 multiply-adds) and the candidate's
/// factorisation (N^3 / 6); the amortised mode (Params::hyperparameter_period_ticks) only the O(N^2)
/// update between steps.
class GaussianProcessErrorModel final : public Block {
 public:
  /// Weights of the GP's three input groups (see the class comment); each finite and in (0, kMaxInputWeight].
  struct InputWeights {
    double q = 1.0;     ///< w_q [1 / position unit]
    double qdot = 1.0;  ///< w_qdot [1 / velocity unit]
    double qdd = 1.0;   ///< w_qdd [1 / acceleration unit]
  };
  static constexpr double kMaxInputWeight = 1e6;

  /// Which acceleration a training point pairs with the torque it was commanded with (see the class comment).
  enum class Target {
    kMeasuredAcceleration,  ///< x = (q, qdot, qdd_a), y = tau - tau_rbd(q, qdot, qdd_a): the paper's
    kDesiredAcceleration,   ///< x = (q, qdot, qdd_d), y = tau - tau_rbd(q, qdot, qdd_d): the applied correction
  };

  /// Configuration; ranges are checked by the constructor.
  struct Params {
    int window_size = 50;                          ///< N >= 2 points
    int min_points = 50;                           ///< points needed before predicting, in [2, N]
    double prediction_smoothing = 0.1;             ///< kappa in (0, 1]
    HyperparameterUpdateSettings hyperparameters;  ///< epsilon, steps, step size, bounds
    GpHyperparameters initial{1.0, 3.0, 1.0};      ///< theta at t = 0 (within the bounds)
    /// k in [1, kMaxHyperparameterPeriodTicks]: 1 is the paper's algorithm (every joint takes a
    /// hyperparameter step at every update); k > 1 is the amortised mode: joint j takes its step at the
    /// updates u with u mod k == j mod k (spread over the ticks), and at the others its fit is updated for
    /// the slid window at fixed hyperparameters in O(N^2).
    int hyperparameter_period_ticks = 1;
    /// Threads in [1, WorkerPool::kMaxThreads] that share the joints' fits at each update (the joints are
    /// independent problems; same results as 1 thread): 1 = all on the calling thread; more start a
    /// preallocated WorkerPool per Context (its workspace).
    int worker_threads = 1;
    /// Adds the input "sample_trusted" and learns only from ticks where it is > 0.5 (see the class comment).
    bool reads_sample_trusted = false;
    /// Adds the output "predictive_variance_ratio" (see the class comment).
    bool computes_predictive_variance = false;
    /// Per-group input weights (all 1: the paper's GP; see the class comment).
    InputWeights input_weights;
    /// The training points' acceleration and target (kMeasuredAcceleration: the paper's).
    Target target = Target::kMeasuredAcceleration;
    /// Per-joint lower bounds of sigma_y [torque units]: empty (every joint uses hyperparameters.lower.noise_std,
    /// the paper's single bound), or one entry per joint, finite and >= 0, where an entry > 0 replaces
    /// hyperparameters.lower.noise_std for that joint's GP and 0 keeps it (see the class comment).
    Eigen::VectorXd noise_floor_per_joint;
  };
  static constexpr int kMaxHyperparameterPeriodTicks = 1000000;

  /// `model` is the approximate model whose error is learned. Throws std::invalid_argument naming the
  /// parameter and its allowed range.
  GaussianProcessErrorModel(std::shared_ptr<const InverseDynamicsModel> model, const Params& params, double period_sec);

  std::unique_ptr<BlockWorkspace> MakeWorkspace() const override;

  /// Points rejected because a value was non-finite.
  std::int64_t RejectedSamples(const Context& context) const;
  /// Ticks whose point was not formed because "sample_trusted" was not > 0.5 (0 without that input).
  std::int64_t UntrustedSamples(const Context& context) const;
  std::int64_t JitterRecoveries(const Context& context) const;
  /// Hyperparameter steps whose fits at theta_s and at the candidate had different jitters, so that the
  /// likelihoods were compared at the larger one (HyperparameterUpdateResult::jitter_matched).
  std::int64_t JitterMatchedComparisons(const Context& context) const;
  /// Hyperparameter updates accepted / rejected by the log-likelihood rule so far.
  std::int64_t AcceptedUpdates(const Context& context) const;
  std::int64_t RejectedUpdates(const Context& context) const;
  /// Current smoothed hyperparameters of joint `joint`.
  GpHyperparameters Hyperparameters(const Context& context, int joint) const;
  /// Points currently in the window.
  int WindowCount(const Context& context) const;
  const Params& params() const { return params_; }

 private:
  void CalcPrediction(const BlockContext& context, VectorView psi) const;
  void CalcVarianceRatio(const BlockContext& context, VectorView ratio) const;
  void Update(const BlockContext& context, DiscreteValues& next) const;
  /// Writes this tick's smoothed prediction Psi[k] (state unchanged).
  void Predict(const BlockContext& context, double* psi) const;
  /// Whether joint `joint` takes a hyperparameter step at update number `update`.
  bool TakesHyperparameterStep(std::int64_t update, int joint) const;
  /// Multiplies a GP input (q, qdot, qdd) by the input weights, in place; nothing if they are all 1.
  void WeightInput(Eigen::VectorXd& x) const;

  std::shared_ptr<const InverseDynamicsModel> model_;
  Params params_;
  int num_joints_;
  int input_dim_;
  bool weights_inputs_ = false;                                      // some input weight differs from 1
  Eigen::VectorXd input_weight_;                                     // input_dim: w_q (J times), w_qdot (J), w_qdd (J)
  std::vector<HyperparameterUpdateSettings> joint_hyperparameters_;  // J: the bounds of each joint's steps
  InputPort q_, qdot_, qdd_desired_, qdd_actual_, tau_;
  InputPort sample_trusted_;                                      // Params::reads_sample_trusted only
  DiscreteStateIndex window_inputs_;                              // input_dim x N, column-major ring buffer
  DiscreteStateIndex window_targets_;                             // N x J, column j = targets of joint j
  DiscreteStateIndex window_count_;                               // points in the window, <= N
  DiscreteStateIndex window_next_slot_;                           // ring-buffer column the next point goes to
  DiscreteStateIndex theta_;                                      // 3 x J: sigma_y, sigma_f, lambda
  DiscreteStateIndex alpha_;                                      // N x J
  DiscreteStateIndex psi_;                                        // J
  DiscreteStateIndex has_previous_;                               // 1 once a tick has been stored below
  DiscreteStateIndex previous_q_, previous_qdot_, previous_tau_;  // the previous tick's inputs (J each)
  DiscreteStateIndex previous_qdd_desired_;                       // Target::kDesiredAcceleration only
  DiscreteStateIndex rejected_samples_;                           // non-finite points not ingested
  DiscreteStateIndex untrusted_samples_;                          // ticks not learned from: "sample_trusted" <= 0.5
  DiscreteStateIndex jitter_recoveries_;
  DiscreteStateIndex accepted_updates_, rejected_updates_;  // hyperparameter steps by the likelihood rule
  DiscreteStateIndex jitter_matched_comparisons_;           // steps compared at a common jitter
  DiscreteStateIndex fit_updates_;                          // updates that refitted the window so far
};

}  // namespace idlearn
