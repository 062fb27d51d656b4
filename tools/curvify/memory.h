// Heap accounting per thread (memory.cpp replaces the global operator new/delete); the threads
// of one conversion count in the account of the thread that started them.
#pragma once

#include <cstddef>

namespace curvify::tool {

// Heap bytes currently allocated by this thread (minus those it freed).
long long thread_current();
// Starts a new peak measurement on this thread.
void reset_thread_peak();
// The highest thread_current() since reset_thread_peak(), minus `baseline`.
std::size_t thread_peak_since_reset(long long baseline);

}  // namespace curvify::tool
