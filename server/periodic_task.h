// File: periodic_task.h
// PeriodicTask: runs a function every `period` on its own thread until Stop() (or destruction),
// which wakes the thread at once rather than waiting out the period. The session stores' idle
// sweeps use it.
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
      while (!cv_.wait_for(lock, period, [this] { return stopping_; })) {
        lock.unlock();
        task();
        lock.lock();
      }
    });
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
  std::thread thread_;
};

}  // namespace vts::server
