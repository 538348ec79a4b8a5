// File: stop_condition.h
// StopCondition: when an anytime computation (the tree search) must stop. Combines a query cap, a
// wall-clock deadline and an external cancel flag; checked between iterations, never inside one.
// Modelled on OMPL's PlannerTerminationCondition.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <limits>

namespace vts {

class StopCondition {
 public:
  using Clock = std::chrono::steady_clock;

  StopCondition() = default;

  static StopCondition Queries(int64_t max_queries) {
    StopCondition c;
    c.max_queries_ = max_queries;
    return c;
  }
  StopCondition& WithDeadline(Clock::time_point deadline) {
    if (deadline < deadline_) deadline_ = deadline;
    return *this;
  }
  StopCondition& WithTimeBudget(std::chrono::microseconds budget) {
    return WithDeadline(Clock::now() + budget);
  }
  StopCondition& WithCancelFlag(const std::atomic<bool>* cancelled) {
    cancelled_ = cancelled;
    return *this;
  }

  int64_t max_queries() const { return max_queries_; }
  Clock::time_point deadline() const { return deadline_; }
  bool has_deadline() const { return deadline_ != Clock::time_point::max(); }

  // True once `queries_done` reached the cap, the deadline passed, or the cancel flag was raised.
  bool ShouldStop(int64_t queries_done) const {
    if (queries_done >= max_queries_) return true;
    if (cancelled_ != nullptr && cancelled_->load(std::memory_order_relaxed)) return true;
    return has_deadline() && Clock::now() >= deadline_;
  }
  // True when the stop came from the clock or the cancel flag rather than the query cap.
  bool CutShort(int64_t queries_done) const {
    return queries_done < max_queries_ && ShouldStop(queries_done);
  }

 private:
  int64_t max_queries_ = std::numeric_limits<int64_t>::max();
  Clock::time_point deadline_ = Clock::time_point::max();
  const std::atomic<bool>* cancelled_ = nullptr;
};

}  // namespace vts
