// File: retry.h
// Retries of calls that failed for reasons a second attempt can fix: UNAVAILABLE (a replica died
// or restarts, Redis is briefly away), ABORTED (another call changed the session at the same
// moment) and CANCELLED. Our clients never cancel their own calls, so a CANCELLED comes from a
// server that stopped while the call was in its queue: gRPC cancels calls it received but had not
// yet handed to a handler when Shutdown runs, and they never ran. Backoff doubles from `initial` up to `max`, with full jitter so that many clients that
// failed together do not come back together. Only calls that are safe to repeat go through here:
// Observe/ObserveAndPlan carry expected_step, so a retry of an applied call is answered from the
// server's record instead of being applied twice.
#pragma once

#include <grpcpp/grpcpp.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <random>
#include <thread>

namespace vts::client {

struct RetryPolicy {
  int max_retries = 8;
  std::chrono::milliseconds initial{20};
  std::chrono::milliseconds max{1000};
};

inline bool IsRetryable(grpc::StatusCode code) {
  return code == grpc::StatusCode::UNAVAILABLE || code == grpc::StatusCode::ABORTED ||
         code == grpc::StatusCode::CANCELLED;
}

// Runs `attempt` (which must make a fresh ClientContext each time) until it succeeds, fails for
// good, or the retries are spent; returns the last status. `retries`, when given, counts them.
inline grpc::Status WithRetries(const RetryPolicy& policy,
                                const std::function<grpc::Status()>& attempt,
                                int* retries = nullptr) {
  thread_local std::minstd_rand jitter(std::random_device{}());
  std::chrono::milliseconds backoff = policy.initial;
  for (int n = 0;; ++n) {
    grpc::Status status = attempt();
    if (status.ok() || !IsRetryable(status.error_code()) || n >= policy.max_retries) return status;
    if (retries != nullptr) ++*retries;
    std::uniform_int_distribution<int64_t> wait(0, backoff.count());
    std::this_thread::sleep_for(std::chrono::milliseconds(wait(jitter)));
    backoff = std::min(policy.max, backoff * 2);
  }
}

}  // namespace vts::client
