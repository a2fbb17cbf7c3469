#pragma once
/// @file
/// A preallocated pool of worker threads for independent per-tick problems (e.g. one per joint), with an
/// allocation-free, mutex-free ParallelFor for the control loop.

#include <chrono>
#include <memory>
#include <type_traits>

namespace idlearn {

namespace detail {
struct WorkerPoolState;  // the shared atomics and the threads, in worker_pool.cpp
}  // namespace detail

/// Runs independent tasks of one tick over several cores. The threads are started by the constructor;
/// ParallelFor() takes no lock and allocates nothing.
///
/// Distribution: dynamic. The indices are claimed one at a time from a shared atomic counter by the caller
/// and by every worker that is awake, so a few uneven tasks (7 joints on 2 threads) balance themselves, and
/// a worker that wakes late only takes fewer indices: the caller never waits for a worker that has not
/// started a task. It does wait for a worker preempted in the middle of a task, so on an oversubscribed
/// machine a call can be slower than the plain loop.
///
/// Waiting: between calls the workers spin (with a pause instruction) for `spin_before_sleep`, then sleep
/// on a futex; a call wakes sleeping workers with one futex wake. The caller waits for the last running
/// task the same way. Calls closer together than `spin_before_sleep` thus cost no system call.
///
/// ParallelFor() must not be called concurrently from several threads, nor re-entrantly from a task; both
/// are detected and refused with std::logic_error. Linux only (futex).
class WorkerPool {
 public:
  /// The task signature: `task(context, index)`.
  using Task = void (*)(void* context, int index);

  static constexpr int kMaxThreads = 64;
  static constexpr std::chrono::microseconds kDefaultSpinBeforeSleep{50};
  static constexpr std::chrono::microseconds kMaxSpinBeforeSleep{1000000};

  /// `num_threads` in [1, kMaxThreads] threads in all: the calling thread plus `num_threads` - 1 workers
  /// started here. `spin_before_sleep` in [0, 1 s]: how long an idle thread spins before it sleeps.
  /// Throws std::invalid_argument (naming the parameter and its range) otherwise.
  explicit WorkerPool(int num_threads, std::chrono::microseconds spin_before_sleep = kDefaultSpinBeforeSleep);
  /// Wakes, stops and joins the workers.
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;
  WorkerPool(WorkerPool&&) = delete;
  WorkerPool& operator=(WorkerPool&&) = delete;

  /// Runs `task(context, i)` exactly once for every i in [0, `count`), spread over the threads (the caller
  /// takes part), and returns when all have finished. No heap allocation, no mutex. If tasks throw, every
  /// other index still runs and the first exception captured is rethrown here; the pool stays usable.
  /// `count` <= 1 or a pool of one thread runs the loop inline on the caller. Throws std::invalid_argument
  /// for `count` < 0 or a null `task`, std::logic_error on a concurrent or re-entrant call.
  void ParallelFor(int count, Task task, void* context);

  /// ParallelFor over a callable `f(int index)` (called from several threads at once, so it must be safe
  /// to call concurrently for different indices). No std::function, no allocation.
  template <class F>
  void ParallelFor(int count, F&& f) {
    using Callable = std::remove_reference_t<F>;
    ParallelFor(
        count, [](void* context, int index) { (*static_cast<Callable*>(context))(index); },
        const_cast<void*>(static_cast<const void*>(std::addressof(f))));
  }

  /// Threads in all, the caller included.
  int num_threads() const { return num_threads_; }

 private:
  int num_threads_;
  std::unique_ptr<detail::WorkerPoolState> state_;
};

}  // namespace idlearn
