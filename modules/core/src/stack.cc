#include "rtlplan/core/stack.h"

#include <pthread.h>

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace rtlplan {
namespace {

// The lowest address of this thread's stack, found once per thread (0: unknown).
std::uintptr_t StackLow() noexcept {
  thread_local std::uintptr_t low = [] {
    pthread_attr_t attr;
    if (pthread_getattr_np(pthread_self(), &attr) != 0) return std::uintptr_t{0};
    void* addr = nullptr;
    std::size_t size = 0;
    const int got = pthread_attr_getstack(&attr, &addr, &size);
    pthread_attr_destroy(&attr);
    return got == 0 ? reinterpret_cast<std::uintptr_t>(addr) : std::uintptr_t{0};
  }();
  return low;
}

}  // namespace

std::size_t StackLeft() noexcept {
  const std::uintptr_t low = StackLow();
  if (low == 0) return kStackUnknown;
  // The frame's address, not a local's: a sanitizer may keep locals off the stack.
  const auto here = reinterpret_cast<std::uintptr_t>(__builtin_frame_address(0));
  return here > low ? here - low : 0;
}

int NestingLimitForStack(int limit) noexcept {
  const std::size_t left = StackLeft();
  if (left == kStackUnknown) return limit;
  if (left <= kStackReserve) return 0;
  const std::size_t levels = (left - kStackReserve) / kStackPerLevel;
  return static_cast<int>(std::min<std::size_t>(levels, static_cast<std::size_t>(limit)));
}

void StackGuard(const char* what) {
  const std::size_t left = StackLeft();
  if (left == kStackUnknown || left >= kStackReserve / 2) return;
  throw std::length_error(std::string(what) +
                          ": nested too deeply for the stack left to this thread (" +
                          std::to_string(left >> 10) + " KB)");
}

}  // namespace rtlplan
