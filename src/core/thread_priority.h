#pragma once
// Lowers the calling thread's scheduling priority (Linux: nice values and scheduling
// policies are per thread). Unprivileged processes may only lower a thread's priority,
// never raise it again, and a thread starts with its creator's: lower a thread after it
// has created the threads that must keep the process's.
#include <string>

namespace orslam {

// A nice value (0..19), or the SCHED_IDLE policy, below every nice value: such a thread
// runs only on a core that no other thread wants, and a waking normal thread takes its
// core at once (a nice-19 thread keeps it for the rest of its time slice, ~3 ms, and
// still gets ~1.5% of a contended core).
struct ThreadPriority {
  bool idle = false;
  int nice = 0;  // when not idle

  // "idle" or a nice value "0".."19"; ConfigError otherwise (naming `key`).
  static ThreadPriority parse(const std::string& text, const std::string& key);
  void validate(const std::string& key) const;  // ConfigError for a nice value outside 0..19
  std::string to_string() const;
  bool operator==(const ThreadPriority&) const = default;
};

// The lower of the two priorities.
ThreadPriority lower_of(const ThreadPriority& a, const ThreadPriority& b);

// Lowers the calling thread to `priority` when that is below its current one; false when
// the system refused. Nice 0 leaves the thread as it is.
bool lower_this_thread_priority(const ThreadPriority& priority);

}  // namespace orslam
