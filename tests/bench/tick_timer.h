#pragma once
/// @file
/// Per-iteration wall times of a Google Benchmark loop, reported as per-tick percentiles.

#include <benchmark/benchmark.h>

#include <chrono>
#include <string>
#include <vector>

#include "solvers/percentiles.h"

namespace idlearn::bench {

/// Times each iteration (one tick) between Start() and Stop() with the steady clock, or takes a measured
/// duration through Add(); on destruction reports the per-tick median, p99, p99.9 and maximum [us] as the
/// counters <prefix>median_us, <prefix>p99_us, <prefix>p999_us and <prefix>max_us.
class TickTimer {
 public:
  explicit TickTimer(benchmark::State& state, std::string prefix = "") : state_(state), prefix_(std::move(prefix)) {
    samples_.reserve(static_cast<std::size_t>(state.max_iterations));
  }
  TickTimer(const TickTimer&) = delete;
  TickTimer& operator=(const TickTimer&) = delete;
  void Start() { start_ = std::chrono::steady_clock::now(); }
  void Stop() { Add(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start_).count()); }
  void Add(double us) {
    if (samples_.size() < samples_.capacity()) samples_.push_back(us);
  }
  /// The summary so far (sorts the samples).
  SampleSummary Summary() { return SummarizeSamples(samples_); }
  ~TickTimer() {
    const SampleSummary summary = SummarizeSamples(samples_);
    state_.counters[prefix_ + "median_us"] = summary.median;
    state_.counters[prefix_ + "p99_us"] = summary.p99;
    state_.counters[prefix_ + "p999_us"] = summary.p999;
    state_.counters[prefix_ + "max_us"] = summary.max;
  }

 private:
  benchmark::State& state_;
  std::string prefix_;
  std::vector<double> samples_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace idlearn::bench
