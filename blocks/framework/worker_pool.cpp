#include "blocks/framework/worker_pool.h"

#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <climits>
#include <cstdint>
#include <exception>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace idlearn {

namespace {

static_assert(sizeof(std::atomic<int>) == sizeof(int) && std::atomic<int>::is_always_lock_free,
              "the futex words are std::atomic<int> used as plain ints by the kernel");
static_assert(std::atomic<std::uint64_t>::is_always_lock_free, "the work word needs a lock-free 64-bit CAS");

constexpr std::size_t kCacheLine = 64;

// The work word: (sequence << 32) | next unclaimed index. An odd sequence means "closed": the caller is
// writing the next call's task, context and count, and no index may be claimed.
constexpr std::uint64_t Pack(std::uint32_t sequence, std::uint32_t index) {
  return (static_cast<std::uint64_t>(sequence) << 32) | index;
}
constexpr bool IsClosed(std::uint64_t word) { return ((word >> 32) & 1u) != 0; }
constexpr int IndexOf(std::uint64_t word) { return static_cast<int>(word & 0xffffffffu); }

inline void CpuRelax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  asm volatile("yield" ::: "memory");
#endif
}

void FutexWait(std::atomic<int>& word, int expected) {
  // Returns at once if `word` != `expected` (EAGAIN), on a wake, or spuriously (EINTR): callers re-check.
  syscall(SYS_futex, reinterpret_cast<int*>(&word), FUTEX_WAIT_PRIVATE, expected, nullptr, nullptr, 0);
}

void FutexWake(std::atomic<int>& word, int waiters) {
  syscall(SYS_futex, reinterpret_cast<int*>(&word), FUTEX_WAKE_PRIVATE, waiters, nullptr, nullptr, 0);
}

// Spins with a pause instruction until `ready()` or `spin` has passed; true if ready.
template <class Ready>
bool SpinUntil(Ready ready, std::chrono::microseconds spin) {
  if (ready()) return true;
  if (spin.count() == 0) return false;
  const auto deadline = std::chrono::steady_clock::now() + spin;
  for (unsigned i = 1;; ++i) {
    CpuRelax();
    if (ready()) return true;
    if ((i & 63u) == 0 && std::chrono::steady_clock::now() >= deadline) return false;
  }
}

}  // namespace

namespace detail {

struct WorkerPoolState {
  // The current call, written by the caller while the work word is closed, read by the threads that claim
  // from it (relaxed: a successful claim on the open word proves that the values read belong to it).
  alignas(kCacheLine) std::atomic<std::uint64_t> work{Pack(0, 0)};
  std::atomic<int> count{0};
  std::atomic<WorkerPool::Task> task{nullptr};
  std::atomic<void*> context{nullptr};

  // Completion: indices finished in this call; the caller sleeps on it when caller_waiting is set.
  alignas(kCacheLine) std::atomic<int> done{0};
  std::atomic<int> caller_waiting{0};

  // Wake-up of idle workers: bumped once per call; workers sleep on it when spinning has timed out.
  alignas(kCacheLine) std::atomic<int> wake_generation{0};
  std::atomic<int> sleepers{0};
  std::atomic<bool> stop{false};
  std::atomic<int> started{0};  // workers that have entered their loop (the constructor waits for all)

  // Caller-side bookkeeping.
  alignas(kCacheLine) std::atomic<bool> in_call{false};
  std::atomic<bool> has_error{false};
  std::exception_ptr error;  // the first exception of this call, written by the thread that set has_error
  std::uint32_t sequence = 0;
  std::chrono::microseconds spin{0};
  std::vector<std::thread> workers;
};

}  // namespace detail

