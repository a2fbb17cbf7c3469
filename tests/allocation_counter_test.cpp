// The allocation counter itself: it must count each kind of heap allocation (in the plain build, where it
// interposes malloc, and under the sanitizers, where it uses their allocator hooks), or every
// no-allocation test would pass whatever the code does.

#include "tests/allocation_counter.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <thread>

namespace idlearn::testing {
namespace {

void* volatile sink = nullptr;  // keeps the compiler from removing an allocation whose result is unused

// The plain build and AddressSanitizer see every kind. GCC 12's ThreadSanitizer does not call the malloc
// hook for aligned_alloc and posix_memalign, and LeakSanitizer alone not for realloc (see
// docs/build_types.md): there the counter misses those kinds.
#if defined(__SANITIZE_THREAD__)
constexpr int kAlignedCounted = 0;
constexpr int kReallocCounted = 1;
#elif defined(IDLEARN_SANITIZER_ALLOCATOR) && !defined(__SANITIZE_ADDRESS__)
constexpr int kAlignedCounted = 1;
constexpr int kReallocCounted = 0;
#else
constexpr int kAlignedCounted = 1;
constexpr int kReallocCounted = 1;
#endif

TEST(AllocationCounterTest, CountsEachKindOfAllocationOnce) {
  std::int64_t counts[8] = {};
  {
    ScopedAllocationCounter counter;
    counts[0] = counter.count();
    sink = std::malloc(64);
    counts[1] = counter.count();
    sink = std::realloc(sink, 1 << 20);
    counts[2] = counter.count();
    std::free(sink);
    sink = std::calloc(16, 8);
    counts[3] = counter.count();
    std::free(sink);
    sink = std::aligned_alloc(64, 256);
    counts[4] = counter.count();
    std::free(sink);
    void* aligned = nullptr;
    if (posix_memalign(&aligned, 64, 256) == 0) sink = aligned;
    counts[5] = counter.count();
    std::free(aligned);
    auto owned = std::make_unique<double[]>(1000);
    sink = owned.get();
    counts[6] = counter.count();
    owned.reset();
    counts[7] = counter.count();
  }
  std::int64_t expected = 0;
  EXPECT_EQ(counts[0], expected);
  EXPECT_EQ(counts[1], expected += 1) << "malloc";
  EXPECT_EQ(counts[2], expected += kReallocCounted) << "realloc";
  EXPECT_EQ(counts[3], expected += 1) << "calloc";
  EXPECT_EQ(counts[4], expected += kAlignedCounted) << "aligned_alloc";
  EXPECT_EQ(counts[5], expected += kAlignedCounted) << "posix_memalign";
  EXPECT_EQ(counts[6], expected += 1) << "operator new[]";
  EXPECT_EQ(counts[7], expected) << "a deallocation is not an allocation";
}

TEST(AllocationCounterTest, CountsEigenTemporariesAndOtherThreads) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Random(40, 40);
  std::int64_t eigen_count = 0;
  std::int64_t thread_count = 0;
  {
    ScopedAllocationCounter counter;
    const Eigen::MatrixXd product = a * a;  // a heap-allocated result
    sink = const_cast<double*>(product.data());
    eigen_count = counter.count();
    std::thread worker([] { sink = new int(7); });
    worker.join();
    delete static_cast<int*>(sink);
    thread_count = counter.count() - eigen_count;
  }
  EXPECT_GE(eigen_count, 1) << "an Eigen matrix product's result";
  EXPECT_GE(thread_count, 1) << "operator new on another thread";
}

TEST(AllocationCounterTest, CountsNothingOutsideItsScopeOrWithoutAllocations) {
  std::int64_t idle_count = -1;
  {
    ScopedAllocationCounter counter;
    double sum = 0.0;
    for (int i = 0; i < 1000; ++i) sum += 1.0 / (1.0 + i);
    sink = &sum;
    idle_count = counter.count();
  }
  EXPECT_EQ(idle_count, 0);
  sink = std::malloc(32);  // after the scope: not counted by a new counter either
  std::free(sink);
  ScopedAllocationCounter fresh;
  EXPECT_EQ(fresh.count(), 0);
}

}  // namespace
}  // namespace idlearn::testing
