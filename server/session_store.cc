// File: session_store.cc
// Ids are a random salt plus a counter, so ids from a restarted server do not collide with old ones
// and a client cannot guess another live id by incrementing its own (not a security boundary).
#include "server/session_store.h"

#include <random>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "wire/client_text.h"

namespace vts::server {

SessionStore::SessionStore(int max_sessions, std::chrono::milliseconds idle_timeout)
    : max_sessions_(max_sessions), idle_timeout_(idle_timeout) {
  std::random_device rd;
  salt_ = (uint64_t{rd()} << 32) ^ rd();
}

SessionStore::~SessionStore() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  stop_cv_.notify_all();
  if (expiry_.joinable()) expiry_.join();
}

std::string SessionStore::NewId() {
  ++counter_;
  const uint64_t mixed = (salt_ ^ (counter_ * 0x9E3779B97F4A7C15ull)) * 0xBF58476D1CE4E5B9ull;
  return absl::StrFormat("s-%016x-%d", mixed, counter_);
}

absl::Status SessionStore::CapReached() {
  if (on_rejected) on_rejected();
  return absl::ResourceExhaustedError(absl::StrCat(
      "session cap of ", max_sessions_, " live sessions reached; close a session or retry later"));
}

absl::Status SessionStore::CheckRoom() {
  ExpireIdle();
  std::lock_guard<std::mutex> lock(mutex_);
  if (static_cast<int>(sessions_.size()) >= max_sessions_) return CapReached();
  return absl::OkStatus();
}

absl::StatusOr<std::shared_ptr<Session>> SessionStore::Create(std::string model,
                                                              std::unique_ptr<agent::Agent> agent) {
  ExpireIdle();
  auto session = std::make_shared<Session>();
  session->model = std::move(model);
  session->agent = std::move(agent);
  session->Touch();
  int size = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (static_cast<int>(sessions_.size()) >= max_sessions_) return CapReached();
    session->id = NewId();
    sessions_[session->id] = session;
    size = static_cast<int>(sessions_.size());
  }
  if (on_size_changed) on_size_changed(size);
  return session;
}

absl::StatusOr<std::shared_ptr<Session>> SessionStore::Get(const std::string& id) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = sessions_.find(id);
  if (it == sessions_.end()) {
    return absl::NotFoundError(
        absl::StrCat("session ", wire::QuoteClientText(id), " does not exist or has expired"));
  }
  it->second->Touch();
  return it->second;
}

absl::Status SessionStore::Close(const std::string& id) {
  int size = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (sessions_.erase(id) == 0) {
      return absl::NotFoundError(
          absl::StrCat("session ", wire::QuoteClientText(id), " does not exist or has expired"));
    }
    size = static_cast<int>(sessions_.size());
  }
  if (on_size_changed) on_size_changed(size);
  return absl::OkStatus();
}

int SessionStore::ExpireIdle() {
  const int64_t now = std::chrono::steady_clock::now().time_since_epoch().count();
  const int64_t limit =
      std::chrono::duration_cast<std::chrono::steady_clock::duration>(idle_timeout_).count();
  int expired = 0, size = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = sessions_.begin(); it != sessions_.end();) {
      Session& s = *it->second;
      // try_lock: a session in use is not idle, whatever its timestamp says.
      std::unique_lock<std::mutex> busy(s.mutex, std::try_to_lock);
      if (busy.owns_lock() && now - s.last_use.load() > limit) {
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

void SessionStore::StartExpiry() {
  expiry_ = std::thread([this] {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stopping_) {
      stop_cv_.wait_for(lock, std::chrono::seconds(1));
      if (stopping_) break;
      lock.unlock();
      ExpireIdle();
      lock.lock();
    }
  });
}

int SessionStore::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<int>(sessions_.size());
}

}  // namespace vts::server
