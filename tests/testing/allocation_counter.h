#pragma once
// Counts the heap allocations of a whole executable (`pushgrasp bench`, allocation_test): linking
// pushgrasp::allocation_counter replaces every form of the global operator new and delete (plain,
// array, nothrow, aligned, sized) with counting ones over malloc/free.
//
// Under AddressSanitizer (or another sanitizer with its own allocator) nothing is replaced: the
// sanitizer's operators stay in place, so it still checks every allocation and its matching
// deallocation (a partial replacement made libraries that pair new and delete of other forms, as
// OSMesa's LLVM does, look like alloc-dealloc mismatches). Counting is then unavailable.

namespace pushgrasp::testing {

/// False in sanitizer builds, where AllocationCount() stays 0.
bool AllocationCountingAvailable();

/// Global operator new calls (any form) of this process so far.
long AllocationCount();

}  // namespace pushgrasp::testing
