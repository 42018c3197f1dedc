#pragma once
/// @file
/// Helpers for rtlplan's tests (docs/style.md §5).
///
/// - Property tests take their case count from `RTLPLAN_PROPERTY_N` and their
///   seed from `RTLPLAN_SEED`; `PropertyRun` prints the seed that reproduces a
///   failing case.
/// - Golden tests compare output with a checked-in file; running the suite with
///   `RTLPLAN_UPDATE_GOLDEN=1` rewrites the files instead (review the diff).

#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
#include <string_view>

#include "rtlplan/testing/alloc_counter.h"

namespace rtlplan::testing {

/// The repository's root (from RTLPLAN_SOURCE_DIR, else the configure-time path).
std::filesystem::path SourceDir();

/// Whether this build runs under AddressSanitizer (the dev preset): its closed loops run
/// about 30 times slower than the release build's, which runs the full counts.
constexpr bool kSanitized =
#if defined(__SANITIZE_ADDRESS__)
    true;
#else
    false;
#endif

/// Number of property cases: RTLPLAN_PROPERTY_N if set, else `default_count`, or
/// `sanitized_count` in a sanitized build when one is given (>= 0).
int PropertyCount(int default_count, int sanitized_count = -1);

/// Base seed for property tests: RTLPLAN_SEED if set, else 20240701.
std::uint64_t PropertySeed();

/// One seeded property run. Case i uses seed `base + i`; `Reproduce(i)` is the
/// text to print with a failure, e.g. "RTLPLAN_SEED=20240731 RTLPLAN_PROPERTY_N=1".
class PropertyRun {
 public:
  /// `sanitized_count` (>= 0): the count a sanitized build runs instead of the default.
  explicit PropertyRun(int default_count, int sanitized_count = -1)
      : count_(PropertyCount(default_count, sanitized_count)), seed_(PropertySeed()) {}
  int count() const noexcept { return count_; }
  std::uint64_t case_seed(int i) const noexcept { return seed_ + static_cast<std::uint64_t>(i); }
  std::mt19937_64 rng(int i) const { return std::mt19937_64(case_seed(i)); }
  std::string Reproduce(int i) const;

 private:
  int count_;
  std::uint64_t seed_;
};

/// Runs `f` and expects it to throw `E` with `fragment` in its message (docs/style.md §5:
/// check the message, not only that something was thrown).
#define RTLPLAN_EXPECT_THROW_MESSAGE(statement, E, fragment)                      \
  do {                                                                            \
    try {                                                                         \
      statement;                                                                  \
      ADD_FAILURE() << "expected " #E " from: " #statement;                       \
    } catch (const E& rtlplan_e_) {                                               \
      EXPECT_NE(std::string(rtlplan_e_.what()).find(fragment), std::string::npos) \
          << "the message of " #statement " was: " << rtlplan_e_.what();          \
    }                                                                             \
  } while (false)

/// Reads a whole file; fails the current test (and returns "") when it cannot.
std::string ReadFile(const std::filesystem::path& path);

/// Compares `actual` with the golden file `path` (relative to SourceDir()),
/// or rewrites the file when RTLPLAN_UPDATE_GOLDEN=1. Reports a diff-like
/// first difference on mismatch.
void ExpectMatchesGolden(const std::filesystem::path& path, std::string_view actual);

}  // namespace rtlplan::testing
