// File: session_store.h
// SessionStore: where sessions live between calls, behind one interface with two implementations
// (memory_session_store.h, the embedded default; redis_session_store.h, shared by replicas).
//
// A call checks a session out with Acquire, which returns a SessionLease: exclusive use of the
// session on this replica until the lease ends (other calls on it wait, in the order they came).
// A call that changed the session ends with Commit; one that did not simply drops the lease.
// Across replicas, Commit is a compare-and-set on the session's version: of two calls that
// applied to the same version, the second fails ABORTED and its change is discarded, so no
// observation is ever applied twice (docs/scaling.md).
//
// Errors: NOT_FOUND for an unknown, closed, expired or other tenant's session (the same message,
// so ids cannot be probed); RESOURCE_EXHAUSTED at the session cap or at the creating tenant's own
// cap (the message names that tenant's cap, nothing of other tenants); DATA_LOSS for a stored session
// that cannot be read back; UNAVAILABLE while the backing store cannot be reached.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "absl/status/statusor.h"
#include "server/session.h"

namespace vts::server {

// A session as a store keeps it on this replica: the value, its lock, and the store version the
// value corresponds to (0: unknown, reload before use).
struct SessionSlot {
  std::mutex mutex;  // held by the lease; guards everything below
  Session session;
  uint64_t version = 0;
  bool closed = false;
};

class SessionLease {
 public:
  SessionLease(std::shared_ptr<SessionSlot> slot, std::unique_lock<std::mutex> lock)
      : slot_(std::move(slot)), lock_(std::move(lock)) {}
  SessionLease(SessionLease&&) = default;
  SessionLease& operator=(SessionLease&&) = default;

  Session& operator*() const { return slot_->session; }
  Session* operator->() const { return &slot_->session; }
  SessionSlot& slot() const { return *slot_; }

 private:
  std::shared_ptr<SessionSlot> slot_;
  std::unique_lock<std::mutex> lock_;
};

class SessionStore {
 public:
  virtual ~SessionStore() = default;

  // Stores a new session under a fresh id (set in `session.id`), returned leased so the caller
  // can answer from it. RESOURCE_EXHAUSTED at the cap, or when `session.tenant` already has
  // `tenant_cap` live sessions (tenant_cap 0: the tenant has no cap of its own).
  virtual absl::StatusOr<SessionLease> Create(Session session, int tenant_cap) = 0;
  // Create's cap checks without creating, so a Reset can be refused before it queues.
  virtual absl::Status CheckRoom(const std::string& tenant, int tenant_cap) = 0;
  // The session for one call. `tenant` must be the session's owner.
  virtual absl::StatusOr<SessionLease> Acquire(const std::string& id,
                                               const std::string& tenant) = 0;
  // Makes the lease's changes durable and visible to every replica.
  virtual absl::Status Commit(SessionLease& lease) = 0;
  virtual absl::Status Close(const std::string& id, const std::string& tenant) = 0;

  // Live sessions (across the fleet for a shared store), in all and by model (every model that
  // had a session, 0 once its last one ended).
  virtual absl::StatusOr<int> Count() = 0;
  virtual absl::StatusOr<std::map<std::string, int>> CountByModel() = 0;
  // OK while the store can serve; UNAVAILABLE saying why not.
  virtual absl::Status Healthy() = 0;
  // Drops what idled past the timeout (memory: the sessions; Redis: this replica's cache, the
  // store expires keys itself). Returns the number of sessions expired. Also run every second by
  // a background thread from StartExpiry().
  virtual int ExpireIdle() = 0;
  virtual void StartExpiry() = 0;

  virtual int max_sessions() const = 0;

  // Observers for metrics, called outside the store's locks. on_counts_changed: the counts may
  // have changed (memory: after every change; Redis: every second, as keys expire in Redis).
  std::function<void()> on_counts_changed;
  std::function<void(int)> on_expired;
  std::function<void(const std::string& tenant)> on_rejected;
};

// The error every store returns for a session the caller cannot see.
absl::Status SessionNotFound(const std::string& id);
// The error at a tenant's own session cap: it names that tenant and cap, nothing of others.
absl::Status TenantCapReached(const std::string& tenant, int tenant_cap);
// 128 bits from the operating system's CSPRNG, as 32 hex digits behind "s-".
std::string NewSessionId();

}  // namespace vts::server
