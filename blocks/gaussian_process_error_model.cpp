#include "blocks/gaussian_process_error_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "blocks/framework/context.h"
#include "blocks/framework/worker_pool.h"
#include "solvers/squared_exponential_gp.h"

namespace idlearn {
namespace {

/// Preallocated scratch: one GP fit per joint, the shared distance matrix and point buffers.
/// `distances` is kept between ticks for the window in `distance_inputs` (its first distance_count
/// columns), so that a slide recomputes one row and column only.
struct GpWorkspace final : BlockWorkspace {
  GpWorkspace(int capacity, int num_joints, int input_dim)
      : distances(capacity, capacity),
        distance_inputs(Eigen::MatrixXd::Zero(input_dim, capacity)),
        new_distances(capacity),
        query_distances(capacity),
        query(input_dim),
        point(input_dim),
        target(num_joints),
        model_torque(num_joints),
        step_outcome(num_joints, 0),
        jitter_matched(num_joints, 0),
        jitter_recoveries(num_joints, 0) {
    for (int j = 0; j < num_joints; ++j) gps.emplace_back(capacity);
  }
  std::vector<SquaredExponentialGp> gps;
  Eigen::MatrixXd distances;
  Eigen::MatrixXd distance_inputs;
  int distance_count = -1;  // -1: `distances` holds no window
  Eigen::VectorXd new_distances;
  Eigen::VectorXd query_distances;
  Eigen::VectorXd query;
  Eigen::VectorXd point;
  Eigen::VectorXd target;
  Eigen::VectorXd model_torque;
  std::vector<int> step_outcome;                // per joint at this update: 0 no step, 1 accepted, -1 rejected
  std::vector<int> jitter_matched;              // per joint at this update: 1 if the step's comparison matched jitters
  std::vector<std::int64_t> jitter_recoveries;  // per joint at this update
  std::unique_ptr<BlockWorkspace> model;
  std::unique_ptr<WorkerPool> pool;  // null: the joints are fitted on the calling thread
};

void Require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument("GaussianProcessErrorModel: " + message);
}

/// Brings ws.distances to the squared distances of `inputs` (the window after point `slot` was written).
/// If the cached window differs from `inputs` in column `slot` only (the window slid or grew by one
/// point), only row and column `slot` are computed: the same values as ComputeSquaredDistances, as
/// |a - b|^2 is evaluated in the same order either way. Otherwise (first tick, a Context whose state was
/// set from outside) the whole matrix is. Returns true in the first case.
bool UpdateDistances(const Eigen::Ref<const Eigen::MatrixXd>& inputs, int slot, GpWorkspace& ws) {
  const int count = static_cast<int>(inputs.cols());
  const int cached = ws.distance_count;
  bool incremental = cached >= 0 && (cached == count || (cached + 1 == count && slot == cached));
  for (int c = 0; incremental && c < std::min(cached, count); ++c) {
    if (c != slot && inputs.col(c) != ws.distance_inputs.col(c)) incremental = false;
  }
  auto distances = ws.distances.topLeftCorner(count, count);
  if (incremental) {
    auto column = ws.new_distances.head(count);
    SquaredExponentialGp::ComputeSquaredDistancesToPoint(inputs, inputs.col(slot), column);
    column(slot) = 0.0;
    distances.col(slot) = column;
    distances.row(slot) = column.transpose();
    ws.distance_inputs.col(slot) = inputs.col(slot);
  } else {
    SquaredExponentialGp::ComputeSquaredDistances(inputs, distances);
    ws.distance_inputs.leftCols(count) = inputs;
  }
  ws.distance_count = count;
  return incremental;
}

}  // namespace

