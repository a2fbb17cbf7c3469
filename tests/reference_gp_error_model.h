#pragma once
/// @file
/// The independent reference of GaussianProcessErrorModel that the optimized block is checked against
/// (tests/gaussian_process_error_model_test.cpp, to 1e-9) and benchmarked against (tests/bench/gp_bench.cpp).

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <memory>
#include <utility>
#include <vector>

#include "blocks/framework/block_workspace.h"
#include "blocks/gaussian_process_error_model.h"
#include "blocks/models/inverse_dynamics_model.h"
#include "solvers/hyperparameter_update.h"

namespace idlearn::testing {

/// GaussianProcessErrorModel's tick written plainly, as Algorithm 1 and Section III-B read: the window in a
/// deque (oldest first), every kernel matrix rebuilt from the raw inputs, one Eigen LLT per fit, the gradient
/// from K^-1 = LLT.solve(I), a smoothed gradient step accepted only if it raises the likelihood; nothing
/// reused between fits or ticks. In the amortised mode (Params::hyperparameter_period_ticks = k > 1), joint j
/// takes its step at the updates u with u mod k == j mod k and is refitted at its hyperparameters at the
/// others. It has no jitter fallback: a failed Cholesky factorization is counted in
/// failed_fits() (a failed fit at the start zeroes that joint's weights and counts as a rejected update; a
/// failed refit between gradient steps keeps the last step's hyperparameters).
class ReferenceGpErrorModel {
 public:
  ReferenceGpErrorModel(std::shared_ptr<const InverseDynamicsModel> model, const GaussianProcessErrorModel::Params& p)
      : model_(std::move(model)), params_(p), workspace_(model_->MakeWorkspace()) {
    const int j = model_->num_joints();
    theta_.assign(j, p.initial);
    alpha_.assign(j, Eigen::VectorXd());
    psi_ = Eigen::VectorXd::Zero(j);
  }

  /// Output psi of this tick, then this tick's update (the block's output and Update).
  Eigen::VectorXd Tick(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, const Eigen::VectorXd& qdd_desired,
                       const Eigen::VectorXd& qdd_actual, const Eigen::VectorXd& tau) {
    const int j = model_->num_joints();
    Eigen::VectorXd query(3 * j);
    query << q, qdot, qdd_desired;
    const double kappa = params_.prediction_smoothing;
    const int n = static_cast<int>(inputs_.size());
    if (n < params_.min_points || !query.allFinite()) {
      if (n < params_.min_points) psi_ *= 1.0 - kappa;
    } else {
      for (int k = 0; k < j; ++k) {
        double mean = 0.0;
        for (int i = 0; i < n; ++i) mean += Kernel(inputs_[i], query, theta_[k]) * alpha_[k](i);
        psi_[k] = (1.0 - kappa) * psi_[k] + kappa * mean;
      }
    }
    const Eigen::VectorXd output = psi_;
    if (has_previous_) {
      Eigen::VectorXd point(3 * j), torque(j);
      point << previous_q_, previous_qdot_, qdd_actual;
      model_->CalcTorque(previous_q_, previous_qdot_, qdd_actual, torque, workspace_.get());
      const Eigen::VectorXd target = previous_tau_ - torque;
      if (point.allFinite() && target.allFinite()) {
        inputs_.push_back(point);
        targets_.push_back(target);
        if (static_cast<int>(inputs_.size()) > params_.window_size) {
          inputs_.pop_front();
          targets_.pop_front();
        }
        if (inputs_.size() >= 2) UpdateHyperparameters();
      }
    }
    previous_q_ = q;
    previous_qdot_ = qdot;
    previous_tau_ = tau;
    has_previous_ = true;
    return output;
  }
  /// Starts from a full window (a benchmark's shortcut: filling N points tick by tick refits N times): the
  /// window becomes `points` / `targets` (oldest first, at most window_size), one update fits it, and the
  /// next Tick() forms its point from (q, qdot, tau) given here and its own qdd_actual.
  void FillWindow(const std::vector<Eigen::VectorXd>& points, const std::vector<Eigen::VectorXd>& targets,
                  const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, const Eigen::VectorXd& tau) {
    inputs_.assign(points.begin(), points.end());
    targets_.assign(targets.begin(), targets.end());
    if (inputs_.size() >= 2) UpdateHyperparameters();
    previous_q_ = q;
    previous_qdot_ = qdot;
    previous_tau_ = tau;
    has_previous_ = true;
  }
  const GpHyperparameters& theta(int joint) const { return theta_[joint]; }
  std::int64_t accepted() const { return accepted_; }
  std::int64_t rejected() const { return rejected_; }
  /// Cholesky factorizations that failed (at the start of an update or at a refit between gradient steps).
  std::int64_t failed_fits() const { return failed_fits_; }

 private:
  struct Fit {
    bool ok = false;
    double log_likelihood = 0.0;
    Eigen::VectorXd alpha;
    Eigen::MatrixXd signal;  // K_f
    Eigen::LLT<Eigen::MatrixXd> llt;
  };

