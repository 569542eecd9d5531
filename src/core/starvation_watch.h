#pragma once
// Notices when other programs take the cores from this process: over a window the
// machine's cores were busy almost all the time while this process got a small share of
// one. Threaded offline runs lower their tracking and mapping threads to SCHED_IDLE
// (background_priority), which yields the cores to any other program; beside two busy
// loops a 6 s run stalled for the 2 minutes they ran, without a word.
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

namespace orslam {

// Cumulative CPU seconds: this process's (user and system) and the machine's (all cores).
struct CpuTimes {
  double process_s = 0.0;
  double machine_busy_s = 0.0;   // idle and I/O wait left out
  double machine_total_s = 0.0;  // 0 when /proc/stat is unreadable
};
CpuTimes read_cpu_times();  // Linux: getrusage and /proc/stat

struct StarvationRule {
  double window_s = 3.0;
  double max_process_cores = 0.25;  // the process got less than this many cores...
  double min_machine_busy = 0.9;    // ...while the machine's cores were at least this busy
};

// Whether the rule holds between two samples wall_s apart; the process's share in cores.
bool starved(const CpuTimes& from, const CpuTimes& to, double wall_s, const StarvationRule& rule);
double process_cores(const CpuTimes& from, const CpuTimes& to, double wall_s);

// While it lives, samples every `period` on a thread of its own and calls warn (with the
// process's share over the window, in cores) the first time starved() holds.
class StarvationWatch {
 public:
  using Sampler = std::function<CpuTimes()>;
  explicit StarvationWatch(std::function<void(double cores)> warn, StarvationRule rule = {},
                           Sampler sample = read_cpu_times,
                           std::chrono::milliseconds period = std::chrono::milliseconds(500));
  ~StarvationWatch();
  StarvationWatch(const StarvationWatch&) = delete;
  StarvationWatch& operator=(const StarvationWatch&) = delete;

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool done_ = false;
  std::thread thread_;
};

}  // namespace orslam
