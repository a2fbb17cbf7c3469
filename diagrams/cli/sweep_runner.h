#pragma once
/// @file
/// Runs the runs of a sweep on a pool of threads.

#include <cstddef>
#include <functional>
#include <vector>

namespace idlearn {

/// Calls `job(i)` for every i in [0, count) on `threads` workers (0 = one per hardware thread).
/// `progress(done, total)` is called from the workers under a lock after each finished job. The first
/// exception of any job stops the others from starting new jobs and is rethrown after all workers stop.
void RunParallel(std::size_t count, int threads, const std::function<void(std::size_t)>& job,
                 const std::function<void(int done, int total)>& progress = {});

/// The results of `run(configs[i])` in the order of `configs`, computed by RunParallel.
template <class Result, class Config, class Run>
std::vector<Result> RunSweep(const std::vector<Config>& configs, int threads, Run run,
                             const std::function<void(int done, int total)>& progress = {}) {
  std::vector<Result> results(configs.size());
  RunParallel(
      configs.size(), threads, [&](std::size_t i) { results[i] = run(configs[i]); }, progress);
  return results;
}

}  // namespace idlearn
