#include "core/thread_priority.h"

#include <cerrno>

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

namespace orslam {

bool lower_this_thread_priority(int nice) {
  if (nice <= 0) return true;
  const auto thread_id = static_cast<id_t>(syscall(SYS_gettid));
  errno = 0;
  const int current = getpriority(PRIO_PROCESS, thread_id);
  if (errno != 0) return false;
  if (current >= nice) return true;
  return setpriority(PRIO_PROCESS, thread_id, nice) == 0;
}

}  // namespace orslam
