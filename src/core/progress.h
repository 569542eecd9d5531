#pragma once
// Progress of long work: "label: done/total (rate/s, ETA)". On a terminal one
// line is rewritten in place; otherwise a plain line is printed every ~10%. Threads
// may share one: step() and finish() take a lock.
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <mutex>
#include <string>

namespace orslam {

class Progress {
 public:
  Progress(std::string label, std::size_t total, bool quiet = false, std::FILE* out = stderr);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void step(std::size_t n = 1);  // n more items done
  void finish();                 // final line (idempotent)

  // Text of the current status, for tests and logs.
  std::string status() const;

 private:
  void print(bool final_line);  // with mutex_ held
  std::string status_locked() const;

  std::string label_;
  std::size_t total_;
  std::size_t done_ = 0;
  bool quiet_;
  bool tty_;
  bool finished_ = false;
  std::FILE* out_;
  std::size_t next_plain_report_ = 0;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_print_;
  mutable std::mutex mutex_;
};

}  // namespace orslam
