// File: redis_session_store.cc
// The scripts below are the whole protocol. Times come from Redis (TIME), not from the replicas,
// so their clocks need not agree. Every script is safe to run twice (RedisClient retries a
// command once when a pooled connection turns out closed): Create finds its own key, Save
// recognises its own write, Load and Count only refresh.
#include "server/redis_session_store.h"

#include <hiredis/hiredis.h>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "core/util/status_macros.h"
#include "wire/client_text.h"

namespace vts::server {
namespace {

constexpr char kNow[] =
    "local t = redis.call('TIME')\n"
    "local now = tonumber(t[1]) * 1000 + math.floor(tonumber(t[2]) / 1000)\n";

// Every session is a member of three sorted sets scored by its last use: all sessions, its
// tenant's and its model's. The scripts that need them get the key prefix as ARGV[1].
constexpr char kTouch[] = R"lua(
local function touch(prefix, key, now)
  local f = redis.call('HMGET', key, 't', 'm')
  redis.call('ZADD', prefix .. 'sessions', now, key)
  redis.call('ZADD', prefix .. 'tenant-sessions:' .. f[1], now, key)
  if f[2] then redis.call('ZADD', prefix .. 'model-sessions:' .. f[2], now, key) end
end
)lua";

// Drops the members that idled past the TTL (their keys are gone), then checks both caps.
// → -1 the fleet's cap reached, -2 the tenant's (tenant_cap 0: none), 1 room.
constexpr char kRoom[] = R"lua(
local function room(prefix, tenant, ttl, cap, tenant_cap, now)
  local all, mine = prefix .. 'sessions', prefix .. 'tenant-sessions:' .. tenant
  redis.call('ZREMRANGEBYSCORE', all, '-inf', now - ttl)
  redis.call('ZREMRANGEBYSCORE', mine, '-inf', now - ttl)
  if redis.call('ZCARD', all) >= cap then return -1 end
  if tenant_cap > 0 and redis.call('ZCARD', mine) >= tenant_cap then return -2 end
  return 1
end
)lua";

// ARGV: prefix, tenant, ttl ms, cap, tenant cap. → as room().
const std::string kCheckRoom = absl::StrCat(kNow, kRoom, R"lua(
return room(ARGV[1], ARGV[2], tonumber(ARGV[3]), tonumber(ARGV[4]), tonumber(ARGV[5]), now)
)lua");

// KEYS: session. ARGV: prefix, snapshot, tenant, model, ttl ms, cap, tenant cap.
// → as room(), 1 when created.
const std::string kCreate = absl::StrCat(kNow, kTouch, kRoom, R"lua(
if redis.call('EXISTS', KEYS[1]) == 1 then return 1 end
local ok = room(ARGV[1], ARGV[3], tonumber(ARGV[5]), tonumber(ARGV[6]), tonumber(ARGV[7]), now)
if ok < 0 then return ok end
redis.call('HSET', KEYS[1], 'v', 1, 't', ARGV[3], 'm', ARGV[4], 's', ARGV[2])
redis.call('PEXPIRE', KEYS[1], ARGV[5])
redis.call('SADD', ARGV[1] .. 'models', ARGV[4])
touch(ARGV[1], KEYS[1], now)
return 1
)lua");

// KEYS: session. ARGV: prefix, the version this replica holds, ttl ms, tenant.
// → nil when gone; {version, tenant} when unchanged or another tenant's (then nothing is
// refreshed); {version, tenant, snapshot} otherwise.
const std::string kLoad = absl::StrCat(R"lua(
local f = redis.call('HMGET', KEYS[1], 'v', 't')
if not f[1] then return false end
if f[2] ~= ARGV[4] then return {f[1], f[2]} end
)lua", kNow, kTouch, R"lua(
redis.call('PEXPIRE', KEYS[1], ARGV[3])
touch(ARGV[1], KEYS[1], now)
if f[1] == ARGV[2] then return {f[1], f[2]} end
return {f[1], f[2], redis.call('HGET', KEYS[1], 's')}
)lua");

