// SIGINT, SIGTERM and SIGHUP for the curvify tool (docs/cli.md, "Signals"). No code runs in a
// signal handler: the signals are blocked in every thread and one watcher thread takes them with
// sigwait, so what it does on a signal (printing, writing the report) is ordinary code.
#pragma once

#include <functional>

namespace curvify::tool {

// Blocks SIGINT, SIGTERM and SIGHUP in the calling thread and in the threads it creates afterwards.
// Call it first in main, before any thread exists; until a StopWatcher runs, the signals wait.
void block_stop_signals();

// Takes SIGINT/SIGTERM/SIGHUP on its own thread while it lives: the first signal calls
// on_first(signo), every later one on_again(signo) (which may end the process). Both run on the
// watcher thread, one at a time; after the destructor neither runs again (later signals are
// ignored).
class StopWatcher {
 public:
  StopWatcher(std::function<void(int)> on_first, std::function<void(int)> on_again);
  ~StopWatcher();
  StopWatcher(const StopWatcher&) = delete;
  StopWatcher& operator=(const StopWatcher&) = delete;
};

// "SIGINT", "SIGTERM", "SIGHUP".
const char* stop_signal_name(int signo);

}  // namespace curvify::tool
