// Heap accounting for the per-file "peak_memory" of --report: every operator new/delete of the
// process goes through here and is counted in the calling thread's account, so with --jobs N
// each file's conversion is measured on its own. The threads of one conversion (--threads,
// curvify/parallel.h) count in the account of the thread that started them.
//
// Large blocks (vertex arrays, GLB buffers) are 2 MB aligned and marked for transparent huge
// pages: first touches then fault once per 2 MB instead of once per 4 KB, which halves the
// wall time of a `--refine none` pass over a 2M-triangle file on a virtual machine.
#include "memory.h"

#include <malloc.h>
#include <sys/mman.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "curvify/parallel.h"

namespace {

struct Account {
  std::atomic<long long> current{0}, peak{0};
  void add(long long bytes) {
    const long long now = current.fetch_add(bytes, std::memory_order_relaxed) + bytes;
    long long seen = peak.load(std::memory_order_relaxed);
    while (now > seen && !peak.compare_exchange_weak(seen, now, std::memory_order_relaxed)) {
    }
  }
};

thread_local Account t_own;
thread_local Account* t_account = nullptr;  // t_own unless a conversion's thread adopted one

Account& account() {
  if (!t_account) t_account = &t_own;
  return *t_account;
}

void* capture_account() {
  return &account();
}
void adopt_account(void* a) {
  t_account = static_cast<Account*>(a);
}

// Installed before main, so that every parallel_for of the process shares accounts.
const bool g_hooks_set = [] {
  curvify::set_thread_context_hooks({capture_account, adopt_account});
  return true;
}();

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
  account().add((long long)malloc_usable_size(p));
  return p;
}

void release(void* p) noexcept {
  if (!p) return;
  account().current.fetch_sub((long long)malloc_usable_size(p), std::memory_order_relaxed);
  std::free(p);
}

}  // namespace

namespace curvify::tool {

void reset_thread_peak() {
  account().peak.store(account().current.load());
}
std::size_t thread_peak_since_reset(long long baseline) {
  const long long peak = account().peak.load();
  return peak > baseline ? std::size_t(peak - baseline) : 0;
}
long long thread_current() {
  return account().current.load();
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
