// Every form of the global operator new is counted once and its delete frees it; sanitizer builds
// replace nothing and count nothing.
#include "testing/allocation_counter.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <new>
#include <vector>

namespace pushgrasp::testing {
namespace {

struct alignas(64) Wide {
  double v[8];
};

// Keeps the compiler from eliding a new/delete pair (allowed for new-expressions).
template <typename T>
T* Escape(T* p) {
  asm volatile("" : : "g"(p) : "memory");
  return p;
}

// The count of allocations `f` makes.
template <typename F>
long Count(F f) {
  const long before = AllocationCount();
  f();
  return AllocationCount() - before;
}

TEST(AllocationCounterTest, CountsEveryFormOnce) {
  if (!AllocationCountingAvailable()) {
    GTEST_SKIP() << "allocation counting unavailable under sanitizers (their allocator stays)";
  }
  EXPECT_EQ(Count([] { delete Escape(new int(1)); }), 1);
  EXPECT_EQ(Count([] { delete[] Escape(new int[10]); }), 1);
  EXPECT_EQ(Count([] { delete Escape(new (std::nothrow) int(1)); }), 1);
  EXPECT_EQ(Count([] { delete[] Escape(new (std::nothrow) int[10]); }), 1);
  EXPECT_EQ(Count([] {
              Wide* w = Escape(new Wide);
              EXPECT_EQ(reinterpret_cast<std::uintptr_t>(w) % 64, 0u);
              delete w;
            }),
            1);
  EXPECT_EQ(Count([] {
              Wide* w = Escape(new Wide[3]);
              EXPECT_EQ(reinterpret_cast<std::uintptr_t>(w) % 64, 0u);
              delete[] w;
            }),
            1);
  EXPECT_EQ(Count([] { delete Escape(new (std::nothrow) Wide); }), 1);
  EXPECT_EQ(Count([] { delete[] Escape(new (std::nothrow) Wide[2]); }), 1);
  // A vector of 100 ints: the vector object and its buffer.
  EXPECT_EQ(Count([] { delete Escape(new std::vector<int>(100)); }), 2);
}

TEST(AllocationCounterTest, ZeroSizedAllocationsAreDistinct) {
  if (!AllocationCountingAvailable()) {
    GTEST_SKIP() << "allocation counting unavailable under sanitizers (their allocator stays)";
  }
  void* a = ::operator new(0);
  void* b = ::operator new(0);
  EXPECT_NE(a, b);
  ::operator delete(a);
  ::operator delete(b);
  void* c = ::operator new (0, std::align_val_t{128});
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(c) % 128, 0u);
  ::operator delete (c, std::align_val_t{128});
}

TEST(AllocationCounterTest, SanitizerBuildsCountNothing) {
  if (AllocationCountingAvailable()) GTEST_SKIP() << "counting is available in this build";
  EXPECT_EQ(Count([] { delete Escape(new std::vector<int>(100)); }), 0);
  EXPECT_EQ(AllocationCount(), 0);
}

}  // namespace
}  // namespace pushgrasp::testing