GaussianProcessErrorModel::GaussianProcessErrorModel(std::shared_ptr<const InverseDynamicsModel> model,
                                                     const Params& params, double period_sec)
    : model_(std::move(model)), params_(params) {
  Require(model_ != nullptr, "null inverse-dynamics model");
  const int n = params_.window_size;
  Require(n >= 2, "window_size must be >= 2, got " + std::to_string(n));
  Require(
      params_.min_points >= 2 && params_.min_points <= n,
      "min_points must be in [2, window_size=" + std::to_string(n) + "], got " + std::to_string(params_.min_points));
  Require(params_.prediction_smoothing > 0.0 && params_.prediction_smoothing <= 1.0,
          "prediction_smoothing (kappa) must be in (0, 1], got " + std::to_string(params_.prediction_smoothing));
  ValidateHyperparameterUpdateSettings(params_.hyperparameters);
  Require(
      params_.hyperparameter_period_ticks >= 1 && params_.hyperparameter_period_ticks <= kMaxHyperparameterPeriodTicks,
      "hyperparameter_period_ticks must be in [1, " + std::to_string(kMaxHyperparameterPeriodTicks) + "], got " +
          std::to_string(params_.hyperparameter_period_ticks));
  Require(params_.worker_threads >= 1 && params_.worker_threads <= WorkerPool::kMaxThreads,
          "worker_threads must be in [1, " + std::to_string(WorkerPool::kMaxThreads) + "], got " +
              std::to_string(params_.worker_threads));
  const auto check_weight = [](double w, const char* name) {
    Require(std::isfinite(w) && w > 0.0 && w <= kMaxInputWeight,
            std::string("input_weights.") + name + " must be in (0, 1e6], got " + std::to_string(w));
  };
  check_weight(params_.input_weights.q, "q");
  check_weight(params_.input_weights.qdot, "qdot");
  check_weight(params_.input_weights.qdd, "qdd");
  const auto& lo = params_.hyperparameters.lower;
  const auto& hi = params_.hyperparameters.upper;
  const auto& th = params_.initial;
  Require(th.noise_std >= lo.noise_std && th.noise_std <= hi.noise_std && th.signal_std >= lo.signal_std &&
              th.signal_std <= hi.signal_std && th.length_scale >= lo.length_scale &&
              th.length_scale <= hi.length_scale,
          "initial hyperparameters must lie within the bounds");

  num_joints_ = model_->num_joints();
  input_dim_ = 3 * num_joints_;
  const int j = num_joints_;
  const Eigen::VectorXd& floors = params_.noise_floor_per_joint;
  Require(floors.size() == 0 || floors.size() == j,
          "noise_floor_per_joint must be empty or have one entry per joint (" + std::to_string(j) + "), got " +
              std::to_string(floors.size()));
  joint_hyperparameters_.assign(j, params_.hyperparameters);
  for (Eigen::Index k = 0; k < floors.size(); ++k) {
    Require(
        std::isfinite(floors[k]) && floors[k] >= 0.0,
        "noise_floor_per_joint[" + std::to_string(k) + "] must be finite and >= 0, got " + std::to_string(floors[k]));
    if (floors[k] == 0.0) continue;
    Require(floors[k] <= th.noise_std && floors[k] <= hi.noise_std,
            "noise_floor_per_joint[" + std::to_string(k) + "] (" + std::to_string(floors[k]) +
                ") must be <= the initial and the upper noise_std (" + std::to_string(th.noise_std) + ", " +
                std::to_string(hi.noise_std) + ")");
    joint_hyperparameters_[k].lower.noise_std = floors[k];
  }
  const InputWeights& w = params_.input_weights;
  weights_inputs_ = w.q != 1.0 || w.qdot != 1.0 || w.qdd != 1.0;
  input_weight_.resize(input_dim_);
  input_weight_ << Eigen::VectorXd::Constant(j, w.q), Eigen::VectorXd::Constant(j, w.qdot),
      Eigen::VectorXd::Constant(j, w.qdd);
  q_ = DeclareInputPort("q", j);
  qdot_ = DeclareInputPort("qdot", j);
  qdd_desired_ = DeclareInputPort("qdd_desired", j);
  qdd_actual_ = DeclareInputPort("qdd_actual", j);
  tau_ = DeclareInputPort("tau", j);
  if (params_.reads_sample_trusted) sample_trusted_ = DeclareInputPort("sample_trusted", 1);
  DeclareOutputPort("psi", j, &GaussianProcessErrorModel::CalcPrediction, DependsOn::Inputs({q_, qdot_, qdd_desired_}));
  if (params_.computes_predictive_variance) {
    DeclareOutputPort("predictive_variance_ratio", j, &GaussianProcessErrorModel::CalcVarianceRatio,
                      DependsOn::Inputs({q_, qdot_, qdd_desired_}));
  }
  window_inputs_ = DeclareDiscreteState("window_inputs", Eigen::VectorXd::Zero(input_dim_ * n));
  window_targets_ = DeclareDiscreteState("window_targets", Eigen::VectorXd::Zero(n * j));
  window_count_ = DeclareDiscreteState("window_count", Eigen::VectorXd::Zero(1));
  window_next_slot_ = DeclareDiscreteState("window_next_slot", Eigen::VectorXd::Zero(1));
  Eigen::VectorXd theta(3 * j);
  for (int k = 0; k < j; ++k) theta.segment<3>(3 * k) << th.noise_std, th.signal_std, th.length_scale;
  theta_ = DeclareDiscreteState("theta", theta);
  alpha_ = DeclareDiscreteState("alpha", Eigen::VectorXd::Zero(n * j));
  psi_ = DeclareDiscreteState("psi", Eigen::VectorXd::Zero(j));
  has_previous_ = DeclareDiscreteState("has_previous_tick", Eigen::VectorXd::Zero(1));
  previous_q_ = DeclareDiscreteState("previous_q", Eigen::VectorXd::Zero(j));
  previous_qdot_ = DeclareDiscreteState("previous_qdot", Eigen::VectorXd::Zero(j));
  previous_tau_ = DeclareDiscreteState("previous_tau", Eigen::VectorXd::Zero(j));
  if (params_.target == Target::kDesiredAcceleration) {
    previous_qdd_desired_ = DeclareDiscreteState("previous_qdd_desired", Eigen::VectorXd::Zero(j));
  }
  rejected_samples_ = DeclareDiscreteState("rejected_samples", Eigen::VectorXd::Zero(1));
  untrusted_samples_ = DeclareDiscreteState("untrusted_samples", Eigen::VectorXd::Zero(1));
  jitter_recoveries_ = DeclareDiscreteState("jitter_recoveries", Eigen::VectorXd::Zero(1));
  accepted_updates_ = DeclareDiscreteState("accepted_hyperparameter_updates", Eigen::VectorXd::Zero(1));
  rejected_updates_ = DeclareDiscreteState("rejected_hyperparameter_updates", Eigen::VectorXd::Zero(1));
  jitter_matched_comparisons_ = DeclareDiscreteState("jitter_matched_comparisons", Eigen::VectorXd::Zero(1));
  fit_updates_ = DeclareDiscreteState("fit_updates", Eigen::VectorXd::Zero(1));
  DeclarePeriodicUpdate(period_sec, &GaussianProcessErrorModel::Update);
}