  static double Kernel(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const GpHyperparameters& th) {
    return th.signal_std * th.signal_std * std::exp(-(a - b).squaredNorm() / (2.0 * th.length_scale * th.length_scale));
  }
  Fit FitAt(const Eigen::VectorXd& y, const GpHyperparameters& th) const {
    const int n = static_cast<int>(y.size());
    Fit fit;
    fit.signal.resize(n, n);
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) fit.signal(a, b) = Kernel(inputs_[a], inputs_[b], th);
    Eigen::MatrixXd k = fit.signal;
    k.diagonal().array() += th.noise_std * th.noise_std;
    fit.llt.compute(k);
    if (fit.llt.info() != Eigen::Success) return fit;
    fit.alpha = fit.llt.solve(y);
    const Eigen::MatrixXd l = fit.llt.matrixL();
    fit.log_likelihood =
        -0.5 * y.dot(fit.alpha) - l.diagonal().array().log().sum() - 0.5 * n * std::log(2.0 * 3.14159265358979323846);
    fit.ok = std::isfinite(fit.log_likelihood);
    return fit;
  }
  /// d log p / d(log sigma_y, log sigma_f, log lambda) = 1/2 tr((alpha alpha^T - K^-1) dK/dphi).
  Eigen::Vector3d Gradient(const Fit& fit, const GpHyperparameters& th) const {
    const int n = static_cast<int>(fit.alpha.size());
    const Eigen::MatrixXd w = fit.alpha * fit.alpha.transpose() - fit.llt.solve(Eigen::MatrixXd::Identity(n, n));
    Eigen::MatrixXd distances(n, n);
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) distances(a, b) = (inputs_[a] - inputs_[b]).squaredNorm();
    const double l2 = th.length_scale * th.length_scale;
    return {th.noise_std * th.noise_std * w.trace(), w.cwiseProduct(fit.signal).sum(),
            0.5 * w.cwiseProduct(fit.signal.cwiseProduct(distances)).sum() / l2};
  }
  static double Clamp(double v, double lo, double hi) { return std::min(std::max(v, lo), hi); }
  GpHyperparameters Clamp(const GpHyperparameters& th) const {
    const auto& s = params_.hyperparameters;
    return {Clamp(th.noise_std, s.lower.noise_std, s.upper.noise_std),
            Clamp(th.signal_std, s.lower.signal_std, s.upper.signal_std),
            Clamp(th.length_scale, s.lower.length_scale, s.upper.length_scale)};
  }
  void UpdateHyperparameters() {
    const auto& s = params_.hyperparameters;
    const int n = static_cast<int>(inputs_.size());
    const std::int64_t update = updates_++;
    const int period = params_.hyperparameter_period_ticks;
    for (int k = 0; k < static_cast<int>(theta_.size()); ++k) {
      Eigen::VectorXd y(n);
      for (int i = 0; i < n; ++i) y(i) = targets_[i](k);
      if (update % period != k % period) {
        const Fit refit = FitAt(y, theta_[k]);
        if (!refit.ok) ++failed_fits_;
        alpha_[k] = refit.ok ? refit.alpha : Eigen::VectorXd::Zero(n);
        continue;
      }
      const GpHyperparameters start = Clamp(theta_[k]);
      theta_[k] = start;
      const Fit at_start = FitAt(y, start);
      if (!at_start.ok) {
        ++failed_fits_;
        alpha_[k] = Eigen::VectorXd::Zero(n);
        if (s.gradient_steps > 0) ++rejected_;
        continue;
      }
      alpha_[k] = at_start.alpha;
      if (s.gradient_steps == 0) continue;
      GpHyperparameters th = start, last = start;
      Fit current = at_start;
      for (int step = 0; step < s.gradient_steps; ++step) {
        if (step > 0) {
          Fit refit = FitAt(y, th);
          if (!refit.ok) {
            ++failed_fits_;
            th = last;
            break;
          }
          current = refit;
        }
        last = th;
        const double max_step = HyperparameterUpdateSettings::kMaxLogStep;
        const Eigen::Vector3d log_step =
            (s.step_size * (1.0 / n) * Gradient(current, th)).cwiseMax(-max_step).cwiseMin(max_step);
        th = Clamp({th.noise_std * std::exp(log_step(0)), th.signal_std * std::exp(log_step(1)),
                    th.length_scale * std::exp(log_step(2))});
      }
      const double e = s.smoothing;
      const GpHyperparameters candidate =
          Clamp({(1 - e) * start.noise_std + e * th.noise_std, (1 - e) * start.signal_std + e * th.signal_std,
                 (1 - e) * start.length_scale + e * th.length_scale});
      bool accepted = false;
      if (candidate.noise_std != start.noise_std || candidate.signal_std != start.signal_std ||
          candidate.length_scale != start.length_scale) {
        const Fit at_candidate = FitAt(y, candidate);
        accepted = at_candidate.ok && at_candidate.log_likelihood > at_start.log_likelihood;
        if (accepted) {
          theta_[k] = candidate;
          alpha_[k] = at_candidate.alpha;
        }
      }
      ++(accepted ? accepted_ : rejected_);
    }
  }

  std::shared_ptr<const InverseDynamicsModel> model_;
  GaussianProcessErrorModel::Params params_;
  std::int64_t updates_ = 0;                   // updates that fitted the window
  std::shared_ptr<BlockWorkspace> workspace_;  // scratch of CalcTorque only: copies may share it
  std::deque<Eigen::VectorXd> inputs_, targets_;
  std::vector<GpHyperparameters> theta_;
  std::vector<Eigen::VectorXd> alpha_;
  Eigen::VectorXd psi_, previous_q_, previous_qdot_, previous_tau_;
  bool has_previous_ = false;
  std::int64_t accepted_ = 0, rejected_ = 0, failed_fits_ = 0;
};

}  // namespace idlearn::testing
