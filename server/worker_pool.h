// File: worker_pool.h
// WorkerPool: a fixed set of threads and a bounded FIFO queue for planning work, so that gRPC's own
// threads only convert and enqueue (never plan) and the service's memory and CPU use are bounded:
// TrySubmit refuses at once when the queue is full and the caller answers RESOURCE_EXHAUSTED (the
// RouteChat warning: no thread per request). Each worker owns one PlannerWorkspace, reused across
// decisions so that planning does not allocate once warm.
#pragma once

#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "core/agent/agent.h"

namespace vts::server {

class WorkerPool {
 public:
  // A task runs on a worker with that worker's workspace and the time it waited in the queue.
  using Task = std::function<void(planner::PlannerWorkspace&, std::chrono::microseconds queued)>;

  WorkerPool(int workers, int queue_capacity);
  ~WorkerPool();  // runs every queued task, then joins
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  // False (and the task is dropped unrun) when the queue is full or the pool is shut down.
  bool TrySubmit(Task task);
  // Stops accepting tasks, finishes the queued ones and joins the workers. Idempotent.
  void Shutdown();

  int queued() const;
  int workers() const { return static_cast<int>(threads_.size()); }

 private:
  struct Item {
    Task task;
    std::chrono::steady_clock::time_point enqueued;
  };
  void Run();

  const size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<Item> queue_;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace vts::server
