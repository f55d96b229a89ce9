#include "signals.hpp"

#include <signal.h>

namespace derail_app {

std::atomic<int> g_stop{0};
static_assert(std::atomic<int>::is_always_lock_free, "used from a signal handler");

namespace {
extern "C" void on_stop_signal(int sig) { g_stop.store(sig, std::memory_order_relaxed); }
}  // namespace

void install_stop_handlers() {
  for (const int sig : {SIGINT, SIGTERM}) {
    struct sigaction old {};
    if (sigaction(sig, nullptr, &old) != 0 || old.sa_handler == SIG_IGN) continue;
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESETHAND;
    sigaction(sig, &sa, nullptr);
  }
}

}  // namespace derail_app
