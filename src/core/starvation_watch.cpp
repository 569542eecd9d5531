#include "core/starvation_watch.h"

#include <sys/resource.h>
#include <unistd.h>

#include <deque>
#include <fstream>
#include <string>
#include <utility>

namespace orslam {

CpuTimes read_cpu_times() {
  CpuTimes times;
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) == 0) {
    const auto seconds = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
    times.process_s = seconds(usage.ru_utime) + seconds(usage.ru_stime);
  }
  // The first line of /proc/stat: "cpu user nice system idle iowait irq softirq steal ..." in clock ticks.
  std::ifstream stat("/proc/stat");
  std::string label;
  double fields[8] = {};
  if (stat >> label && label == "cpu") {
    for (double& field : fields) stat >> field;
    if (stat) {
      const double tick = 1.0 / static_cast<double>(sysconf(_SC_CLK_TCK));
      double total = 0.0;
      for (double field : fields) total += field;
      times.machine_total_s = total * tick;
      times.machine_busy_s = (total - fields[3] - fields[4]) * tick;
    }
  }
  return times;
}

double process_cores(const CpuTimes& from, const CpuTimes& to, double wall_s) {
  return wall_s > 0.0 ? (to.process_s - from.process_s) / wall_s : 0.0;
}

bool starved(const CpuTimes& from, const CpuTimes& to, double wall_s, const StarvationRule& rule) {
  const double machine = to.machine_total_s - from.machine_total_s;
  if (!(wall_s > 0.0) || !(machine > 0.0)) return false;
  const double busy = (to.machine_busy_s - from.machine_busy_s) / machine;
  return process_cores(from, to, wall_s) < rule.max_process_cores && busy >= rule.min_machine_busy;
}

StarvationWatch::StarvationWatch(std::function<void(double cores)> warn, StarvationRule rule, Sampler sample,
                                 std::chrono::milliseconds period)
    : thread_([this, warn = std::move(warn), rule, sample = std::move(sample), period] {
        using Clock = std::chrono::steady_clock;
        std::deque<std::pair<Clock::time_point, CpuTimes>> samples;  // the last window's
        std::unique_lock lock(mutex_);
        while (!done_) {
          const Clock::time_point now = Clock::now();
          const CpuTimes times = sample();
          samples.emplace_back(now, times);
          // The oldest sample at least a window old is the window's start.
          while (samples.size() > 1 &&
                 std::chrono::duration<double>(now - samples[1].first).count() >= rule.window_s) {
            samples.pop_front();
          }
          const double wall_s = std::chrono::duration<double>(now - samples.front().first).count();
          if (wall_s >= rule.window_s && starved(samples.front().second, times, wall_s, rule)) {
            warn(process_cores(samples.front().second, times, wall_s));
            return;
          }
          cv_.wait_for(lock, period, [this] { return done_; });
        }
      }) {}

StarvationWatch::~StarvationWatch() {
  {
    std::lock_guard lock(mutex_);
    done_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

}  // namespace orslam