// KEYS: session. ARGV: prefix, expected version, snapshot, ttl ms, model (a restarting Reset may
// change it). → -1 gone, 0 changed by someone else, else the new version.
const std::string kSave = absl::StrCat(R"lua(
local f = redis.call('HMGET', KEYS[1], 'v', 'm')
local v = f[1]
if not v then return -1 end
if v ~= ARGV[2] then
  if tonumber(v) == tonumber(ARGV[2]) + 1 and redis.call('HGET', KEYS[1], 's') == ARGV[3] then
    return tonumber(v)
  end
  return 0
end
)lua", kNow, kTouch, R"lua(
if f[2] ~= ARGV[5] then
  if f[2] then redis.call('ZREM', ARGV[1] .. 'model-sessions:' .. f[2], KEYS[1]) end
  redis.call('SADD', ARGV[1] .. 'models', ARGV[5])
end
local next = tonumber(v) + 1
redis.call('HSET', KEYS[1], 'v', next, 'm', ARGV[5], 's', ARGV[3])
redis.call('PEXPIRE', KEYS[1], ARGV[4])
touch(ARGV[1], KEYS[1], now)
return next
)lua");

// KEYS: session. ARGV: prefix, tenant. → 1 closed, 0 not found (or another tenant's).
const std::string kClose = R"lua(
local f = redis.call('HMGET', KEYS[1], 't', 'm')
if not f[1] or f[1] ~= ARGV[2] then return 0 end
redis.call('DEL', KEYS[1])
redis.call('ZREM', ARGV[1] .. 'sessions', KEYS[1])
redis.call('ZREM', ARGV[1] .. 'tenant-sessions:' .. f[1], KEYS[1])
if f[2] then redis.call('ZREM', ARGV[1] .. 'model-sessions:' .. f[2], KEYS[1]) end
return 1
)lua";

// ARGV: prefix, ttl ms. → live sessions.
const std::string kCount = absl::StrCat(kNow, R"lua(
redis.call('ZREMRANGEBYSCORE', ARGV[1] .. 'sessions', '-inf', now - tonumber(ARGV[2]))
return redis.call('ZCARD', ARGV[1] .. 'sessions')
)lua");