std::unique_ptr<BlockWorkspace> GaussianProcessErrorModel::MakeWorkspace() const {
  auto workspace = std::make_unique<GpWorkspace>(params_.window_size, num_joints_, input_dim_);
  workspace->model = model_->MakeWorkspace();
  if (params_.worker_threads > 1) workspace->pool = std::make_unique<WorkerPool>(params_.worker_threads);
  return workspace;
}

void GaussianProcessErrorModel::Predict(const BlockContext& context, double* psi) const {
  auto& ws = context.workspace<GpWorkspace>();
  const auto previous_psi = context.discrete_state(psi_);
  const double kappa = params_.prediction_smoothing;
  const int count = static_cast<int>(context.discrete_state(window_count_)[0]);
  const int j = num_joints_;
  ws.query << context.input(q_), context.input(qdot_), context.input(qdd_desired_);
  WeightInput(ws.query);
  if (count < params_.min_points || !ws.query.allFinite()) {
    // No trustworthy model yet (or an invalid query): the prediction decays with kappa toward 0.
    for (int k = 0; k < j; ++k) psi[k] = count < params_.min_points ? (1.0 - kappa) * previous_psi[k] : previous_psi[k];
    return;
  }
  const int n = params_.window_size;
  const Eigen::Map<const Eigen::MatrixXd> inputs(context.discrete_state(window_inputs_).data(), input_dim_, n);
  auto distances = ws.query_distances.head(count);
  SquaredExponentialGp::ComputeSquaredDistancesToPoint(inputs.leftCols(count), ws.query, distances);
  const auto theta = context.discrete_state(theta_);
  const Eigen::Map<const Eigen::MatrixXd> alpha(context.discrete_state(alpha_).data(), n, j);
  for (int k = 0; k < j; ++k) {
    const GpHyperparameters hyperparameters{theta[3 * k], theta[3 * k + 1], theta[3 * k + 2]};
    const double mean = SquaredExponentialGp::PredictMean(distances, alpha.col(k).head(count), hyperparameters);
    psi[k] = (1.0 - kappa) * previous_psi[k] + kappa * mean;
  }
}

void GaussianProcessErrorModel::CalcPrediction(const BlockContext& context, VectorView psi) const {
  Predict(context, psi.data());
}

