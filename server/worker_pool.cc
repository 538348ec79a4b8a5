// File: worker_pool.cc
// Bounded queue + fixed threads. Shutdown drains the queue rather than dropping it: every accepted
// request owns a gRPC reactor that must be finished, or the server could never shut down.
#include "server/worker_pool.h"

namespace vts::server {

WorkerPool::WorkerPool(int workers, int queue_capacity)
    : capacity_(static_cast<size_t>(queue_capacity < 1 ? 1 : queue_capacity)) {
  const int n = workers < 1 ? 1 : workers;
  threads_.reserve(n);
  for (int i = 0; i < n; ++i) threads_.emplace_back([this] { Run(); });
}

WorkerPool::~WorkerPool() { Shutdown(); }

bool WorkerPool::TrySubmit(Task task) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_ || queue_.size() >= capacity_) return false;
    queue_.push_back({std::move(task), std::chrono::steady_clock::now()});
  }
  ready_.notify_one();
  return true;
}

void WorkerPool::Shutdown() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_ && threads_.empty()) return;
    stopping_ = true;
  }
  ready_.notify_all();
  for (std::thread& t : threads_) {
    if (t.joinable()) t.join();
  }
  threads_.clear();
}

int WorkerPool::queued() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<int>(queue_.size());
}

void WorkerPool::Run() {
  planner::PlannerWorkspace workspace;
  while (true) {
    Item item;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      ready_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stopping and drained
      item = std::move(queue_.front());
      queue_.pop_front();
    }
    const auto waited = std::chrono::duration_cast<std::chrono::microseconds>(
        std::chrono::steady_clock::now() - item.enqueued);
    item.task(workspace, waited);
  }
}

}  // namespace vts::server
