#pragma once
// Lowers the calling thread's scheduling priority (Linux: nice values are per thread).
// Unprivileged processes may only raise a nice value, never lower it again, and a
// thread starts with its creator's: lower a thread's priority after it has created the
// threads that must keep the process's.

namespace orslam {

// Sets the calling thread's nice value to `nice` (0..19) when that is above its current
// one; false when the system refused. 0 leaves the thread as it is.
bool lower_this_thread_priority(int nice);

}  // namespace orslam
