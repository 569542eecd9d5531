#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>

namespace orslam {

// Makes items 0 .. count-1 ahead of their consumer on a thread of its own, at most
// `depth` waiting at a time: frames decode while the previous ones are tracked. next()
// hands them on in order; what `make` throws reaches the consumer at the item it failed
// on. Destroying the queue early stops the thread after the item it is making.
template <typename T>
class PrefetchQueue {
 public:
  PrefetchQueue(std::size_t count, std::function<T(std::size_t)> make, std::size_t depth = 4)
      : thread_([this, count, make = std::move(make), depth] {
          for (std::size_t i = 0; i < count; ++i) {
            std::exception_ptr failure;
            std::optional<T> made;  // empty when make failed
            try {
              made.emplace(make(i));
            } catch (...) {
              failure = std::current_exception();
            }
            std::unique_lock lock(mutex_);
            cv_.wait(lock, [this, depth] { return queue_.size() < depth || stop_; });
            if (stop_) return;
            if (failure) {
              failure_ = failure;
              cv_.notify_all();
              return;
            }
            queue_.push_back(std::move(*made));
            cv_.notify_all();
          }
        }) {}
  ~PrefetchQueue() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  PrefetchQueue(const PrefetchQueue&) = delete;
  PrefetchQueue& operator=(const PrefetchQueue&) = delete;

  // The next item; waits for it. Called at most `count` times.
  T next() {
    std::unique_lock lock(mutex_);
    cv_.wait(lock, [this] { return !queue_.empty() || failure_; });
    if (queue_.empty()) std::rethrow_exception(failure_);
    T item = std::move(queue_.front());
    queue_.pop_front();
    cv_.notify_all();
    return item;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<T> queue_;
  std::exception_ptr failure_;
  bool stop_ = false;
  std::thread thread_;  // last: it starts once the members above exist
};

}  // namespace orslam
