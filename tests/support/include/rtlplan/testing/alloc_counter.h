#pragma once
/// @file
/// Counts heap allocations made by the calling thread, for `alloc` tests and
/// the allocations-per-call column of benchmarks (docs/style.md §5).
///
/// Linking `rtlplan::testing` or `rtlplan::alloc_counter` replaces the C
/// allocator's entry points (malloc, calloc, realloc, posix_memalign,
/// aligned_alloc, memalign, valloc) with counting versions over glibc's, and the
/// global operator new/delete with versions that forward to them: Eigen's
/// temporaries, containers and C code are all counted. (Under a sanitizer, which
/// owns malloc, only operator new is counted.)
///
///     AllocationGuard guard;              // starts counting at zero
///     for (...) Step(...);
///     EXPECT_EQ(guard.count(), 0);
///
/// Allocates: never.  Throws: never.

#include <cstdint>
#include <string>
#include <string_view>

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
