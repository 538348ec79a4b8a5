// File: load_pacer.h
// When vts-loadgen's session threads may send. Closed loop: each sends its next request as soon
// as its last one is answered, so the offered load follows the server's speed. Open loop: a
// schedule of send times at a fixed total rate, independent of the answers; a session thread
// takes the oldest due slot, so a slow server shows as latency measured from the scheduled time
// (queueing in the client included) instead of as a lower offered rate (coordinated omission).
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>

namespace vts::client {

class LoadPacer {
 public:
  using Clock = std::chrono::steady_clock;

  // `rate_per_s` 0: closed loop. Sends stop at `stop_at` or after `max_requests`.
  LoadPacer(double rate_per_s, Clock::time_point start, Clock::time_point stop_at,
            int64_t max_requests)
      : rate_(rate_per_s), start_(start), stop_at_(stop_at), budget_(max_requests) {}

  bool open_loop() const { return rate_ > 0; }

  // The time the next request was due: now in closed loop, its slot in open loop (blocks until a
  // slot is due). nullopt when the run is over.
  std::optional<Clock::time_point> Next() {
    if (!open_loop()) {
      const auto now = Clock::now();
      if (now >= stop_at_ || budget_.fetch_sub(1) <= 0) return std::nullopt;
      return now;
    }
    std::unique_lock<std::mutex> lock(mutex_);
    while (true) {
      if (issued_ >= budget_.load()) return std::nullopt;
      const auto due = start_ + std::chrono::duration_cast<Clock::duration>(
                                    std::chrono::duration<double>(issued_ / rate_));
      if (due >= stop_at_) return std::nullopt;
      if (Clock::now() >= due) {
        ++issued_;
        return due;
      }
      // One thread waits for the slot; the others queue behind it on the mutex.
      due_cv_.wait_until(lock, std::min(due, stop_at_));
    }
  }

  // Slots that came due while every session was busy, by more than `late`: the server (or the
  // number of sessions) could not keep up with the rate.
  void CountDelay(Clock::duration delay, Clock::duration late) {
    if (delay > late) late_.fetch_add(1);
  }
  int64_t late_sends() const { return late_.load(); }

 private:
  const double rate_;
  const Clock::time_point start_;
  const Clock::time_point stop_at_;
  std::atomic<int64_t> budget_;
  std::mutex mutex_;
  std::condition_variable due_cv_;
  int64_t issued_ = 0;
  std::atomic<int64_t> late_{0};
};

}  // namespace vts::client
