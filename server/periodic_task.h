// File: periodic_task.h
// PeriodicTask: runs a function every `period` on its own thread until Stop() (or destruction),
// which wakes the thread at once rather than waiting out the period; RunNow() runs it at once (a
// zero period runs it only then). The session stores' idle sweeps and the model repository's
// polling (and SIGHUP reload) use it.
#pragma once

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

namespace vts::server {

class PeriodicTask {
 public:
  PeriodicTask() = default;
  ~PeriodicTask() { Stop(); }
  PeriodicTask(const PeriodicTask&) = delete;
  PeriodicTask& operator=(const PeriodicTask&) = delete;

  // Call once.
  void Start(std::chrono::milliseconds period, std::function<void()> task) {
    thread_ = std::thread([this, period, task = std::move(task)] {
      std::unique_lock<std::mutex> lock(mutex_);
      const auto woken = [this] { return stopping_ || run_now_; };
      while (true) {
        if (period.count() > 0) {
          cv_.wait_for(lock, period, woken);
        } else {
          cv_.wait(lock, woken);
        }
        if (stopping_) return;
        run_now_ = false;
        lock.unlock();
        task();
        lock.lock();
      }
    });
  }
  // Runs the task as soon as a run in progress (if any) ends, without waiting for the period.
  void RunNow() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      run_now_ = true;
    }
    cv_.notify_all();
  }
  // Waits for a run in progress to finish. Idempotent.
  void Stop() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    cv_.notify_all();
    if (thread_.joinable()) thread_.join();
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool stopping_ = false;
  bool run_now_ = false;
  std::thread thread_;
};

}  // namespace vts::server
