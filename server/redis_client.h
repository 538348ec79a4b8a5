// File: redis_client.h
// RedisClient: a small pool of blocking hiredis connections to one Redis server, safe to use from
// any thread (each command borrows a connection). Connections are made on demand with short
// timeouts and dropped when broken, so that a restarted or unreachable Redis turns into
// UNAVAILABLE for the calls in between and serving resumes by itself when it is back. Every new
// connection sends AUTH first when the address has a password, so a reconnect after a Redis
// restart authenticates again.
#pragma once

#include <chrono>
#include <memory>
#include <mutex>
#include <string>
#include "absl/strings/string_view.h"
#include <vector>

#include "absl/status/statusor.h"

struct redisContext;
struct redisReply;

namespace vts::server {

// redis://[[USER]:PASSWORD@]HOST[:PORT][/DB]: `:PASSWORD@` for Redis's requirepass (AUTH
// PASSWORD), `USER:PASSWORD@` for an ACL user (AUTH USER PASSWORD). USER and PASSWORD are
// percent-decoded (RFC 3986), so a password with ':', '@', '/' or '%' in it is written %3A, %40,
// %2F, %25. The password never leaves this struct in text: ToString() and every error message
// show it as "***".
struct RedisAddress {
  std::string host;
  int port = 6379;
  int db = 0;
  std::string user;      // empty: Redis's default user
  std::string password;  // empty: no AUTH
  // redis://HOST:PORT/DB, with USER:***@ or :***@ in front of HOST when there are credentials.
  std::string ToString() const;
  // INVALID_ARGUMENT saying what is wrong with `url` (quoted with its credentials redacted).
  static absl::StatusOr<RedisAddress> Parse(absl::string_view url);
  // `url` with everything between "://" and the last '@' but the user name replaced by "***"
  // (the whole of it when there is no ':'): for quoting a URL that may not parse.
  static std::string Redact(absl::string_view url);
};

// A reply, freed with its owner.
struct RedisReplyDeleter {
  void operator()(redisReply* reply) const;
};
using RedisReply = std::unique_ptr<redisReply, RedisReplyDeleter>;

class RedisClient {
 public:
  RedisClient(RedisAddress address, std::chrono::milliseconds timeout);
  ~RedisClient();

  // Runs one command. UNAVAILABLE when Redis cannot be reached or is not ready (loading its data
  // after a restart); INTERNAL for an error reply. A command that fails on a pooled connection
  // Redis closed meanwhile is retried once on a fresh one; every command this service sends is
  // safe to repeat (see redis_session_store.cc).
  absl::StatusOr<RedisReply> Command(const std::vector<absl::string_view>& args);

  const RedisAddress& address() const { return address_; }

 private:
  absl::StatusOr<redisContext*> Connect();
  void Return(redisContext* context);

  const RedisAddress address_;
  const std::chrono::milliseconds timeout_;
  std::mutex mutex_;
  std::vector<redisContext*> idle_;
};

// Helpers over a reply.
bool IsNil(const redisReply& reply);
absl::StatusOr<long long> IntegerOf(const redisReply& reply);

}  // namespace vts::server
