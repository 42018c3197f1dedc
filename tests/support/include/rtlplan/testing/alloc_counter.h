#pragma once
/// @file
/// Counts heap allocations made by the calling thread, for `alloc` tests and
/// the allocations-per-call column of benchmarks (STYLE §7).
///
/// Linking `rtlplan::testing` or `rtlplan::alloc_counter` replaces the global
/// operator new/delete with counting versions that forward to malloc/free.
///
///     AllocationGuard guard;              // starts counting at zero
///     for (...) Step(...);
///     EXPECT_EQ(guard.count(), 0);
///
/// Allocates: never.  Throws: never.

#include <cstdint>

namespace rtlplan::testing {

/// Allocations made so far by this thread (monotonic).
std::uint64_t ThreadAllocationCount() noexcept;

/// Counts the allocations this thread makes during the guard's lifetime.
class AllocationGuard {
 public:
  AllocationGuard() noexcept : start_(ThreadAllocationCount()) {}
  std::uint64_t count() const noexcept { return ThreadAllocationCount() - start_; }

 private:
  std::uint64_t start_;
};

}  // namespace rtlplan::testing