void GaussianProcessErrorModel::CalcVarianceRatio(const BlockContext& context, VectorView ratio) const {
  auto& ws = context.workspace<GpWorkspace>();
  const int count = static_cast<int>(context.discrete_state(window_count_)[0]);
  ratio.setOnes();  // the prior
  ws.query << context.input(q_), context.input(qdot_), context.input(qdd_desired_);
  WeightInput(ws.query);
  if (count < params_.min_points || !ws.query.allFinite()) return;
  const Eigen::Map<const Eigen::MatrixXd> inputs(context.discrete_state(window_inputs_).data(), input_dim_,
                                                 params_.window_size);
  auto distances = ws.query_distances.head(count);
  SquaredExponentialGp::ComputeSquaredDistancesToPoint(inputs.leftCols(count), ws.query, distances);
  for (int k = 0; k < num_joints_; ++k) {
    SquaredExponentialGp& gp = ws.gps[k];
    if (gp.size() != count) continue;  // no fit of this window (a failed fit): the prior
    const double prior = gp.hyperparameters().signal_std * gp.hyperparameters().signal_std;
    ratio[k] = std::min(1.0, gp.PredictiveVariance(distances) / prior);
  }
}

void GaussianProcessErrorModel::Update(const BlockContext& context, DiscreteValues& next) const {
  auto& ws = context.workspace<GpWorkspace>();
  const int j = num_joints_;
  const int n = params_.window_size;
  Predict(context, next.get(psi_).data());

  double& window_count = next.get(window_count_)[0];
  double& next_slot = next.get(window_next_slot_)[0];
  bool ingested = false;
  int ingested_slot = -1;
  const bool has_previous = context.discrete_state(has_previous_)[0] != 0.0;
  const bool untrusted = params_.reads_sample_trusted && !(context.input(sample_trusted_)[0] > 0.5);
  if (has_previous && untrusted) {
    next.get(untrusted_samples_)[0] += 1.0;  // no point, no slide, no step: the fit of the last update stays
  } else if (has_previous) {
    // Algorithm 1, line 6: the point of the previous tick, now that its acceleration is known.
    const auto q = context.discrete_state(previous_q_);
    const auto qdot = context.discrete_state(previous_qdot_);
    const auto tau = context.discrete_state(previous_tau_);
    // The point's acceleration: the measured one of the previous tick (the paper's), or its desired one.
    const auto acceleration = params_.target == Target::kDesiredAcceleration
                                  ? context.discrete_state(previous_qdd_desired_)
                                  : context.input(qdd_actual_);
    ws.point << q, qdot, acceleration;
    WeightInput(ws.point);
    model_->CalcTorque(q, qdot, acceleration, ws.model_torque, ws.model.get());
    ws.target = tau - ws.model_torque;
    if (ws.point.allFinite() && ws.target.allFinite()) {
      const int slot = static_cast<int>(next_slot);
      Eigen::Map<Eigen::MatrixXd>(next.get(window_inputs_).data(), input_dim_, n).col(slot) = ws.point;
      Eigen::Map<Eigen::MatrixXd> targets(next.get(window_targets_).data(), n, j);
      targets.row(slot) = ws.target.transpose();
      window_count = std::min<double>(window_count + 1.0, n);
      next_slot = (slot + 1) % n;
      ingested = true;
      ingested_slot = slot;
    } else {
      next.get(rejected_samples_)[0] += 1.0;
    }
  }

  const int count = static_cast<int>(window_count);
  if (ingested && count >= 2) {
    // Algorithm 1, line 7: warm-started hyperparameter step, epsilon smoothing, likelihood acceptance
    // (every joint at every update in the paper's algorithm; spread over the updates in the amortised mode).
    const Eigen::Map<const Eigen::MatrixXd> inputs(next.get(window_inputs_).data(), input_dim_, n);
    const Eigen::Map<const Eigen::MatrixXd> targets(next.get(window_targets_).data(), n, j);
    auto distances = ws.distances.topLeftCorner(count, count);
    // The fits of the last update hold the cached window; if only point `ingested_slot` changed since,
    // they are updated in O(N^2).
    const Eigen::Index changed_point = UpdateDistances(inputs.leftCols(count), ingested_slot, ws) ? ingested_slot : -1;
    double& fit_updates = next.get(fit_updates_)[0];
    const auto update = static_cast<std::int64_t>(fit_updates);
    fit_updates += 1.0;
    VectorView theta = next.get(theta_);
    Eigen::Map<Eigen::MatrixXd> alpha(next.get(alpha_).data(), n, j);
    // One joint's fit; joints touch disjoint state (their theta, alpha column and GP) and only read the
    // shared window, so they may run on several threads.
    const auto fit_joint = [&](int k) {
      GpHyperparameters smoothed{theta[3 * k], theta[3 * k + 1], theta[3 * k + 2]};
      SquaredExponentialGp& gp = ws.gps[k];
      const std::int64_t jitter_before = gp.jitter_recoveries();
      const auto window_targets = targets.col(k).head(count);
      ws.step_outcome[k] = 0;
      ws.jitter_matched[k] = 0;
      if (TakesHyperparameterStep(update, k)) {
        const HyperparameterUpdateResult result = UpdateSmoothedHyperparameters(
            distances, window_targets, joint_hyperparameters_[k], &smoothed, &gp, changed_point);
        if (params_.hyperparameters.gradient_steps > 0) ws.step_outcome[k] = result.accepted ? 1 : -1;
        ws.jitter_matched[k] = result.jitter_matched ? 1 : 0;
      } else if (changed_point >= 0) {
        gp.FitChangedPoint(distances, window_targets, smoothed, changed_point);
      } else {
        gp.Fit(distances, window_targets, smoothed);
      }
      ws.jitter_recoveries[k] = gp.jitter_recoveries() - jitter_before;
      theta.segment<3>(3 * k) << smoothed.noise_std, smoothed.signal_std, smoothed.length_scale;
      alpha.col(k).setZero();
      if (gp.size() == count) alpha.col(k).head(count) = gp.alpha();
    };
    if (ws.pool) {
      ws.pool->ParallelFor(j, fit_joint);
    } else {
      for (int k = 0; k < j; ++k) fit_joint(k);
    }
    for (int k = 0; k < j; ++k) {
      next.get(jitter_recoveries_)[0] += static_cast<double>(ws.jitter_recoveries[k]);
      if (ws.step_outcome[k] != 0) next.get(ws.step_outcome[k] > 0 ? accepted_updates_ : rejected_updates_)[0] += 1.0;
      next.get(jitter_matched_comparisons_)[0] += static_cast<double>(ws.jitter_matched[k]);
    }
  }

  next.get(previous_q_) = context.input(q_);
  next.get(previous_qdot_) = context.input(qdot_);
  next.get(previous_tau_) = context.input(tau_);
  if (params_.target == Target::kDesiredAcceleration) next.get(previous_qdd_desired_) = context.input(qdd_desired_);
  next.get(has_previous_)[0] = 1.0;
}

