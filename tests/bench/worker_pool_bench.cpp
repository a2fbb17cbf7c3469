// WorkerPool::ParallelFor: the cost of one call with trivial tasks, and the speed-up of 7 independent
// ~30 us floating-point tasks (the joints of the arm) on 1 vs 2 threads. "Back to back": calls follow each
// other, the workers are still spinning. "After idle": 1 ms (one control tick) passes untimed before each
// call, so the workers have gone to sleep on the futex and each call pays the wake-up, as in a 1 kHz loop
// with one ParallelFor per tick. Report medians with
//   --benchmark_repetitions=10 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <chrono>
#include <thread>

#include "blocks/framework/worker_pool.h"

namespace {

constexpr int kJoints = 7;
constexpr double kTaskMicroseconds = 30.0;
// Fixed for the "after idle" cases: their timed part is tiny, so a minimum time would mean minutes of sleep.
constexpr int kIdleIterations = 1000;

// A dependent chain of multiply-adds (not vectorisable, not removable), `iterations` long.
double FloatingPointWork(long iterations, double seed) {
  double x = seed;
  for (long k = 0; k < iterations; ++k) x = x * 0.9999999 + 1e-7 * static_cast<double>(k & 15);
  return x;
}

// Iterations of FloatingPointWork taking about kTaskMicroseconds on this machine (best of several trials).
long CalibratedIterations() {
  static const long iterations = [] {
    constexpr long kTrial = 200000;
    double best_us = 1e300;
    for (int trial = 0; trial < 20; ++trial) {
      const auto start = std::chrono::steady_clock::now();
      benchmark::DoNotOptimize(FloatingPointWork(kTrial, 1.0 + trial));
      const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
      if (us < best_us) best_us = us;
    }
    return static_cast<long>(static_cast<double>(kTrial) * kTaskMicroseconds / best_us);
  }();
  return iterations;
}

struct alignas(64) Slot {  // one cache line per task's result: no false sharing between threads
  double value = 0.0;
};

// One task alone, no pool: the calibration check (~30 us).
void BM_OneJointTask(benchmark::State& state) {
  const long iterations = CalibratedIterations();
  double value = 0.0;
  for (auto _ : state) value = FloatingPointWork(iterations, value + 1.0);
  benchmark::DoNotOptimize(value);
}
BENCHMARK(BM_OneJointTask)->UseRealTime()->Unit(benchmark::kMicrosecond);

// One call of `count` trivial tasks; range(0) = threads, range(1) = count.
void BM_ParallelForTrivialBackToBack(benchmark::State& state) {
  idlearn::WorkerPool pool(static_cast<int>(state.range(0)));
  const int count = static_cast<int>(state.range(1));
  Slot slots[kJoints];
  auto task = [&](int i) { slots[i].value += 1.0; };
  pool.ParallelFor(count, task);
  for (auto _ : state) pool.ParallelFor(count, task);
  benchmark::DoNotOptimize(slots[0].value);
}
BENCHMARK(BM_ParallelForTrivialBackToBack)
    ->ArgNames({"threads", "tasks"})
    ->Args({1, kJoints})
    ->Args({2, 2})
    ->Args({2, kJoints})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

// Times one call after sleeping `idle` untimed; manual time.
template <class Task>
void TimeCallsAfterIdle(benchmark::State& state, idlearn::WorkerPool& pool, int count, Task& task) {
  pool.ParallelFor(count, task);
  for (auto _ : state) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    const auto start = std::chrono::steady_clock::now();
    pool.ParallelFor(count, task);
    state.SetIterationTime(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
}

void BM_ParallelForTrivialAfterIdle(benchmark::State& state) {
  idlearn::WorkerPool pool(static_cast<int>(state.range(0)));
  const int count = static_cast<int>(state.range(1));
  Slot slots[kJoints];
  auto task = [&](int i) { slots[i].value += 1.0; };
  TimeCallsAfterIdle(state, pool, count, task);
  benchmark::DoNotOptimize(slots[0].value);
}
BENCHMARK(BM_ParallelForTrivialAfterIdle)
    ->ArgNames({"threads", "tasks"})
    ->Args({1, kJoints})
    ->Args({2, kJoints})
    ->Iterations(kIdleIterations)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);

// 7 tasks of ~30 us each; range(0) = threads.
void BM_SevenJointTasksBackToBack(benchmark::State& state) {
  idlearn::WorkerPool pool(static_cast<int>(state.range(0)));
  const long iterations = CalibratedIterations();
  Slot slots[kJoints];
  auto task = [&](int i) { slots[i].value = FloatingPointWork(iterations, slots[i].value + 1.0); };
  pool.ParallelFor(kJoints, task);
  for (auto _ : state) pool.ParallelFor(kJoints, task);
  benchmark::DoNotOptimize(slots[0].value);
  state.counters["task_us"] = kTaskMicroseconds;
}
BENCHMARK(BM_SevenJointTasksBackToBack)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

void BM_SevenJointTasksAfterIdle(benchmark::State& state) {
  idlearn::WorkerPool pool(static_cast<int>(state.range(0)));
  const long iterations = CalibratedIterations();
  Slot slots[kJoints];
  auto task = [&](int i) { slots[i].value = FloatingPointWork(iterations, slots[i].value + 1.0); };
  TimeCallsAfterIdle(state, pool, kJoints, task);
  benchmark::DoNotOptimize(slots[0].value);
  state.counters["task_us"] = kTaskMicroseconds;
}
BENCHMARK(BM_SevenJointTasksAfterIdle)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Iterations(kIdleIterations)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);

}  // namespace