namespace {

using State = detail::WorkerPoolState;

void RunOne(State& s, WorkerPool::Task task, void* context, int index) noexcept {
  try {
    task(context, index);
  } catch (...) {
    if (!s.has_error.exchange(true, std::memory_order_acq_rel)) s.error = std::current_exception();
  }
}

// Claims and runs indices of the open call until none is left, then adds them to `done` (and wakes the
// caller if they were the last). Used by the workers and by the caller alike.
void Participate(State& s) {
  int claimed = 0;
  int call_count = 0;
  std::uint64_t word = s.work.load(std::memory_order_acquire);
  for (;;) {
    if (IsClosed(word)) break;
    const int count = s.count.load(std::memory_order_relaxed);
    const int index = IndexOf(word);
    if (index >= count) break;  // all claimed (or `count` is already the next call's: then closed anyway)
    const WorkerPool::Task task = s.task.load(std::memory_order_relaxed);
    void* const context = s.context.load(std::memory_order_relaxed);
    // Success means the word was unchanged since it was read, so count, task and context were this call's.
    if (!s.work.compare_exchange_weak(word, word + 1, std::memory_order_acq_rel, std::memory_order_acquire)) {
      continue;
    }
    call_count = count;
    RunOne(s, task, context, index);
    ++claimed;
    word = s.work.load(std::memory_order_acquire);
  }
  if (claimed == 0) return;
  // The call cannot end before this add, so call_count is still its count.
  const int finished = s.done.fetch_add(claimed, std::memory_order_seq_cst) + claimed;
  if (finished == call_count && s.caller_waiting.load(std::memory_order_seq_cst) != 0) FutexWake(s.done, 1);
}

void WaitForCompletion(State& s, int count) {
  if (SpinUntil([&] { return s.done.load(std::memory_order_acquire) == count; }, s.spin)) return;
  for (;;) {
    s.caller_waiting.store(1, std::memory_order_seq_cst);
    const int finished = s.done.load(std::memory_order_seq_cst);
    if (finished == count) break;
    FutexWait(s.done, finished);
  }
  s.caller_waiting.store(0, std::memory_order_relaxed);
}

// Returns once wake_generation differs from `seen` (a new call, or the pool stopping).
void WaitForCall(State& s, int seen) {
  if (SpinUntil([&] { return s.wake_generation.load(std::memory_order_acquire) != seen; }, s.spin)) return;
  for (;;) {
    s.sleepers.fetch_add(1, std::memory_order_seq_cst);
    if (s.wake_generation.load(std::memory_order_seq_cst) == seen) FutexWait(s.wake_generation, seen);
    s.sleepers.fetch_sub(1, std::memory_order_relaxed);
    if (s.wake_generation.load(std::memory_order_acquire) != seen) return;
  }
}

void Stop(State& s) {
  s.stop.store(true, std::memory_order_seq_cst);
  s.wake_generation.fetch_add(1, std::memory_order_seq_cst);
  FutexWake(s.wake_generation, INT_MAX);
  for (std::thread& worker : s.workers) {
    if (worker.joinable()) worker.join();
  }
}

void WorkerLoop(State& s) {
  int seen = 0;  // the constructor's generation: a worker that starts late still joins the first call
  s.started.fetch_add(1, std::memory_order_release);
  for (;;) {
    WaitForCall(s, seen);
    seen = s.wake_generation.load(std::memory_order_acquire);
    if (s.stop.load(std::memory_order_acquire)) return;
    Participate(s);
  }
}

// Clears in_call on every way out of ParallelFor.
struct CallGuard {
  std::atomic<bool>& in_call;
  ~CallGuard() { in_call.store(false, std::memory_order_release); }
};

}  // namespace

WorkerPool::WorkerPool(int num_threads, std::chrono::microseconds spin_before_sleep) : num_threads_(num_threads) {
  if (num_threads < 1 || num_threads > kMaxThreads) {
    throw std::invalid_argument("WorkerPool: num_threads must be in [1, " + std::to_string(kMaxThreads) + "], got " +
                                std::to_string(num_threads));
  }
  if (spin_before_sleep.count() < 0 || spin_before_sleep > kMaxSpinBeforeSleep) {
    throw std::invalid_argument("WorkerPool: spin_before_sleep must be in [0, " +
                                std::to_string(kMaxSpinBeforeSleep.count()) + "] us, got " +
                                std::to_string(spin_before_sleep.count()) + " us");
  }
  state_ = std::make_unique<State>();
  State& s = *state_;
  s.spin = spin_before_sleep;
  s.workers.reserve(static_cast<std::size_t>(num_threads - 1));
  try {
    for (int w = 1; w < num_threads; ++w) s.workers.emplace_back([&s] { WorkerLoop(s); });
  } catch (...) {
    Stop(s);
    throw;
  }
  // Every thread has started (and made its start-up allocations) before the first call.
  while (s.started.load(std::memory_order_acquire) < num_threads - 1) std::this_thread::yield();
}

WorkerPool::~WorkerPool() { Stop(*state_); }

void WorkerPool::ParallelFor(int count, Task task, void* context) {
  if (count < 0)
    throw std::invalid_argument("WorkerPool::ParallelFor: count must be >= 0, got " + std::to_string(count));
  if (task == nullptr) throw std::invalid_argument("WorkerPool::ParallelFor: task is null");
  State& s = *state_;
  if (s.in_call.exchange(true, std::memory_order_acquire)) {
    throw std::logic_error(
        "WorkerPool::ParallelFor: called while another ParallelFor of this pool runs (concurrently from "
        "another thread, or re-entrantly from a task); one call at a time");
  }
  const CallGuard guard{s.in_call};

  if (count <= 1 || num_threads_ == 1) {  // inline, with the same exception semantics
    std::exception_ptr first;
    for (int i = 0; i < count; ++i) {
      try {
        task(context, i);
      } catch (...) {
        if (!first) first = std::current_exception();
      }
    }
    if (first) std::rethrow_exception(first);
    return;
  }

  // Close the work word (no claims while the call is written), write the call, open it, wake the workers.
  s.sequence += 1;
  s.work.exchange(Pack(s.sequence, 0), std::memory_order_acq_rel);
  s.task.store(task, std::memory_order_relaxed);
  s.context.store(context, std::memory_order_relaxed);
  s.count.store(count, std::memory_order_relaxed);
  s.done.store(0, std::memory_order_relaxed);
  s.sequence += 1;
  s.work.store(Pack(s.sequence, 0), std::memory_order_release);
  s.wake_generation.fetch_add(1, std::memory_order_seq_cst);
  if (s.sleepers.load(std::memory_order_seq_cst) > 0)
    FutexWake(s.wake_generation, std::min(count - 1, num_threads_ - 1));

  Participate(s);
  WaitForCompletion(s, count);

  if (s.has_error.load(std::memory_order_acquire)) {
    std::exception_ptr error = std::move(s.error);
    s.error = nullptr;
    s.has_error.store(false, std::memory_order_relaxed);
    std::rethrow_exception(error);
  }
}

}  // namespace idlearn