bool GaussianProcessErrorModel::TakesHyperparameterStep(std::int64_t update, int joint) const {
  const int period = params_.hyperparameter_period_ticks;
  return update % period == joint % period;
}

void GaussianProcessErrorModel::WeightInput(Eigen::VectorXd& x) const {
  if (weights_inputs_) x.array() *= input_weight_.array();
}

std::int64_t GaussianProcessErrorModel::RejectedSamples(const Context& context) const {
  return static_cast<std::int64_t>(context.discrete_state(*this, rejected_samples_)[0]);
}
std::int64_t GaussianProcessErrorModel::UntrustedSamples(const Context& context) const {
  return static_cast<std::int64_t>(context.discrete_state(*this, untrusted_samples_)[0]);
}
std::int64_t GaussianProcessErrorModel::JitterRecoveries(const Context& context) const {
  return static_cast<std::int64_t>(context.discrete_state(*this, jitter_recoveries_)[0]);
}
std::int64_t GaussianProcessErrorModel::JitterMatchedComparisons(const Context& context) const {
  return static_cast<std::int64_t>(context.discrete_state(*this, jitter_matched_comparisons_)[0]);
}
std::int64_t GaussianProcessErrorModel::AcceptedUpdates(const Context& context) const {
  return static_cast<std::int64_t>(context.discrete_state(*this, accepted_updates_)[0]);
}
std::int64_t GaussianProcessErrorModel::RejectedUpdates(const Context& context) const {
  return static_cast<std::int64_t>(context.discrete_state(*this, rejected_updates_)[0]);
}
GpHyperparameters GaussianProcessErrorModel::Hyperparameters(const Context& context, int joint) const {
  const auto theta = context.discrete_state(*this, theta_);
  return {theta[3 * joint], theta[3 * joint + 1], theta[3 * joint + 2]};
}
int GaussianProcessErrorModel::WindowCount(const Context& context) const {
  return static_cast<int>(context.discrete_state(*this, window_count_)[0]);
}

}  // namespace idlearn
