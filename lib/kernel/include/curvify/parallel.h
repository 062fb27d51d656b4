// Threads inside one conversion (ConvertOptions::threads, the tool's --threads), with results
// that do not depend on the thread count: tasks write disjoint outputs, callers combine
// per-task results in task order, and the error that escapes is the lowest-numbered task's.
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

namespace curvify {

// The thread count `requested` stands for: 0 is every core (at least 1).
unsigned resolve_threads(unsigned requested);

// Runs task(i) for every i in [0, count) on up to `threads` threads, the calling thread among
// them, and returns when all are done. Tasks start in index order; once one throws, no new one
// starts and the exception of the lowest index that threw is rethrown, which is the exception
// a loop on one thread would have thrown. A call made inside a task runs on its thread alone
// (no threads inside threads).
void parallel_for(unsigned threads, std::size_t count,
                  const std::function<void(std::size_t)>& task);

// body(begin, end) over [0, n) in pieces of `grain` elements (the last one shorter), through
// parallel_for: piece k is [k grain, min(n, (k + 1) grain)) for every thread count.
void parallel_ranges(unsigned threads, std::size_t n, std::size_t grain,
                     const std::function<void(std::size_t, std::size_t)>& body);

// A reduction over [0, n) in pieces of `grain`: each piece folds its elements, fold(value, i),
// into a value that starts as `init`; the pieces' values are then combined in piece order,
// combine(result, piece value), so the result is the same for every thread count.
template <typename T, typename Fold, typename Combine>
T parallel_reduce(unsigned threads, std::size_t n, std::size_t grain, const T& init, Fold fold,
                  Combine combine) {
  grain = grain > 0 ? grain : 1;
  std::vector<T> pieces((n + grain - 1) / grain, init);
  parallel_ranges(threads, n, grain, [&](std::size_t begin, std::size_t end) {
    T value = init;
    for (std::size_t i = begin; i < end; ++i) fold(value, i);
    pieces[begin / grain] = std::move(value);
  });
  T result = init;
  for (const T& value : pieces) combine(result, value);
  return result;
}

// Hooks for per-thread state that workers must share with the thread that started them (the
// curvify tool counts heap memory per file, on the converting thread): capture() runs on the
// calling thread of parallel_for, adopt(its value) on each worker before its first task.
struct ThreadContextHooks {
  void* (*capture)() = nullptr;
  void (*adopt)(void*) = nullptr;
};
void set_thread_context_hooks(ThreadContextHooks hooks);

}  // namespace curvify
