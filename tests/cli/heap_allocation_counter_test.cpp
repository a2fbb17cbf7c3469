// The application's heap-allocation counter (used by `idlearn bench-tick`).

#include "diagrams/cli/heap_allocation_counter.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <memory>
#include <vector>

namespace idlearn {
namespace {

void* volatile sink = nullptr;  // keeps the compiler from eliding the allocations below

TEST(HeapAllocationCounterTest, CountsMallocAndNewInsideTheScopeOnly) {
  auto before = std::make_unique<int>(1);  // outside any scope: not counted
  sink = before.get();
  std::int64_t counted = 0;
  {
    HeapAllocationCounter counter;
    EXPECT_EQ(counter.count(), 0);
    void* block = std::malloc(64);
    sink = block;
    auto object = std::make_unique<double>(2.0);
    sink = object.get();
    std::vector<int> values(100);
    sink = values.data();
    counted = counter.count();
    std::free(block);
  }
  EXPECT_EQ(counted, 3);
  HeapAllocationCounter again;  // a new scope starts from zero
  EXPECT_EQ(again.count(), 0);
}

TEST(HeapAllocationCounterTest, AllocationFreeCodeCountsZero) {
  std::vector<double> buffer(1000);
  HeapAllocationCounter counter;
  for (int i = 0; i < 1000; ++i) buffer[i] = 0.5 * i;
  EXPECT_EQ(counter.count(), 0);
}

}  // namespace
}  // namespace idlearn
