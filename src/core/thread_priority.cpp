#include "core/thread_priority.h"

#include <algorithm>
#include <cerrno>
#include <charconv>

#include <sched.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <fmt/format.h>

#include "core/error.h"

namespace orslam {

ThreadPriority ThreadPriority::parse(const std::string& text, const std::string& key) {
  if (text == "idle") return {.idle = true};
  int nice = -1;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), nice);
  if (error != std::errc() || end != text.data() + text.size() || nice < 0 || nice > 19) {
    throw ConfigError(fmt::format("{} = '{}' must be 'idle' or a nice value 0..19", key, text));
  }
  return {.nice = nice};
}

void ThreadPriority::validate(const std::string& key) const {
  if (!idle && (nice < 0 || nice > 19)) throw ConfigError(fmt::format("{} = {} must be 'idle' or a nice value 0..19", key, nice));
}

std::string ThreadPriority::to_string() const { return idle ? "idle" : std::to_string(nice); }

ThreadPriority lower_of(const ThreadPriority& a, const ThreadPriority& b) {
  if (a.idle || b.idle) return {.idle = true};
  return {.nice = std::max(a.nice, b.nice)};
}

bool lower_this_thread_priority(const ThreadPriority& priority) {
  if (sched_getscheduler(0) == SCHED_IDLE) return true;  // already below every nice value
  if (priority.idle) {
    const sched_param parameters{};
    return sched_setscheduler(0, SCHED_IDLE, &parameters) == 0;  // pid 0: the calling thread
  }
  if (priority.nice <= 0) return true;
  const auto thread_id = static_cast<id_t>(syscall(SYS_gettid));
  errno = 0;
  const int current = getpriority(PRIO_PROCESS, thread_id);
  if (errno != 0) return false;
  if (current >= priority.nice) return true;
  return setpriority(PRIO_PROCESS, thread_id, priority.nice) == 0;
}

}  // namespace orslam