// ARGV: prefix, ttl ms. → {model, live sessions, model, ...} for every model that had a session.
const std::string kCountByModel = absl::StrCat(kNow, R"lua(
local out = {}
for _, m in ipairs(redis.call('SMEMBERS', ARGV[1] .. 'models')) do
  local key = ARGV[1] .. 'model-sessions:' .. m
  redis.call('ZREMRANGEBYSCORE', key, '-inf', now - tonumber(ARGV[2]))
  out[#out + 1] = m
  out[#out + 1] = redis.call('ZCARD', key)
end
return out
)lua");

absl::string_view StringOf(const redisReply& reply) { return {reply.str, reply.len}; }

}  // namespace

RedisSessionStore::RedisSessionStore(RedisAddress address, std::string key_prefix,
                                     int max_sessions, std::chrono::milliseconds idle_timeout,
                                     SessionAgentFactory make_agent)
    : redis_(std::move(address), std::chrono::milliseconds(1000)),
      prefix_(std::move(key_prefix)),
      max_sessions_(max_sessions),
      idle_timeout_(idle_timeout),
      ttl_ms_(std::to_string(std::max<int64_t>(1, idle_timeout.count()))),
      make_agent_(std::move(make_agent)) {}

RedisSessionStore::~RedisSessionStore() { expiry_.Stop(); }

absl::Status RedisSessionStore::RoomStatus(long long room, const std::string& tenant,
                                           int tenant_cap) {
  if (room >= 0) return absl::OkStatus();
  if (on_rejected) on_rejected(tenant);
  if (room == -2) return TenantCapReached(tenant, tenant_cap);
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

absl::StatusOr<SessionLease> RedisSessionStore::Create(Session session, int tenant_cap) {
  session.id = NewSessionId();
  const std::string key = Key(session.id);
  const std::string snapshot = SerializeSession(session);
  absl::StatusOr<RedisReply> reply = redis_.Command(
      {"EVAL", kCreate, "1", key, prefix_, snapshot, session.tenant, session.model, ttl_ms_,
       std::to_string(max_sessions_), std::to_string(std::max(0, tenant_cap))});
  if (!reply.ok()) return reply.status();
  absl::StatusOr<long long> created = IntegerOf(**reply);
  if (!created.ok()) return created.status();
  VTS_RETURN_IF_ERROR(RoomStatus(*created, session.tenant, tenant_cap));
  std::shared_ptr<SessionSlot> slot = CachedSlot(session.id);
  std::unique_lock<std::mutex> lock(slot->mutex);
  slot->session = std::move(session);
  slot->version = 1;
  slot->closed = false;
  return SessionLease(std::move(slot), std::move(lock));
}

absl::Status RedisSessionStore::CheckRoom(const std::string& tenant, int tenant_cap) {
  absl::StatusOr<RedisReply> reply =
      redis_.Command({"EVAL", kCheckRoom, "0", prefix_, tenant, ttl_ms_,
                      std::to_string(max_sessions_), std::to_string(std::max(0, tenant_cap))});
  if (!reply.ok()) return reply.status();
  absl::StatusOr<long long> room = IntegerOf(**reply);
  if (!room.ok()) return room.status();
  return RoomStatus(*room, tenant, tenant_cap);
}

absl::StatusOr<SessionLease> RedisSessionStore::Acquire(const std::string& id,
                                                        const std::string& tenant) {
  std::shared_ptr<SessionSlot> slot = CachedSlot(id);
  std::unique_lock<std::mutex> lock(slot->mutex);
  const std::string version = std::to_string(slot->version);
  absl::StatusOr<RedisReply> reply =
      redis_.Command({"EVAL", kLoad, "1", Key(id), prefix_, version, ttl_ms_, tenant});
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
      {"EVAL", kSave, "1", Key(slot.session.id), prefix_, expected, snapshot, ttl_ms_,
       slot.session.model});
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
      redis_.Command({"EVAL", kClose, "1", Key(id), prefix_, tenant});
  if (!reply.ok()) return reply.status();
  absl::StatusOr<long long> closed = IntegerOf(**reply);
  if (!closed.ok()) return closed.status();
  if (*closed == 0) return SessionNotFound(id);
  Forget(id);
  return absl::OkStatus();
}

absl::StatusOr<int> RedisSessionStore::Count() {
  absl::StatusOr<RedisReply> reply = redis_.Command({"EVAL", kCount, "0", prefix_, ttl_ms_});
  if (!reply.ok()) return reply.status();
  absl::StatusOr<long long> n = IntegerOf(**reply);
  if (!n.ok()) return n.status();
  return static_cast<int>(*n);
}

absl::StatusOr<std::map<std::string, int>> RedisSessionStore::CountByModel() {
  absl::StatusOr<RedisReply> reply = redis_.Command({"EVAL", kCountByModel, "0", prefix_, ttl_ms_});
  if (!reply.ok()) return reply.status();
  const redisReply& r = **reply;
  if (r.type != REDIS_REPLY_ARRAY || r.elements % 2 != 0) {
    return absl::DataLossError("the per-model session counts in Redis are malformed");
  }
  std::map<std::string, int> counts;
  for (size_t i = 0; i < r.elements; i += 2) {
    absl::StatusOr<long long> n = IntegerOf(*r.element[i + 1]);
    if (r.element[i]->type != REDIS_REPLY_STRING || !n.ok()) {
      return absl::DataLossError("the per-model session counts in Redis are malformed");
    }
    counts[std::string(StringOf(*r.element[i]))] = static_cast<int>(*n);
  }
  return counts;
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
  expiry_.Start(std::chrono::seconds(1), [this] {
    ExpireIdle();
    if (on_counts_changed) on_counts_changed();
  });
}

}  // namespace vts::server
