// File: memory_session_store.cc
#include "server/memory_session_store.h"

#include "absl/strings/str_cat.h"

namespace vts::server {
namespace {

int64_t Now() { return std::chrono::steady_clock::now().time_since_epoch().count(); }

}  // namespace

MemorySessionStore::MemorySessionStore(int max_sessions, std::chrono::milliseconds idle_timeout)
    : max_sessions_(max_sessions), idle_timeout_(idle_timeout) {}

MemorySessionStore::~MemorySessionStore() { expiry_.Stop(); }

absl::Status MemorySessionStore::CapReached() {
  if (on_rejected) on_rejected();
  return absl::ResourceExhaustedError(absl::StrCat(
      "session cap of ", max_sessions_, " live sessions reached; close a session or retry later"));
}

absl::Status MemorySessionStore::CheckRoom() {
  ExpireIdle();
  std::lock_guard<std::mutex> lock(mutex_);
  if (static_cast<int>(sessions_.size()) >= max_sessions_) return CapReached();
  return absl::OkStatus();
}

absl::StatusOr<SessionLease> MemorySessionStore::Create(Session session) {
  ExpireIdle();
  auto slot = std::make_shared<SessionSlot>();
  std::unique_lock<std::mutex> slot_lock(slot->mutex);
  slot->version = 1;
  int size = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (static_cast<int>(sessions_.size()) >= max_sessions_) return CapReached();
    session.id = NewSessionId();
    const std::string id = session.id;
    slot->session = std::move(session);
    sessions_[id] = Entry{slot, std::make_shared<std::atomic<int64_t>>(Now())};
    size = static_cast<int>(sessions_.size());
  }
  if (on_size_changed) on_size_changed(size);
  return SessionLease(std::move(slot), std::move(slot_lock));
}

absl::StatusOr<SessionLease> MemorySessionStore::Acquire(const std::string& id,
                                                         const std::string& tenant) {
  Entry entry;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = sessions_.find(id);
    if (it == sessions_.end()) return SessionNotFound(id);
    entry = it->second;
    entry.last_use->store(Now());
  }
  std::unique_lock<std::mutex> slot_lock(entry.slot->mutex);
  // Closed while this call waited for the lease, or someone else's.
  if (entry.slot->closed || entry.slot->session.tenant != tenant) return SessionNotFound(id);
  entry.last_use->store(Now());
  return SessionLease(std::move(entry.slot), std::move(slot_lock));
}

absl::Status MemorySessionStore::Commit(SessionLease& lease) {
  ++lease.slot().version;
  return absl::OkStatus();
}

absl::Status MemorySessionStore::Close(const std::string& id, const std::string& tenant) {
  std::shared_ptr<SessionSlot> slot;
  int size = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = sessions_.find(id);
    // The owner is fixed at creation, so reading it without the slot lock is safe.
    if (it == sessions_.end() || it->second.slot->session.tenant != tenant) {
      return SessionNotFound(id);
    }
    slot = it->second.slot;
    sessions_.erase(it);
    size = static_cast<int>(sessions_.size());
  }
  {
    // Waits for a call in flight to complete; calls still waiting for the lease see `closed`.
    std::lock_guard<std::mutex> busy(slot->mutex);
    slot->closed = true;
  }
  if (on_size_changed) on_size_changed(size);
  return absl::OkStatus();
}

absl::StatusOr<int> MemorySessionStore::Count() {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<int>(sessions_.size());
}

int MemorySessionStore::ExpireIdle() {
  const int64_t limit =
      std::chrono::duration_cast<std::chrono::steady_clock::duration>(idle_timeout_).count();
  const int64_t now = Now();
  int expired = 0, size = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = sessions_.begin(); it != sessions_.end();) {
      // try_lock: a session in use is not idle, whatever its timestamp says.
      std::unique_lock<std::mutex> busy(it->second.slot->mutex, std::try_to_lock);
      if (busy.owns_lock() && now - it->second.last_use->load() > limit) {
        it->second.slot->closed = true;
        busy.unlock();
        it = sessions_.erase(it);
        ++expired;
      } else {
        ++it;
      }
    }
    size = static_cast<int>(sessions_.size());
  }
  if (expired > 0) {
    if (on_expired) on_expired(expired);
    if (on_size_changed) on_size_changed(size);
  }
  return expired;
}

void MemorySessionStore::StartExpiry() {
  expiry_.Start(std::chrono::seconds(1), [this] { ExpireIdle(); });
}

}  // namespace vts::server
