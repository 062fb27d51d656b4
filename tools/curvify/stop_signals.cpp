#include "stop_signals.h"

#include <pthread.h>
#include <signal.h>

#include <mutex>
#include <thread>

namespace curvify::tool {

namespace {

sigset_t stop_set() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGHUP);  // the terminal of an interactive run went away
  return set;
}

// Shared with the detached watcher thread, which outlives the StopWatcher: never destroyed.
struct Watch {
  std::mutex mutex;
  std::function<void(int)> on_first, on_again;
  bool active = false, signalled = false;
};
Watch& watch() {
  static auto* w = new Watch;
  return *w;
}

void take_signals() {
  const sigset_t set = stop_set();
  for (;;) {
    int signo = 0;
    if (sigwait(&set, &signo) != 0) continue;
    Watch& w = watch();
    std::lock_guard lock(w.mutex);
    if (!w.active) continue;
    const bool first = !w.signalled;
    w.signalled = true;
    (first ? w.on_first : w.on_again)(signo);
  }
}

}  // namespace

void block_stop_signals() {
  const sigset_t set = stop_set();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

StopWatcher::StopWatcher(std::function<void(int)> on_first, std::function<void(int)> on_again) {
  Watch& w = watch();
  static std::once_flag started;
  {
    std::lock_guard lock(w.mutex);
    w.on_first = std::move(on_first);
    w.on_again = std::move(on_again);
    w.active = true;
    w.signalled = false;
  }
  std::call_once(started, [] { std::thread(take_signals).detach(); });
}

StopWatcher::~StopWatcher() {
  Watch& w = watch();
  std::lock_guard lock(w.mutex);
  w.active = false;
  w.on_first = w.on_again = nullptr;
}

const char* stop_signal_name(int signo) {
  switch (signo) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    case SIGHUP:
      return "SIGHUP";
    default:
      return "a signal";
  }
}

}  // namespace curvify::tool
