// File: memory_session_store.h
// MemorySessionStore: sessions in this process's memory — the embedded default, for one replica.
// Commit has nothing to write; idle expiry is a sweep every second that never removes a session
// whose lease is held. Sessions die with the process (use the Redis store for a fleet).
#pragma once

#include <chrono>
#include <functional>
#include <map>
#include <string>

#include "server/periodic_task.h"
#include "server/session_store.h"

namespace vts::server {

class MemorySessionStore final : public SessionStore {
 public:
  // `new_id` names each created session: NewSessionId's 128 random bits unless a caller (the
  // fuzz_session target, whose runs must not depend on the kernel's randomness) passes its own.
  MemorySessionStore(int max_sessions, std::chrono::milliseconds idle_timeout,
                     std::function<std::string()> new_id = NewSessionId);
  ~MemorySessionStore() override;  // stops the expiry thread

  absl::StatusOr<SessionLease> Create(Session session, int tenant_cap) override;
  absl::Status CheckRoom(const std::string& tenant, int tenant_cap) override;
  absl::StatusOr<SessionLease> Acquire(const std::string& id, const std::string& tenant) override;
  absl::Status Commit(SessionLease& lease) override;
  absl::Status Close(const std::string& id, const std::string& tenant) override;
  absl::StatusOr<int> Count() override;
  absl::StatusOr<std::map<std::string, int>> CountByModel() override;
  absl::Status Healthy() override { return absl::OkStatus(); }
  int ExpireIdle() override;
  void StartExpiry() override;
  int max_sessions() const override { return max_sessions_; }

 private:
  struct Entry {
    std::shared_ptr<SessionSlot> slot;
    // Steady-clock ticks of the last use; atomic so that expiry reads it without the slot lock.
    std::shared_ptr<std::atomic<int64_t>> last_use;
    // Copies of the session's owner and model under mutex_, for the counts (a Reset that restarts
    // a session may change its model; Commit updates the copy).
    std::string tenant;
    std::string model;
  };
  // The cap check under mutex_; counts the rejection.
  absl::Status CheckRoomLocked(const std::string& tenant, int tenant_cap);
  void Remove(std::map<std::string, Entry>::iterator it);  // under mutex_
  void Notify();

  const int max_sessions_;
  const std::chrono::milliseconds idle_timeout_;
  const std::function<std::string()> new_id_;
  std::mutex mutex_;  // guards everything below
  std::map<std::string, Entry> sessions_;
  std::map<std::string, int> by_tenant_;  // live sessions per tenant, tenants with none erased
  std::map<std::string, int> by_model_;   // live sessions per model that ever had one
  PeriodicTask expiry_;  // stopped first, by the destructor
};

}  // namespace vts::server
