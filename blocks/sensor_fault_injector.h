#pragma once
/// @file
/// Scripted and seeded sensor faults on a measured signal: NaN and infinite samples, spikes, dropouts.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "blocks/framework/block.h"

namespace idlearn {

/// Passes input "signal" to output "corrupted" (feedthrough, every `period_sec`), except on faulty ticks:
///   kNaN       the entry reads NaN (a lost sample; several ticks: a dropout that reports NaN)
///   kInfinity  the entry reads +inf
///   kSpike     `spike` [units] is added to the entry
///   kHold      the entry repeats its value of the last tick before the fault (a frozen sensor; zero if
///              the fault starts at tick 0)
/// Faults come from a script (ScheduledFault: kind, first tick, length, joint or all) and from seeded
/// per-tick draws: with probability nan_probability the whole sample is NaN, with spike_probability
/// spike_size is added to every entry, and with dropout_probability a dropout of dropout_ticks ticks
/// starts (NaN, or held if dropout_holds). Where faults overlap, NaN wins over inf, inf over hold, and
/// spikes add to a held value. The draws are a function of (Context seed, block, tick) only, so runs are
/// reproducible and a tick's value does not depend on how often it is evaluated.
class SensorFaultInjector final : public Block {
 public:
  enum class FaultKind { kNaN, kInfinity, kSpike, kHold };
  /// One scripted fault.
  struct ScheduledFault {
    FaultKind kind = FaultKind::kNaN;
    std::int64_t first_tick = 0;  ///< >= 0
    std::int64_t num_ticks = 1;   ///< >= 1
    int joint = -1;               ///< the entry it corrupts, or -1 for every entry
    double spike = 1.0;           ///< added by kSpike [units], finite
  };
  /// Every fault of a run (the defaults inject none).
  struct Params {
    std::vector<ScheduledFault> scheduled;
    double nan_probability = 0.0;      ///< per tick, in [0, 1]
    double spike_probability = 0.0;    ///< per tick, in [0, 1]
    double spike_size = 1.0;           ///< [units], finite
    double dropout_probability = 0.0;  ///< per tick a dropout starts, in [0, 1]
    int dropout_ticks = 10;            ///< length of a random dropout, in [1, kMaxDropoutTicks]
    bool dropout_holds = false;        ///< random dropouts hold the last value instead of reading NaN
    /// Whether any fault is configured (a scenario adds the block only then).
    bool InjectsFaults() const {
      return !scheduled.empty() || nan_probability > 0.0 || spike_probability > 0.0 || dropout_probability > 0.0;
    }
  };
  static constexpr int kMaxDropoutTicks = 100000;

  /// `size` >= 1 entries, `period_sec` > 0. Throws std::invalid_argument naming the parameter (and the
  /// scheduled fault's index), its allowed range and the value.
  SensorFaultInjector(int size, const Params& params, double period_sec);

  const Params& params() const { return params_; }

 private:
  /// Uniform in [0, 1) for this block's seed, `tick` and `stream`.
  static double Uniform(std::uint64_t seed, std::int64_t tick, std::uint64_t stream);
  /// Whether a random dropout covers `tick`.
  bool InRandomDropout(std::uint64_t seed, std::int64_t tick) const;
  /// Writes this tick's corrupted values into `out` and the next held values into `next_held` (either
  /// may be null).
  void Corrupt(const BlockContext& context, double* out, double* next_held) const;
  void CalcCorrupted(const BlockContext& context, VectorView out) const;
  void Update(const BlockContext& context, DiscreteValues& next) const;

  int size_;
  Params params_;
  InputPort signal_;
  DiscreteStateIndex held_;  // per entry: the value a hold repeats (the last unheld input)
};

}  // namespace idlearn
