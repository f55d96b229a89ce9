// SIGINT / SIGTERM ask a run (or a sweep's runs) to stop at the next step.
#pragma once

#include <atomic>

namespace derail_app {

// The signal that asked to stop (0: none), set by the handler.
extern std::atomic<int> g_stop;

// SIGINT and SIGTERM stop the run at the next step. The handler is reset on
// delivery, so a second Ctrl-C kills the process at once (its files then
// keep their .partial names). A signal the parent ignores (a background job
// of a non-interactive shell) stays ignored.
void install_stop_handlers();

}  // namespace derail_app
