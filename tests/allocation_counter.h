#pragma once
/// @file
/// Counts every heap allocation (malloc, calloc, realloc, aligned allocations and thus operator new) made
/// by any thread of the test binary while a ScopedAllocationCounter is alive, also under AddressSanitizer,
/// ThreadSanitizer and LeakSanitizer (through their allocator hooks; see allocation_counter.cpp).

#include <cstdint>

namespace idlearn::testing {

/// Counts heap allocations between construction and count(). Not nestable.
class ScopedAllocationCounter {
 public:
  ScopedAllocationCounter();
  ~ScopedAllocationCounter();
  ScopedAllocationCounter(const ScopedAllocationCounter&) = delete;
  ScopedAllocationCounter& operator=(const ScopedAllocationCounter&) = delete;
  /// Allocations made so far inside this scope.
  std::int64_t count() const;
};

}  // namespace idlearn::testing
