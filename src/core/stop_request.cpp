#include "core/stop_request.h"

#include <atomic>
#include <csignal>
#include <cstring>

#include <unistd.h>

namespace orslam {
namespace {

std::atomic<bool> requested{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free flag");
const char* stop_message = "";

extern "C" void on_stop_signal(int) {
  requested.store(true);
  // write(2) is async-signal-safe, stdio is not.
  [[maybe_unused]] const ssize_t written = write(STDERR_FILENO, stop_message, std::strlen(stop_message));
}

}  // namespace

void stop_early_on_interrupt(const char* message) {
  stop_message = message;
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;  // the second signal takes the default action: the end
  for (const int signal : {SIGINT, SIGTERM}) {
    // A signal ignored already stays ignored: a shell starts background jobs so, for
    // them to outlive the terminal's Ctrl-C.
    struct sigaction current {};
    if (sigaction(signal, nullptr, &current) == 0 && current.sa_handler == SIG_IGN) continue;
    sigaction(signal, &action, nullptr);
  }
}

bool stop_requested() { return requested.load(); }

}  // namespace orslam
