// File: redis_session_store.cc
// The scripts below are the whole protocol. Times come from Redis (TIME), not from the replicas,
// so their clocks need not agree. Every script is safe to run twice (RedisClient retries a
// command once when a pooled connection turns out closed): Create finds its own key, Save
// recognises its own write, Load and Count only refresh.
#include "server/redis_session_store.h"

#include <hiredis/hiredis.h>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "wire/client_text.h"

namespace vts::server {
namespace {

constexpr char kNow[] =
    "local t = redis.call('TIME')\n"
    "local now = tonumber(t[1]) * 1000 + math.floor(tonumber(t[2]) / 1000)\n";

// KEYS: session, index. ARGV: snapshot, tenant, ttl ms, cap. → -1 cap reached, else 1.
const std::string kCreate = absl::StrCat(kNow, R"lua(
redis.call('ZREMRANGEBYSCORE', KEYS[2], '-inf', now - tonumber(ARGV[3]))
if redis.call('EXISTS', KEYS[1]) == 1 then return 1 end
if redis.call('ZCARD', KEYS[2]) >= tonumber(ARGV[4]) then return -1 end
redis.call('HSET', KEYS[1], 'v', 1, 't', ARGV[2], 's', ARGV[1])
redis.call('PEXPIRE', KEYS[1], ARGV[3])
redis.call('ZADD', KEYS[2], now, KEYS[1])
return 1
)lua");

// KEYS: session, index. ARGV: the version this replica holds, ttl ms.
// → nil when gone; {version, tenant} when unchanged; {version, tenant, snapshot} otherwise.
const std::string kLoad = absl::StrCat(R"lua(
local v = redis.call('HGET', KEYS[1], 'v')
if not v then return false end
)lua", kNow, R"lua(
redis.call('PEXPIRE', KEYS[1], ARGV[2])
redis.call('ZADD', KEYS[2], now, KEYS[1])
local t = redis.call('HGET', KEYS[1], 't')
if v == ARGV[1] then return {v, t} end
return {v, t, redis.call('HGET', KEYS[1], 's')}
)lua");

// KEYS: session, index. ARGV: expected version, snapshot, ttl ms.
// → -1 gone, 0 changed by someone else, else the new version.
const std::string kSave = absl::StrCat(R"lua(
local v = redis.call('HGET', KEYS[1], 'v')
if not v then return -1 end
if v ~= ARGV[1] then
  if tonumber(v) == tonumber(ARGV[1]) + 1 and redis.call('HGET', KEYS[1], 's') == ARGV[2] then
    return tonumber(v)
  end
  return 0
end
)lua", kNow, R"lua(
local next = tonumber(v) + 1
redis.call('HSET', KEYS[1], 'v', next, 's', ARGV[2])
redis.call('PEXPIRE', KEYS[1], ARGV[3])
redis.call('ZADD', KEYS[2], now, KEYS[1])
return next
)lua");

// KEYS: session, index. ARGV: tenant. → 1 closed, 0 not found (or another tenant's).
const std::string kClose = R"lua(
local t = redis.call('HGET', KEYS[1], 't')
if not t or t ~= ARGV[1] then return 0 end
redis.call('DEL', KEYS[1])
redis.call('ZREM', KEYS[2], KEYS[1])
return 1
)lua";

// KEYS: index. ARGV: ttl ms. → live sessions.
const std::string kCount = absl::StrCat(kNow, R"lua(
redis.call('ZREMRANGEBYSCORE', KEYS[1], '-inf', now - tonumber(ARGV[1]))
return redis.call('ZCARD', KEYS[1])
)lua");

absl::string_view StringOf(const redisReply& reply) { return {reply.str, reply.len}; }

}  // namespace

RedisSessionStore::RedisSessionStore(RedisAddress address, std::string key_prefix,
                                     int max_sessions, std::chrono::milliseconds idle_timeout,
                                     SessionAgentFactory make_agent)
    : redis_(std::move(address), std::chrono::milliseconds(1000)),
      prefix_(std::move(key_prefix)),
      index_key_(prefix_ + "sessions"),
      max_sessions_(max_sessions),
      idle_timeout_(idle_timeout),
      ttl_ms_(std::to_string(std::max<int64_t>(1, idle_timeout.count()))),
      make_agent_(std::move(make_agent)) {}

RedisSessionStore::~RedisSessionStore() { expiry_.Stop(); }

absl::Status RedisSessionStore::CapReached() {
  if (on_rejected) on_rejected();
  return absl::ResourceExhaustedError(
      absl::StrCat("session cap of ", max_sessions_,
                   " live sessions (across all replicas) reached; close a session or retry later"));
}

std::shared_ptr<SessionSlot> RedisSessionStore::CachedSlot(const std::string& id) {
  std::lock_guard<std::mutex> lock(mutex_);
  Cached& cached = cache_[id];
  if (cached.slot == nullptr) cached.slot = std::make_shared<SessionSlot>();
  cached.last_use = std::chrono::steady_clock::now();
  return cached.slot;
}

void RedisSessionStore::Forget(const std::string& id) {
  std::lock_guard<std::mutex> lock(mutex_);
  cache_.erase(id);
}

