// File: redis_session_store.h
// RedisSessionStore: sessions in Redis, so that any replica can serve any session and a replica
// can die without losing one. Each session is one hash {v: version, t: tenant, m: model,
// s: snapshot} under "<prefix>session:<id>" whose TTL is the idle timeout (refreshed by every
// call), plus a member of three sorted sets scored by last use: "<prefix>sessions" (the session
// cap is fleet-wide), "<prefix>tenant-sessions:<tenant>" (so is each tenant's cap) and
// "<prefix>model-sessions:<model>" (the per-model counts; "<prefix>models" lists the models).
// Every read-modify-write is one Lua script, so it is atomic in Redis: Commit writes only if the
// version is still the one this replica loaded (optimistic concurrency), otherwise ABORTED.
//
// Each replica keeps the sessions it served lately decoded in memory (the "hot" copy) and reuses
// one while Redis still holds the same version, so a client that keeps reaching the same replica
// costs a version check per call, not a decode.
#pragma once

#include <chrono>
#include <map>

#include "server/redis_client.h"
#include "server/session_snapshot.h"
#include "server/periodic_task.h"
#include "server/session_store.h"

namespace vts::server {

class RedisSessionStore final : public SessionStore {
 public:
  RedisSessionStore(RedisAddress address, std::string key_prefix, int max_sessions,
                    std::chrono::milliseconds idle_timeout, SessionAgentFactory make_agent);
  ~RedisSessionStore() override;

  absl::StatusOr<SessionLease> Create(Session session, int tenant_cap) override;
  absl::Status CheckRoom(const std::string& tenant, int tenant_cap) override;
  absl::StatusOr<SessionLease> Acquire(const std::string& id, const std::string& tenant) override;
  absl::Status Commit(SessionLease& lease) override;
  absl::Status Close(const std::string& id, const std::string& tenant) override;
  absl::StatusOr<int> Count() override;
  absl::StatusOr<std::map<std::string, int>> CountByModel() override;
  absl::Status Healthy() override;
  int ExpireIdle() override;
  void StartExpiry() override;
  int max_sessions() const override { return max_sessions_; }

 private:
  struct Cached {
    std::shared_ptr<SessionSlot> slot;
    std::chrono::steady_clock::time_point last_use;
  };
  std::string Key(const std::string& id) const { return prefix_ + "session:" + id; }
  std::shared_ptr<SessionSlot> CachedSlot(const std::string& id);
  void Forget(const std::string& id);
  // OK for a room() answer of the scripts >= 0, else the cap's error (counted as a rejection).
  absl::Status RoomStatus(long long room, const std::string& tenant, int tenant_cap);

  RedisClient redis_;
  const std::string prefix_;
  const int max_sessions_;
  const std::chrono::milliseconds idle_timeout_;
  const std::string ttl_ms_;
  const SessionAgentFactory make_agent_;

  std::mutex mutex_;  // guards cache_
  std::map<std::string, Cached> cache_;
  PeriodicTask expiry_;  // stopped first, by the destructor
};

}  // namespace vts::server
