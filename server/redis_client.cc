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

// Replies to a connection that has not authenticated as Redis wants (no password given, or a
// password or ACL user that Redis no longer accepts). Redis answers a long command (a script) from
// a client that has not authenticated with "ERR Protocol error: unauthenticated ..." and closes
// the connection.
bool IsAuthError(absl::string_view error) {
  return absl::StartsWith(error, "NOAUTH") || absl::StartsWith(error, "WRONGPASS") ||
         absl::StartsWith(error, "ERR Protocol error: unauthenticated");
}

int HexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// RFC 3986 percent-decoding; false for a '%' not followed by two hex digits.
bool PercentDecode(absl::string_view in, std::string* out) {
  out->clear();
  for (size_t i = 0; i < in.size(); ++i) {
    if (in[i] != '%') {
      out->push_back(in[i]);
      continue;
    }
    if (i + 2 >= in.size()) return false;
    const int high = HexDigit(in[i + 1]), low = HexDigit(in[i + 2]);
    if (high < 0 || low < 0) return false;
    out->push_back(static_cast<char>(high * 16 + low));
    i += 2;
  }
  return true;
}

}  // namespace

void RedisReplyDeleter::operator()(redisReply* reply) const { freeReplyObject(reply); }

std::string RedisAddress::ToString() const {
  return absl::StrCat("redis://", password.empty() ? "" : absl::StrCat(user, ":***@"), host, ":",
                      port, "/", db);
}

std::string RedisAddress::Redact(absl::string_view url) {
  size_t start = url.find("://");
  start = start == absl::string_view::npos ? 0 : start + 3;
  const size_t at = url.rfind('@');
  if (at == absl::string_view::npos || at < start) return std::string(url);
  const absl::string_view userinfo = url.substr(start, at - start);
  const size_t colon = userinfo.find(':');
  return absl::StrCat(url.substr(0, start),
                      colon == absl::string_view::npos
                          ? "***"
                          : absl::StrCat(userinfo.substr(0, colon), ":***"),
                      url.substr(at));
}

absl::StatusOr<RedisAddress> RedisAddress::Parse(absl::string_view url) {
  const std::string shown = Redact(url);
  const auto invalid = [&](absl::string_view why) {
    return absl::InvalidArgumentError(absl::StrCat(
        "'", shown, "': ", why, " (expected redis://[[USER]:PASSWORD@]HOST:PORT[/DB])"));
  };
  if (!absl::ConsumePrefix(&url, "redis://")) return invalid("not a redis:// address");
  RedisAddress address;
  // The last '@' ends the credentials, so an unencoded '@' or '/' in a password still parses.
  if (const size_t at = url.rfind('@'); at != absl::string_view::npos) {
    const absl::string_view userinfo = url.substr(0, at);
    url.remove_prefix(at + 1);
    const size_t colon = userinfo.find(':');
    if (colon == absl::string_view::npos) {
      return invalid("credentials must be :PASSWORD@ or USER:PASSWORD@");
    }
    if (!PercentDecode(userinfo.substr(0, colon), &address.user) ||
        !PercentDecode(userinfo.substr(colon + 1), &address.password)) {
      return invalid("bad percent-encoding in the credentials (write %XX, e.g. %40 for '@')");
    }
    if (address.password.empty()) return invalid("empty password");
  }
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
  // AUTH before anything else on every new connection (a reconnect after a restart included).
  if (!address_.password.empty()) {
    std::vector<const char*> argv = {"AUTH"};
    std::vector<size_t> lens = {4};
    if (!address_.user.empty()) {
      argv.push_back(address_.user.c_str());
      lens.push_back(address_.user.size());
    }
    argv.push_back(address_.password.c_str());
    lens.push_back(address_.password.size());
    RedisReply reply(static_cast<redisReply*>(
        redisCommandArgv(c, static_cast<int>(argv.size()), argv.data(), lens.data())));
    if (reply == nullptr) {
      absl::Status st = unreachable(c->errstr);
      redisFree(c);
      return st;
    }
    if (reply->type == REDIS_REPLY_ERROR) {
      // Redis never echoes the password in its reply (WRONGPASS, or "ERR AUTH <password> called
      // without any password configured" when it has none).
      absl::Status st = absl::UnavailableError(absl::StrCat(
          "session store ", address_.ToString(), " refused the credentials of the session store "
          "URL: ", absl::string_view(reply->str, reply->len)));
      redisFree(c);
      return st;
    }
  }
  if (address_.db != 0) {
    const std::string db = std::to_string(address_.db);
    const char* argv[] = {"SELECT", db.c_str()};
    const size_t lens[] = {6, db.size()};
    RedisReply reply(static_cast<redisReply*>(redisCommandArgv(c, 2, argv, lens)));
    if (reply == nullptr || reply->type == REDIS_REPLY_ERROR) {
      absl::Status st = reply != nullptr && IsAuthError(reply->str)
                            ? absl::UnavailableError(absl::StrCat(
                                  "session store ", address_.ToString(),
                                  " wants credentials the session store URL does not give: ",
                                  reply->str))
                            : unreachable(reply == nullptr ? c->errstr : reply->str);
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
    const bool auth_error =
        reply->type == REDIS_REPLY_ERROR && IsAuthError(absl::string_view(reply->str, reply->len));
    if (auth_error) {
      redisFree(c);  // Redis may have closed it; a later command starts afresh either way
    } else {
      Return(c);
    }
    if (reply->type == REDIS_REPLY_ERROR) {
      const absl::string_view error(reply->str, reply->len);
      if (auth_error) {
        return absl::UnavailableError(absl::StrCat(
            "session store ", address_.ToString(), " refused '", args[0], "' for want of "
            "credentials (", address_.password.empty() ? "the session store URL has no password"
                                                       : "the password or user is not accepted",
            "): ", error));
      }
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
