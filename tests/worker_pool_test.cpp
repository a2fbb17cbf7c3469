// WorkerPool: every index runs exactly once, over many calls; exceptions reach the caller; ParallelFor
// allocates nothing; an idle pool stops at once.

#include "blocks/framework/worker_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <thread>
#include <tuple>
#include <vector>

#include "tests/allocation_counter.h"
#include "tests/error_message_assertions.h"

namespace idlearn {
namespace {

using std::chrono::microseconds;
using std::chrono::milliseconds;

std::unique_ptr<std::atomic<int>[]> ZeroCounters(int count) {
  std::unique_ptr<std::atomic<int>[]> counters(new std::atomic<int>[static_cast<std::size_t>(count) + 1]);
  for (int i = 0; i <= count; ++i) counters[i].store(0);
  return counters;
}

TEST(WorkerPoolTest, ConstructorRefusesThreadCountsOutsideTheRange) {
  EXPECT_THROWS_MESSAGE(WorkerPool pool(0), std::invalid_argument, "num_threads", "[1, 64]", "got 0");
  EXPECT_THROWS_MESSAGE(WorkerPool pool(65), std::invalid_argument, "num_threads", "[1, 64]", "got 65");
  EXPECT_THROWS_MESSAGE(WorkerPool pool(-3), std::invalid_argument, "num_threads", "got -3");
  EXPECT_THROWS_MESSAGE(WorkerPool pool(2, microseconds(-1)), std::invalid_argument, "spin_before_sleep",
                        "[0, 1000000] us");
  EXPECT_THROWS_MESSAGE(WorkerPool pool(2, microseconds(1000001)), std::invalid_argument, "spin_before_sleep");
  const WorkerPool pool(3);
  EXPECT_EQ(pool.num_threads(), 3);
}

TEST(WorkerPoolTest, ParallelForRefusesNegativeCountsAndNullTasks) {
  WorkerPool pool(2);
  EXPECT_THROWS_MESSAGE(pool.ParallelFor(-1, [](int) {}), std::invalid_argument, "count", ">= 0", "got -1");
  EXPECT_THROWS_MESSAGE(pool.ParallelFor(3, nullptr, nullptr), std::invalid_argument, "task is null");
  int runs = 0;
  pool.ParallelFor(1, [&](int) { ++runs; });  // still usable
  EXPECT_EQ(runs, 1);
}

class WorkerPoolCountsTest : public ::testing::TestWithParam<std::tuple<int, int>> {};

TEST_P(WorkerPoolCountsTest, EveryIndexRunsExactlyOnce) {
  const auto [threads, count] = GetParam();
  WorkerPool pool(threads);
  for (int call = 0; call < 3; ++call) {
    const auto runs = ZeroCounters(count);
    pool.ParallelFor(count, [&](int i) { runs[i].fetch_add(1); });
    for (int i = 0; i < count; ++i) ASSERT_EQ(runs[i].load(), 1) << "index " << i << " of call " << call;
    EXPECT_EQ(runs[count].load(), 0);  // nothing beyond the range
  }
}

INSTANTIATE_TEST_SUITE_P(WorkerPool, WorkerPoolCountsTest,
                         ::testing::Combine(::testing::Values(1, 2, 4), ::testing::Values(0, 1, 7, 1000)),
                         [](const ::testing::TestParamInfo<std::tuple<int, int>>& info) {
                           return std::to_string(std::get<0>(info.param)) + "_threads_" +
                                  std::to_string(std::get<1>(info.param)) + "_indices";
                         });

TEST(WorkerPoolTest, TasksRunConcurrentlyOnDifferentThreads) {
  // Each of the two tasks waits for the other to start: only two threads running at once finish this.
  WorkerPool pool(2);
  std::atomic<int> started{0};
  std::atomic<bool> timed_out{false};
  std::thread::id ids[2];
  pool.ParallelFor(2, [&](int i) {
    ids[i] = std::this_thread::get_id();
    started.fetch_add(1);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (started.load() < 2) {
      if (std::chrono::steady_clock::now() > deadline) {
        timed_out = true;
        return;
      }
    }
  });
  EXPECT_FALSE(timed_out.load());
  EXPECT_NE(ids[0], ids[1]);
}

// Many small calls, plain (non-atomic) counters: each index's counter is written by whichever thread ran it,
// so the pool's hand-over between calls must order those writes (ThreadSanitizer checks that too).
void ExpectRepeatedCallsExact(WorkerPool& pool, int calls) {
  constexpr int kMaxCount = 9;
  std::int64_t runs[kMaxCount] = {};
  std::int64_t expected[kMaxCount] = {};
  for (int call = 0; call < calls; ++call) {
    const int count = 2 + call % (kMaxCount - 1);  // 2 .. 9 indices
    pool.ParallelFor(count, [&](int i) { runs[i] += 1; });
    for (int i = 0; i < count; ++i) expected[i] += 1;
  }
  for (int i = 0; i < kMaxCount; ++i) EXPECT_EQ(runs[i], expected[i]) << "index " << i;
}

TEST(WorkerPoolTest, RepeatedSmallCallsNeverLoseOrDuplicateWork) {
  for (int threads : {2, 4}) {
    SCOPED_TRACE(threads);
    WorkerPool pool(threads);
    ExpectRepeatedCallsExact(pool, 100000);
  }
}

TEST(WorkerPoolTest, RepeatedCallsWithSleepingWorkersNeverLoseOrDuplicateWork) {
  // No spinning: every call wakes the workers from the futex and the caller sleeps for the last task.
  for (int threads : {2, 4}) {
    SCOPED_TRACE(threads);
    WorkerPool pool(threads, microseconds(0));
    ExpectRepeatedCallsExact(pool, 20000);
  }
}

TEST(WorkerPoolTest, ExceptionOfATaskIsRethrownInTheCallerAndThePoolStaysUsable) {
  for (int threads : {1, 2, 4}) {
    SCOPED_TRACE(threads);
    WorkerPool pool(threads);
    for (int call = 0; call < 20; ++call) {
      const auto runs = ZeroCounters(7);
      EXPECT_THROWS_MESSAGE(pool.ParallelFor(7,
                                             [&](int i) {
                                               runs[i].fetch_add(1);
                                               if (i == 3) throw std::runtime_error("joint 3 failed");
                                             }),
                            std::runtime_error, "joint 3 failed");
      for (int i = 0; i < 7; ++i) EXPECT_EQ(runs[i].load(), 1) << "index " << i;  // the others still ran
    }
    // Several tasks throw: exactly one of their exceptions arrives.
    EXPECT_THROW(pool.ParallelFor(50, [](int i) { throw std::out_of_range(std::to_string(i)); }), std::out_of_range);
    const auto runs = ZeroCounters(7);
    pool.ParallelFor(7, [&](int i) { runs[i].fetch_add(1); });
    for (int i = 0; i < 7; ++i) EXPECT_EQ(runs[i].load(), 1) << "index " << i;
  }
}

TEST(WorkerPoolTest, ReentrantCallFromATaskIsALogicError) {
  for (int threads : {1, 2}) {
    SCOPED_TRACE(threads);
    WorkerPool pool(threads);
    EXPECT_THROWS_MESSAGE(pool.ParallelFor(4, [&](int) { pool.ParallelFor(2, [](int) {}); }), std::logic_error,
                          "re-entrantly");
    int runs = 0;
    pool.ParallelFor(1, [&](int) { ++runs; });
    EXPECT_EQ(runs, 1);
  }
}

TEST(WorkerPoolTest, AcceptsFunctionPointersAndConstAndTemporaryCallables) {
  WorkerPool pool(2);
  std::atomic<int> sum{0};
  pool.ParallelFor(
      5, [](void* context, int i) { static_cast<std::atomic<int>*>(context)->fetch_add(i); }, &sum);
  EXPECT_EQ(sum.load(), 0 + 1 + 2 + 3 + 4);
  const auto add_ten = [&](int) { sum.fetch_add(10); };
  pool.ParallelFor(3, add_ten);
  EXPECT_EQ(sum.load(), 10 + 30);
  pool.ParallelFor(2, [&](int) { sum.fetch_add(100); });
  EXPECT_EQ(sum.load(), 10 + 30 + 200);
}

TEST(WorkerPoolTest, ParallelForDoesNotAllocateAfterTheFirstCall) {
  for (int spin_us : {50, 0}) {
    for (int threads : {1, 2, 4}) {
      SCOPED_TRACE(::testing::Message() << threads << " threads, spin " << spin_us << " us");
      WorkerPool pool(threads, microseconds(spin_us));
      double values[7] = {};
      auto task = [&](int i) { values[i] = values[i] * 0.5 + i; };
      pool.ParallelFor(7, task);
      std::int64_t allocations = 0;
      {
        idlearn::testing::ScopedAllocationCounter counter;
        for (int call = 0; call < 2000; ++call) pool.ParallelFor(7, task);
        allocations = counter.count();
      }
      EXPECT_EQ(allocations, 0) << "heap allocations in 2000 ParallelFor calls";
      EXPECT_DOUBLE_EQ(values[6], 12.0);  // the fixed point of v = v / 2 + 6
    }
  }
}

double DestroySeconds(std::unique_ptr<WorkerPool> pool) {
  const auto start = std::chrono::steady_clock::now();
  pool.reset();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

TEST(WorkerPoolTest, DestructionWhileIdleIsPrompt) {
  // Workers asleep on the futex.
  auto sleeping = std::make_unique<WorkerPool>(4, microseconds(0));
  sleeping->ParallelFor(8, [](int) {});
  std::this_thread::sleep_for(milliseconds(20));
  EXPECT_LT(DestroySeconds(std::move(sleeping)), 0.2);
  // Workers in the middle of a 1 s spin: the destructor ends it.
  auto spinning = std::make_unique<WorkerPool>(2, microseconds(1000000));
  spinning->ParallelFor(8, [](int) {});
  EXPECT_LT(DestroySeconds(std::move(spinning)), 0.2);
  // Never used (workers perhaps not yet started).
  EXPECT_LT(DestroySeconds(std::make_unique<WorkerPool>(4)), 0.2);
}

}  // namespace
}  // namespace idlearn
