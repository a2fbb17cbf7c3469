#pragma once
/// @file
/// The tests' name for the program's heap-allocation counter (diagrams/cli/heap_allocation_counter.h, which
/// idlearn_tests compiles in as the idlearn program does): every heap allocation by any thread while a
/// ScopedAllocationCounter is alive, also under AddressSanitizer, ThreadSanitizer and LeakSanitizer.

#include "diagrams/cli/heap_allocation_counter.h"

namespace idlearn::testing {

/// Counts heap allocations between construction and count(). Not nestable.
using ScopedAllocationCounter = ::idlearn::HeapAllocationCounter;

}  // namespace idlearn::testing
