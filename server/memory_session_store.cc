// File: memory_session_store.cc
#include "server/memory_session_store.h"

#include "absl/strings/str_cat.h"

namespace vts::server {
namespace {

int64_t Now() { return std::chrono::steady_clock::now().time_since_epoch().count(); }

}  // namespace

MemorySessionStore::MemorySessionStore(int max_sessions, std::chrono::milliseconds idle_timeout,
                                       std::function<std::string()> new_id)
    : max_sessions_(max_sessions), idle_timeout_(idle_timeout), new_id_(std::move(new_id)) {}

MemorySessionStore::~MemorySessionStore() { expiry_.Stop(); }

absl::Status MemorySessionStore::CheckRoomLocked(const std::string& tenant, int tenant_cap) {
  if (static_cast<int>(sessions_.size()) >= max_sessions_) {
    return absl::ResourceExhaustedError(absl::StrCat(
        "session cap of ", max_sessions_, " live sessions reached; close a session or retry later"));
  }
  if (tenant_cap > 0) {
    const auto it = by_tenant_.find(tenant);
    if (it != by_tenant_.end() && it->second >= tenant_cap) {
      return TenantCapReached(tenant, tenant_cap);
    }
  }
  return absl::OkStatus();
}

void MemorySessionStore::Notify() {
  if (on_counts_changed) on_counts_changed();
}

absl::Status MemorySessionStore::CheckRoom(const std::string& tenant, int tenant_cap) {
  ExpireIdle();
  absl::Status room;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    room = CheckRoomLocked(tenant, tenant_cap);
  }
  if (!room.ok() && on_rejected) on_rejected(tenant);
  return room;
}

absl::StatusOr<SessionLease> MemorySessionStore::Create(Session session, int tenant_cap) {
  ExpireIdle();
  auto slot = std::make_shared<SessionSlot>();
  std::unique_lock<std::mutex> slot_lock(slot->mutex);
  slot->version = 1;
  const std::string tenant = session.tenant;
  absl::Status room;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    room = CheckRoomLocked(tenant, tenant_cap);
    if (room.ok()) {
      session.id = new_id_();
      const std::string id = session.id;
      ++by_tenant_[tenant];
      ++by_model_[session.model];
      Entry entry{slot, std::make_shared<std::atomic<int64_t>>(Now()), tenant, session.model};
      slot->session = std::move(session);
      sessions_[id] = std::move(entry);
    }
  }
  if (!room.ok()) {
    if (on_rejected) on_rejected(tenant);
    return room;
  }
  Notify();
  return SessionLease(std::move(slot), std::move(slot_lock));
}

absl::StatusOr<SessionLease> MemorySessionStore::Acquire(const std::string& id,
                                                         const std::string& tenant) {
  std::shared_ptr<SessionSlot> slot;
  std::shared_ptr<std::atomic<int64_t>> last_use;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = sessions_.find(id);
    if (it == sessions_.end()) return SessionNotFound(id);
    slot = it->second.slot;
    last_use = it->second.last_use;
    last_use->store(Now());
  }
  std::unique_lock<std::mutex> slot_lock(slot->mutex);
  // Closed while this call waited for the lease, or someone else's.
  if (slot->closed || slot->session.tenant != tenant) return SessionNotFound(id);
  last_use->store(Now());
  return SessionLease(std::move(slot), std::move(slot_lock));
}

absl::Status MemorySessionStore::Commit(SessionLease& lease) {
  ++lease.slot().version;
  bool changed = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = sessions_.find(lease->id);
    if (it != sessions_.end() && it->second.model != lease->model) {
      --by_model_[it->second.model];
      ++by_model_[lease->model];
      it->second.model = lease->model;
      changed = true;
    }
  }
  if (changed) Notify();
  return absl::OkStatus();
}

void MemorySessionStore::Remove(std::map<std::string, Entry>::iterator it) {
  if (--by_tenant_[it->second.tenant] <= 0) by_tenant_.erase(it->second.tenant);
  --by_model_[it->second.model];
  sessions_.erase(it);
}

absl::Status MemorySessionStore::Close(const std::string& id, const std::string& tenant) {
  std::shared_ptr<SessionSlot> slot;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = sessions_.find(id);
    if (it == sessions_.end() || it->second.tenant != tenant) return SessionNotFound(id);
    slot = it->second.slot;
    Remove(it);
  }
  {
    // Waits for a call in flight to complete; calls still waiting for the lease see `closed`.
    std::lock_guard<std::mutex> busy(slot->mutex);
    slot->closed = true;
  }
  Notify();
  return absl::OkStatus();
}

absl::StatusOr<int> MemorySessionStore::Count() {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<int>(sessions_.size());
}

absl::StatusOr<std::map<std::string, int>> MemorySessionStore::CountByModel() {
  std::lock_guard<std::mutex> lock(mutex_);
  return by_model_;
}

int MemorySessionStore::ExpireIdle() {
  const int64_t limit =
      std::chrono::duration_cast<std::chrono::steady_clock::duration>(idle_timeout_).count();
  const int64_t now = Now();
  int expired = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = sessions_.begin(); it != sessions_.end();) {
      // try_lock: a session in use is not idle, whatever its timestamp says.
      std::unique_lock<std::mutex> busy(it->second.slot->mutex, std::try_to_lock);
      if (busy.owns_lock() && now - it->second.last_use->load() > limit) {
        it->second.slot->closed = true;
        busy.unlock();
        Remove(it++);
        ++expired;
      } else {
        ++it;
      }
    }
  }
  if (expired > 0) {
    if (on_expired) on_expired(expired);
    Notify();
  }
  return expired;
}

void MemorySessionStore::StartExpiry() {
  expiry_.Start(std::chrono::seconds(1), [this] { ExpireIdle(); });
}

}  // namespace vts::server
