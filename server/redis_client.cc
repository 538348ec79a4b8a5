// File: redis_client.cc
#include "server/redis_client.h"

#include <hiredis/hiredis.h>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"

namespace vts::server {
namespace {

timeval ToTimeval(std::chrono::milliseconds ms) {
  return timeval{static_cast<time_t>(ms.count() / 1000),
                 static_cast<suseconds_t>((ms.count() % 1000) * 1000)};
}

// Replies Redis gives while it cannot serve yet (or any more); retrying later helps.
bool IsTransient(absl::string_view error) {
  for (absl::string_view prefix : {"LOADING", "BUSY", "MASTERDOWN", "READONLY", "TRYAGAIN"}) {
    if (absl::StartsWith(error, prefix)) return true;
  }
  return false;
}

}  // namespace

void RedisReplyDeleter::operator()(redisReply* reply) const { freeReplyObject(reply); }

std::string RedisAddress::ToString() const {
  return absl::StrCat("redis://", host, ":", port, "/", db);
}

absl::StatusOr<RedisAddress> RedisAddress::Parse(absl::string_view url) {
  const auto invalid = [&](absl::string_view why) {
    return absl::InvalidArgumentError(
        absl::StrCat("--session_store '", url, "': ", why, " (expected redis://HOST:PORT[/DB])"));
  };
  if (!absl::ConsumePrefix(&url, "redis://")) return invalid("not a redis:// address");
  RedisAddress address;
  std::vector<absl::string_view> path = absl::StrSplit(url, absl::MaxSplits('/', 1));
  if (path.size() == 2 && !absl::SimpleAtoi(path[1], &address.db)) return invalid("bad DB number");
  if (address.db < 0) return invalid("bad DB number");
  const size_t colon = path[0].rfind(':');
  address.host = std::string(path[0].substr(0, colon));
  if (colon != absl::string_view::npos &&
      (!absl::SimpleAtoi(path[0].substr(colon + 1), &address.port) || address.port < 1 ||
       address.port > 65535)) {
    return invalid("bad port");
  }
  if (address.host.empty()) return invalid("no host");
  return address;
}

RedisClient::RedisClient(RedisAddress address, std::chrono::milliseconds timeout)
    : address_(std::move(address)), timeout_(timeout) {}

RedisClient::~RedisClient() {
  for (redisContext* c : idle_) redisFree(c);
}

absl::StatusOr<redisContext*> RedisClient::Connect() {
  redisContext* c = redisConnectWithTimeout(address_.host.c_str(), address_.port, ToTimeval(timeout_));
  const auto unreachable = [&](absl::string_view why) {
    return absl::UnavailableError(
        absl::StrCat("session store ", address_.ToString(), " is unreachable: ", why));
  };
  if (c == nullptr) return unreachable("out of memory");
  if (c->err != 0) {
    absl::Status st = unreachable(c->errstr);
    redisFree(c);
    return st;
  }
  redisSetTimeout(c, ToTimeval(timeout_));
  if (address_.db != 0) {
    const std::string db = std::to_string(address_.db);
    const char* argv[] = {"SELECT", db.c_str()};
    const size_t lens[] = {6, db.size()};
    RedisReply reply(static_cast<redisReply*>(redisCommandArgv(c, 2, argv, lens)));
    if (reply == nullptr || reply->type == REDIS_REPLY_ERROR) {
      absl::Status st = unreachable(reply == nullptr ? c->errstr : reply->str);
      redisFree(c);
      return st;
    }
  }
  return c;
}

void RedisClient::Return(redisContext* context) {
  std::lock_guard<std::mutex> lock(mutex_);
  idle_.push_back(context);
}

absl::StatusOr<RedisReply> RedisClient::Command(const std::vector<absl::string_view>& args) {
  std::vector<const char*> argv;
  std::vector<size_t> lens;
  for (absl::string_view a : args) {
    argv.push_back(a.data());
    lens.push_back(a.size());
  }
  for (int attempt = 0;; ++attempt) {
    redisContext* c = nullptr;
    bool pooled = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!idle_.empty()) {
        c = idle_.back();
        idle_.pop_back();
        pooled = true;
      }
    }
    if (c == nullptr) {
      absl::StatusOr<redisContext*> fresh = Connect();
      if (!fresh.ok()) return fresh.status();
      c = *fresh;
    }
    RedisReply reply(static_cast<redisReply*>(
        redisCommandArgv(c, static_cast<int>(argv.size()), argv.data(), lens.data())));
    if (reply == nullptr) {
      const std::string why = c->errstr;
      redisFree(c);
      if (pooled && attempt == 0) continue;  // closed while idle (e.g. Redis restarted)
      return absl::UnavailableError(
          absl::StrCat("session store ", address_.ToString(), " is unreachable: ", why));
    }
    Return(c);
    if (reply->type == REDIS_REPLY_ERROR) {
      const absl::string_view error(reply->str, reply->len);
      if (IsTransient(error)) {
        return absl::UnavailableError(
            absl::StrCat("session store ", address_.ToString(), " is not ready: ", error));
      }
      return absl::InternalError(absl::StrCat("session store ", address_.ToString(),
                                              " refused '", args[0], "': ", error));
    }
    return reply;
  }
}

bool IsNil(const redisReply& reply) { return reply.type == REDIS_REPLY_NIL; }

absl::StatusOr<long long> IntegerOf(const redisReply& reply) {
  if (reply.type != REDIS_REPLY_INTEGER) {
    return absl::InternalError(absl::StrCat("session store replied type ", reply.type,
                                            " where an integer was expected"));
  }
  return reply.integer;
}

}  // namespace vts::server
