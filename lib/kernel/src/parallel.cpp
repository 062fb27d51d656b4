#include "curvify/parallel.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

namespace curvify {

namespace {

ThreadContextHooks g_hooks;
thread_local bool t_in_task = false;

}  // namespace

unsigned resolve_threads(unsigned requested) {
  if (requested > 0) return requested;
  return std::max(1u, std::thread::hardware_concurrency());
}

void set_thread_context_hooks(ThreadContextHooks hooks) {
  g_hooks = hooks;
}

void parallel_for(unsigned threads, std::size_t count,
                  const std::function<void(std::size_t)>& task) {
  const std::size_t workers = std::min<std::size_t>(resolve_threads(threads), count);
  if (workers <= 1 || t_in_task) {
    for (std::size_t i = 0; i < count; ++i) task(i);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex lock;
  std::size_t failed_index = count;
  std::exception_ptr error;
  auto work = [&] {
    t_in_task = true;
    for (;;) {
      if (failed.load(std::memory_order_relaxed)) break;
      const std::size_t i = next.fetch_add(1);
      if (i >= count) break;
      try {
        task(i);
      } catch (...) {
        const std::lock_guard<std::mutex> guard(lock);
        if (i < failed_index) failed_index = i, error = std::current_exception();
        failed = true;
      }
    }
    t_in_task = false;
  };
  void* context = g_hooks.capture ? g_hooks.capture() : nullptr;
  std::vector<std::thread> pool;
  pool.reserve(workers - 1);
  try {
    for (std::size_t t = 1; t < workers; ++t)
      pool.emplace_back([&] {
        if (g_hooks.adopt) g_hooks.adopt(context);
        work();
      });
  } catch (const std::system_error&) {
    // No more threads to be had (a process or user limit): the ones started, and this one, do
    // all the tasks.
  }
  work();
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

void parallel_ranges(unsigned threads, std::size_t n, std::size_t grain,
                     const std::function<void(std::size_t, std::size_t)>& body) {
  grain = std::max<std::size_t>(grain, 1);
  const std::size_t pieces = (n + grain - 1) / grain;
  parallel_for(threads, pieces,
               [&](std::size_t k) { body(k * grain, std::min(n, (k + 1) * grain)); });
}

}  // namespace curvify
