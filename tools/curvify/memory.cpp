// Heap accounting for the per-file "peak_memory" of --report: every operator new/delete of the
// process goes through here and is counted on the calling thread, so with --jobs N each file's
// conversion (which runs on one thread) is measured on its own.
//
// Large blocks (vertex arrays, GLB buffers) are 2 MB aligned and marked for transparent huge
// pages: first touches then fault once per 2 MB instead of once per 4 KB, which halves the
// wall time of a `--refine none` pass over a 2M-triangle file on a virtual machine.
#include "memory.h"

#include <malloc.h>
#include <sys/mman.h>

#include <cstdlib>
#include <new>

namespace {

thread_local long long t_current = 0;
thread_local long long t_peak = 0;

constexpr std::size_t kHuge = std::size_t(2) << 20;

void* allocate(std::size_t size, std::size_t alignment, bool nothrow) {
  if (size == 0) size = 1;
  void* p;
  if (size >= kHuge && alignment <= kHuge) {
    const std::size_t rounded = (size + kHuge - 1) / kHuge * kHuge;
    p = std::aligned_alloc(kHuge, rounded);
#ifdef MADV_HUGEPAGE
    if (p) madvise(p, rounded, MADV_HUGEPAGE);
#endif
  } else {
    p = alignment > alignof(std::max_align_t)
            ? std::aligned_alloc(alignment, (size + alignment - 1) / alignment * alignment)
            : std::malloc(size);
  }
  if (!p) {
    if (nothrow) return nullptr;
    throw std::bad_alloc();
  }
  t_current += (long long)malloc_usable_size(p);
  if (t_current > t_peak) t_peak = t_current;
  return p;
}

void release(void* p) noexcept {
  if (!p) return;
  t_current -= (long long)malloc_usable_size(p);
  std::free(p);
}

}  // namespace

namespace curvify::tool {

void reset_thread_peak() {
  t_peak = t_current;
}
std::size_t thread_peak_since_reset(long long baseline) {
  return t_peak > baseline ? std::size_t(t_peak - baseline) : 0;
}
long long thread_current() {
  return t_current;
}

}  // namespace curvify::tool

void* operator new(std::size_t n) {
  return allocate(n, 0, false);
}
void* operator new[](std::size_t n) {
  return allocate(n, 0, false);
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  return allocate(n, 0, true);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  return allocate(n, 0, true);
}
void* operator new(std::size_t n, std::align_val_t a) {
  return allocate(n, std::size_t(a), false);
}
void* operator new[](std::size_t n, std::align_val_t a) {
  return allocate(n, std::size_t(a), false);
}
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return allocate(n, std::size_t(a), true);
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return allocate(n, std::size_t(a), true);
}
void operator delete(void* p) noexcept {
  release(p);
}
void operator delete[](void* p) noexcept {
  release(p);
}
void operator delete(void* p, std::size_t) noexcept {
  release(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  release(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  release(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  release(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  release(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  release(p);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  release(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  release(p);
}
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  release(p);
}
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  release(p);
}
