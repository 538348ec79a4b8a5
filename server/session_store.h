// File: session_store.h
// SessionStore: session id → Session {mutex, Agent, last use}, with a cap on live sessions and idle
// expiry. Ordering per session: a call holds Session::mutex for its whole belief update / plan, so
// calls on one session run one at a time, in the order their workers acquire the mutex; a later
// call WAITS (on a worker thread) rather than being rejected, which keeps a client that pipelines
// Observe and Plan correct. Expiry never removes a session whose mutex is held.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "absl/status/statusor.h"
#include "core/agent/agent.h"

namespace vts::server {

struct Session {
  std::string id;
  std::mutex mutex;  // guards everything below
  std::string model;
  std::unique_ptr<agent::Agent> agent;
  // Steady-clock ticks of the last use; atomic so that expiry can read it without the mutex.
  std::atomic<int64_t> last_use{0};
  void Touch() { last_use = std::chrono::steady_clock::now().time_since_epoch().count(); }
};

class SessionStore {
 public:
  SessionStore(int max_sessions, std::chrono::milliseconds idle_timeout);
  ~SessionStore();  // stops the expiry thread

  // RESOURCE_EXHAUSTED when the cap is reached (after expiring idle sessions).
  absl::StatusOr<std::shared_ptr<Session>> Create(std::string model,
                                                  std::unique_ptr<agent::Agent> agent);
  // Create's cap check without creating: lets Reset refuse at once instead of after queueing
  // behind planning work. Create checks again, as other sessions may be created in between.
  absl::Status CheckRoom();
  // NOT_FOUND for an unknown, closed or expired id. Touches the session.
  absl::StatusOr<std::shared_ptr<Session>> Get(const std::string& id);
  absl::Status Close(const std::string& id);

  // Removes sessions idle longer than the timeout; returns how many. Also run every second by a
  // background thread started with StartExpiry().
  int ExpireIdle();
  void StartExpiry();

  int size() const;
  int max_sessions() const { return max_sessions_; }
  // Observers for metrics: on_size_changed and on_expired are called outside the store lock,
  // on_rejected under it (keep it a counter).
  std::function<void(int)> on_size_changed;
  std::function<void(int)> on_expired;
  std::function<void()> on_rejected;

 private:
  std::string NewId();
  absl::Status CapReached();  // counts the rejection; call with mutex_ held

  const int max_sessions_;
  const std::chrono::milliseconds idle_timeout_;
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<Session>> sessions_;
  uint64_t counter_ = 0;
  uint64_t salt_;
  std::thread expiry_;
  std::condition_variable stop_cv_;
  bool stopping_ = false;
};

}  // namespace vts::server