absl::StatusOr<SessionLease> RedisSessionStore::Create(Session session) {
  session.id = NewSessionId();
  const std::string key = Key(session.id);
  const std::string snapshot = SerializeSession(session);
  const std::string cap = std::to_string(max_sessions_);
  absl::StatusOr<RedisReply> reply = redis_.Command(
      {"EVAL", kCreate, "2", key, index_key_, snapshot, session.tenant, ttl_ms_, cap});
  if (!reply.ok()) return reply.status();
  absl::StatusOr<long long> created = IntegerOf(**reply);
  if (!created.ok()) return created.status();
  if (*created < 0) return CapReached();
  std::shared_ptr<SessionSlot> slot = CachedSlot(session.id);
  std::unique_lock<std::mutex> lock(slot->mutex);
  slot->session = std::move(session);
  slot->version = 1;
  slot->closed = false;
  if (on_size_changed) {
    if (absl::StatusOr<int> n = Count(); n.ok()) on_size_changed(*n);
  }
  return SessionLease(std::move(slot), std::move(lock));
}

absl::Status RedisSessionStore::CheckRoom() {
  absl::StatusOr<int> n = Count();
  if (!n.ok()) return n.status();
  if (*n >= max_sessions_) return CapReached();
  return absl::OkStatus();
}

absl::StatusOr<SessionLease> RedisSessionStore::Acquire(const std::string& id,
                                                        const std::string& tenant) {
  std::shared_ptr<SessionSlot> slot = CachedSlot(id);
  std::unique_lock<std::mutex> lock(slot->mutex);
  const std::string version = std::to_string(slot->version);
  absl::StatusOr<RedisReply> reply =
      redis_.Command({"EVAL", kLoad, "2", Key(id), index_key_, version, ttl_ms_});
  if (!reply.ok()) return reply.status();
  const redisReply& r = **reply;
  if (IsNil(r)) {
    lock.unlock();
    Forget(id);
    return SessionNotFound(id);
  }
  if (r.type != REDIS_REPLY_ARRAY || r.elements < 2 || r.element[0]->type != REDIS_REPLY_STRING ||
      r.element[1]->type != REDIS_REPLY_STRING) {
    return absl::DataLossError(
        absl::StrCat("stored session ", wire::QuoteClientText(id), " is malformed in Redis"));
  }
  if (StringOf(*r.element[1]) != tenant) return SessionNotFound(id);
  uint64_t stored_version = 0;
  if (!absl::SimpleAtoi(StringOf(*r.element[0]), &stored_version)) {
    return absl::DataLossError(
        absl::StrCat("stored session ", wire::QuoteClientText(id), " has a malformed version"));
  }
  if (r.elements >= 3) {
    if (r.element[2]->type != REDIS_REPLY_STRING) {
      return absl::DataLossError(
          absl::StrCat("stored session ", wire::QuoteClientText(id), " has no snapshot"));
    }
    absl::StatusOr<Session> session = ParseSession(id, StringOf(*r.element[2]), make_agent_);
    if (!session.ok()) {
      slot->version = 0;
      return session.status();
    }
    slot->session = std::move(*session);
    slot->version = stored_version;
  }
  slot->closed = false;
  return SessionLease(std::move(slot), std::move(lock));
}

absl::Status RedisSessionStore::Commit(SessionLease& lease) {
  SessionSlot& slot = lease.slot();
  const std::string expected = std::to_string(slot.version);
  const std::string snapshot = SerializeSession(slot.session);
  absl::StatusOr<RedisReply> reply = redis_.Command(
      {"EVAL", kSave, "2", Key(slot.session.id), index_key_, expected, snapshot, ttl_ms_});
  // Whatever happened, this replica's copy may now differ from the stored one: reload next time.
  slot.version = 0;
  if (!reply.ok()) return reply.status();
  absl::StatusOr<long long> saved = IntegerOf(**reply);
  if (!saved.ok()) return saved.status();
  if (*saved < 0) return SessionNotFound(slot.session.id);
  if (*saved == 0) {
    return absl::AbortedError(absl::StrCat(
        "session ", wire::QuoteClientText(slot.session.id),
        " was changed by another call at the same time; this call's change was discarded (retry "
        "it with expected_step)"));
  }
  slot.version = static_cast<uint64_t>(*saved);
  return absl::OkStatus();
}

absl::Status RedisSessionStore::Close(const std::string& id, const std::string& tenant) {
  absl::StatusOr<RedisReply> reply =
      redis_.Command({"EVAL", kClose, "2", Key(id), index_key_, tenant});
  if (!reply.ok()) return reply.status();
  absl::StatusOr<long long> closed = IntegerOf(**reply);
  if (!closed.ok()) return closed.status();
  if (*closed == 0) return SessionNotFound(id);
  Forget(id);
  if (on_size_changed) {
    if (absl::StatusOr<int> n = Count(); n.ok()) on_size_changed(*n);
  }
  return absl::OkStatus();
}

absl::StatusOr<int> RedisSessionStore::Count() {
  absl::StatusOr<RedisReply> reply = redis_.Command({"EVAL", kCount, "1", index_key_, ttl_ms_});
  if (!reply.ok()) return reply.status();
  absl::StatusOr<long long> n = IntegerOf(**reply);
  if (!n.ok()) return n.status();
  return static_cast<int>(*n);
}

absl::Status RedisSessionStore::Healthy() {
  absl::StatusOr<RedisReply> reply = redis_.Command({"PING"});
  return reply.status();
}

int RedisSessionStore::ExpireIdle() {
  const auto now = std::chrono::steady_clock::now();
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto it = cache_.begin(); it != cache_.end();) {
    std::unique_lock<std::mutex> busy(it->second.slot->mutex, std::try_to_lock);
    if (busy.owns_lock() && now - it->second.last_use > idle_timeout_) {
      busy.unlock();
      it = cache_.erase(it);
    } else {
      ++it;
    }
  }
  return 0;  // Redis expires the sessions themselves (key TTL)
}

void RedisSessionStore::StartExpiry() {
  expiry_.Start(std::chrono::seconds(1), [this] { ExpireIdle(); });
}

}  // namespace vts::server
