// Counting replacements of the allocation functions: the C allocator (malloc,
// calloc, realloc, posix_memalign, aligned_alloc, memalign, valloc, pvalloc,
// interposed over glibc's) and the global operator new/delete, which forward to
// it. Eigen, std::vector and C code all land in the counted functions.
//
// Under AddressSanitizer or ThreadSanitizer, which interpose malloc themselves,
// only operator new is counted.
#include <cstdlib>
#include <cstring>
#include <new>

#include "rtlplan/testing/alloc_counter.h"

namespace {
thread_local std::uint64_t g_allocations = 0;
}  // namespace

namespace rtlplan::testing {
std::uint64_t ThreadAllocationCount() noexcept { return g_allocations; }
}  // namespace rtlplan::testing

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define RTLPLAN_COUNT_IN_NEW 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define RTLPLAN_COUNT_IN_NEW 1
#endif
#endif

#if !defined(RTLPLAN_COUNT_IN_NEW) && defined(__GLIBC__)
// glibc's own entry points, which the interposed functions forward to.
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void* __libc_valloc(std::size_t);
void* __libc_pvalloc(std::size_t);
void __libc_free(void*);

void* malloc(std::size_t size) {
  ++g_allocations;
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  ++g_allocations;
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  ++g_allocations;
  return __libc_realloc(p, size);
}
void* memalign(std::size_t align, std::size_t size) {
  ++g_allocations;
  return __libc_memalign(align, size);
}
void* aligned_alloc(std::size_t align, std::size_t size) {
  ++g_allocations;
  return __libc_memalign(align, size);
}
int posix_memalign(void** out, std::size_t align, std::size_t size) {
  ++g_allocations;
  if (align % sizeof(void*) != 0 || (align & (align - 1)) != 0) return 22;  // EINVAL
  void* p = __libc_memalign(align, size);
  if (p == nullptr && size != 0) return 12;  // ENOMEM
  *out = p;
  return 0;
}
void* valloc(std::size_t size) {
  ++g_allocations;
  return __libc_valloc(size);
}
void* pvalloc(std::size_t size) {
  ++g_allocations;
  return __libc_pvalloc(size);
}
void free(void* p) { __libc_free(p); }
}
#define RTLPLAN_NEW_COUNTS 0
#else
#define RTLPLAN_NEW_COUNTS 1
#endif

namespace {

void* NewAlloc(std::size_t size) {
  if (RTLPLAN_NEW_COUNTS) ++g_allocations;
  if (size == 0) size = 1;
  if (void* p = std::malloc(size)) return p;
  throw std::bad_alloc();
}

void* NewAlignedAlloc(std::size_t size, std::align_val_t align) {
  if (RTLPLAN_NEW_COUNTS) ++g_allocations;
  const std::size_t a = static_cast<std::size_t>(align);
  std::size_t rounded = (size + a - 1) / a * a;
  if (rounded == 0) rounded = a;
  if (void* p = std::aligned_alloc(a, rounded)) return p;
  throw std::bad_alloc();
}

}  // namespace

void* operator new(std::size_t size) { return NewAlloc(size); }
void* operator new[](std::size_t size) { return NewAlloc(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return NewAlloc(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return NewAlloc(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new(std::size_t size, std::align_val_t a) { return NewAlignedAlloc(size, a); }
void* operator new[](std::size_t size, std::align_val_t a) { return NewAlignedAlloc(size, a); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
