#pragma once
/// @file
/// The stack the calling thread has left, from the bounds the system gave that thread
/// (pthread_getattr_np: a thread's own size, the main thread's from its rlimit, so
/// `ulimit -s 512` and a Python thread made after `threading.stack_size(512 * 1024)` are
/// both seen as they are). Readers that recurse on what they read (the formula parser, the
/// HOA label parser) derive their nesting limits from it, so that no input nests deeper
/// than the stack can take; the recursive passes over formulas check it as a last line.
///
/// Allocates: nothing.  Throws: StackGuard only, std::length_error.
#include <cstddef>

namespace rtlplan {

/// Bytes between the caller's frame and the end of this thread's stack (0 when the
/// bounds are unknown: then callers fall back to their fixed limits, see kStackUnknown).
std::size_t StackLeft() noexcept;

/// What StackLeft() reports when the system does not say where the stack ends.
inline constexpr std::size_t kStackUnknown = ~std::size_t{0};

/// Stack one level of a recursive pass over a formula may use, at most, in this build (an
/// address-sanitized build's frames are several times larger).
#if defined(__SANITIZE_ADDRESS__)
inline constexpr std::size_t kStackPerLevel = 8192;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr std::size_t kStackPerLevel = 8192;
#else
inline constexpr std::size_t kStackPerLevel = 2048;
#endif
#else
inline constexpr std::size_t kStackPerLevel = 2048;
#endif

/// Stack kept free for what runs after the deepest level (rendering, the caller's frames).
inline constexpr std::size_t kStackReserve = std::size_t{64} << 10;

/// How many levels of nesting the stack left to this thread takes, at most `limit`: each
/// level kStackPerLevel, after kStackReserve.
int NestingLimitForStack(int limit) noexcept;

/// Throws std::length_error("<what>: nested too deeply for the stack left to this thread
/// (... KB)") when fewer than kStackReserve / 2 bytes are left: the last line of defence
/// of a recursive pass.
void StackGuard(const char* what);

}  // namespace rtlplan
