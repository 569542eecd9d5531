#include "core/progress.h"

#include <unistd.h>

#include <fmt/format.h>

namespace orslam {

Progress::Progress(std::string label, std::size_t total, bool quiet, std::FILE* out)
    : label_(std::move(label)),
      total_(total),
      quiet_(quiet),
      tty_(isatty(fileno(out)) != 0),
      out_(out),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

Progress::~Progress() { finish(); }

std::string Progress::status() const {
  std::lock_guard lock(mutex_);
  return status_locked();
}

std::string Progress::status_locked() const {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0.0 ? static_cast<double>(done_) / elapsed : 0.0;
  std::string text = fmt::format("{}: {}/{}", label_, done_, total_);
  if (rate > 0.0) {
    const double eta = static_cast<double>(total_ - std::min(done_, total_)) / rate;
    text += fmt::format(" ({:.1f}/s, ETA {:.0f} s)", rate, eta);
  }
  return text;
}

void Progress::step(std::size_t n) {
  std::lock_guard lock(mutex_);
  done_ += n;
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  if (tty_) {
    if (now - last_print_ > std::chrono::milliseconds(100) || done_ >= total_) {
      last_print_ = now;
      print(false);
    }
  } else if (done_ >= next_plain_report_ && done_ < total_) {
    next_plain_report_ = done_ + std::max<std::size_t>(1, total_ / 10);
    print(false);
  }
}

void Progress::finish() {
  std::lock_guard lock(mutex_);
  if (finished_) return;
  finished_ = true;
  if (!quiet_) print(true);
}

void Progress::print(bool final_line) {
  const std::string text = status_locked();
  if (tty_) {
    fmt::print(out_, "\r\033[K{}{}", text, final_line ? "\n" : "");
  } else {
    fmt::print(out_, "{}\n", text);
  }
  std::fflush(out_);
}

}  // namespace orslam
