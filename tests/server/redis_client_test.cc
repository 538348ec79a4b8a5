// File: redis_client_test.cc
// Session-store URLs (RedisAddress): what parses, what is refused and how, and that a password
// never shows in ToString() or an error message. Then a real redis-server with --requirepass:
// the store works with the right password (also as an ACL user, and again after Redis restarts,
// since every new connection authenticates), and a wrong or missing one is UNAVAILABLE for every
// operation, with a message that says so, and leaves what is stored untouched.
#include "server/redis_client.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <hiredis/hiredis.h>

#include "server/redis_session_store.h"
#include "tests/server/store_test_env.h"
#include "tests/testing/redis_server.h"

namespace vts::server {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using std::chrono::milliseconds;
using testing::NewTestSession;

TEST(RedisAddressTest, ParsesUrlsAndSaysWhatIsWrong) {
  absl::StatusOr<RedisAddress> a = RedisAddress::Parse("redis://10.0.0.2:6380/3");
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(a->host, "10.0.0.2");
  EXPECT_EQ(a->port, 6380);
  EXPECT_EQ(a->db, 3);
  EXPECT_EQ(a->user, "");
  EXPECT_EQ(a->password, "");
  EXPECT_EQ(a->ToString(), "redis://10.0.0.2:6380/3");
  EXPECT_EQ(RedisAddress::Parse("redis://h")->port, 6379);
  EXPECT_THAT(RedisAddress::Parse("http://h:1").status().message(), HasSubstr("not a redis://"));
  EXPECT_THAT(RedisAddress::Parse("redis://h:99999").status().message(), HasSubstr("bad port"));
  EXPECT_THAT(RedisAddress::Parse("redis://h:1/x").status().message(), HasSubstr("bad DB"));
  EXPECT_THAT(RedisAddress::Parse("redis://:1").status().message(), HasSubstr("no host"));
}

TEST(RedisAddressTest, ParsesAPasswordAndAnAclUser) {
  absl::StatusOr<RedisAddress> a = RedisAddress::Parse("redis://:s3cret-pw@redis:6379/2");
  ASSERT_TRUE(a.ok()) << a.status();
  EXPECT_EQ(a->user, "");
  EXPECT_EQ(a->password, "s3cret-pw");
  EXPECT_EQ(a->host, "redis");
  EXPECT_EQ(a->port, 6379);
  EXPECT_EQ(a->db, 2);
  EXPECT_EQ(a->ToString(), "redis://:***@redis:6379/2");

  absl::StatusOr<RedisAddress> acl = RedisAddress::Parse("redis://vts:s3cret-pw@10.0.0.2");
  ASSERT_TRUE(acl.ok()) << acl.status();
  EXPECT_EQ(acl->user, "vts");
  EXPECT_EQ(acl->password, "s3cret-pw");
  EXPECT_EQ(acl->host, "10.0.0.2");
  EXPECT_EQ(acl->ToString(), "redis://vts:***@10.0.0.2:6379/0");

  // Percent-encoded (RFC 3986) credentials; an unencoded '@' or '/' in the password still parses,
  // since the last '@' ends the credentials.
  EXPECT_EQ(RedisAddress::Parse("redis://a%20b:p%40ss%3Aw%2Fd%25@h:1")->password, "p@ss:w/d%");
  EXPECT_EQ(RedisAddress::Parse("redis://a%20b:p%40ss%3Aw%2Fd%25@h:1")->user, "a b");
  absl::StatusOr<RedisAddress> raw = RedisAddress::Parse("redis://:p@ss/w:d@h:7/1");
  ASSERT_TRUE(raw.ok()) << raw.status();
  EXPECT_EQ(raw->password, "p@ss/w:d");
  EXPECT_EQ(raw->host, "h");
  EXPECT_EQ(raw->port, 7);
  EXPECT_EQ(raw->db, 1);
}

TEST(RedisAddressTest, BadUrlsAreRefusedWithoutShowingThePassword) {
  const struct {
    const char* url;
    const char* why;
    const char* shown;  // how the message quotes the URL
  } cases[] = {
      {"redis://hunter2hunter2@h:1", "credentials must be :PASSWORD@ or USER:PASSWORD@",
       "'redis://***@h:1'"},
      {"redis://:@h:1", "empty password", "'redis://:***@h:1'"},
      {"redis://vts:@h:1", "empty password", "'redis://vts:***@h:1'"},
      {"redis://:hunter2%zzhunter2@h:1", "bad percent-encoding", "'redis://:***@h:1'"},
      {"redis://:hunter2hunter2%4@h:1", "bad percent-encoding", "'redis://:***@h:1'"},
      {"redis://:hunter2hunter2@h:99999", "bad port", "'redis://:***@h:99999'"},
      {"redis://vts:hunter2hunter2@h:1/x", "bad DB", "'redis://vts:***@h:1/x'"},
      {"redis://:hunter2/hunter2@h:1/x", "bad DB", "'redis://:***@h:1/x'"},
      {"redis://:hunter2hunter2@", "no host", "'redis://:***@'"},
      {"rediss://:hunter2hunter2@h:1", "not a redis:// address", "'rediss://:***@h:1'"},
      {"redis:hunter2hunter2@h:1", "not a redis:// address", "'redis:***@h:1'"},
  };
  for (const auto& c : cases) {
    const absl::StatusOr<RedisAddress> parsed = RedisAddress::Parse(c.url);
    ASSERT_FALSE(parsed.ok()) << c.url;
    EXPECT_EQ(parsed.status().code(), absl::StatusCode::kInvalidArgument) << c.url;
    EXPECT_THAT(parsed.status().message(), HasSubstr(c.why)) << c.url;
    EXPECT_THAT(parsed.status().message(), HasSubstr(c.shown)) << c.url;
    EXPECT_THAT(parsed.status().message(), HasSubstr("expected redis://[[USER]:PASSWORD@]HOST"));
    EXPECT_THAT(parsed.status().message(), Not(HasSubstr("hunter2"))) << c.url;
  }
}

TEST(RedisAddressTest, RedactHidesTheCredentialsOfAnyUrl) {
  EXPECT_EQ(RedisAddress::Redact("redis://h:1"), "redis://h:1");
  EXPECT_EQ(RedisAddress::Redact("redis://u:p@h:1"), "redis://u:***@h:1");
  EXPECT_EQ(RedisAddress::Redact("redis://p@h:1"), "redis://***@h:1");
  EXPECT_EQ(RedisAddress::Redact("redis://:p@p@h:1"), "redis://:***@h:1");
  EXPECT_EQ(RedisAddress::Redact("x://:p/q@h"), "x://:***@h");
  EXPECT_EQ(RedisAddress::Redact("p@h"), "***@h");
}

// --- A real redis-server with --requirepass. ---

constexpr char kPassword[] = "right-password-4f1c9a";

class RedisPasswordTest : public ::testing::Test {
 protected:
  std::string Url(const std::string& credentials) const {
    return "redis://" + credentials + "127.0.0.1:" + std::to_string(redis_.port());
  }
  std::unique_ptr<RedisSessionStore> Store(const std::string& url) {
    absl::StatusOr<RedisAddress> address = RedisAddress::Parse(url);
    EXPECT_TRUE(address.ok()) << address.status();
    return std::make_unique<RedisSessionStore>(*address, "test:", 8, std::chrono::minutes(1),
                                               testing::TestAgentFactory());
  }
  // What Redis holds, read with the right password.
  std::map<std::string, std::string> Stored() {
    RedisClient raw(*RedisAddress::Parse(redis_.url()), milliseconds(1000));
    std::map<std::string, std::string> out;
    absl::StatusOr<RedisReply> keys = raw.Command({"KEYS", "*"});
    EXPECT_TRUE(keys.ok()) << keys.status();
    if (!keys.ok()) return out;
    for (size_t i = 0; i < (*keys)->elements; ++i) {
      const std::string key((*keys)->element[i]->str, (*keys)->element[i]->len);
      absl::StatusOr<RedisReply> dump = raw.Command({"DUMP", key});
      EXPECT_TRUE(dump.ok()) << dump.status();
      // DUMP's bytes hold the value, not the TTL: equal dumps, equal contents.
      if (dump.ok()) out[key] = std::string((*dump)->str, (*dump)->len);
    }
    return out;
  }
  vts::testing::RedisServer redis_{/*persistent=*/true, kPassword};
};

TEST_F(RedisPasswordTest, TheRightPasswordServesAndAuthenticatesAgainAfterARestart) {
  EXPECT_THAT(redis_.url(), HasSubstr(kPassword));
  auto store = Store(redis_.url());
  ASSERT_TRUE(store->Healthy().ok()) << store->Healthy();
  std::string id;
  {
    absl::StatusOr<SessionLease> lease = store->Create(NewTestSession("floor/oracle", 3), 0);
    ASSERT_TRUE(lease.ok()) << lease.status();
    id = (*lease)->id;
  }
  {
    absl::StatusOr<SessionLease> lease = store->Acquire(id, "");
    ASSERT_TRUE(lease.ok()) << lease.status();
    ASSERT_TRUE(
        (*lease)->agent->Observe(std::nullopt, Observation::FromValues(testing::kObservation)).ok());
    ASSERT_TRUE(store->Commit(*lease).ok());
  }
  // The default user named explicitly (AUTH default PASSWORD), as an ACL user is.
  auto as_default = Store(Url(std::string("default:") + kPassword + "@"));
  EXPECT_EQ(as_default->Count().value_or(-1), 1);
  // A restart drops every pooled connection: the new ones authenticate again.
  redis_.Restart();
  EXPECT_TRUE(store->Healthy().ok()) << store->Healthy();
  absl::StatusOr<SessionLease> lease = store->Acquire(id, "");
  ASSERT_TRUE(lease.ok()) << lease.status();
  EXPECT_TRUE((*lease)->agent->has_observation());
}

TEST_F(RedisPasswordTest, AWrongOrMissingPasswordIsUnavailableAndChangesNothing) {
  auto good = Store(redis_.url());
  std::string id;
  {
    absl::StatusOr<SessionLease> lease = good->Create(NewTestSession("floor/oracle", 4), 0);
    ASSERT_TRUE(lease.ok()) << lease.status();
    id = (*lease)->id;
  }
  const std::map<std::string, std::string> before = Stored();
  ASSERT_FALSE(before.empty());

  const struct {
    std::string credentials;
    const char* says;
  } bad[] = {
      {"", "the session store URL has no password"},
      {":wrong-password-77aa@", "refused the credentials"},
      {"nobody:wrong-password-77aa@", "refused the credentials"},
      {std::string("nobody:") + kPassword + "@", "refused the credentials"},
  };
  for (const auto& b : bad) {
    SCOPED_TRACE(b.credentials);
    auto store = Store(Url(b.credentials));
    std::vector<absl::Status> results = {
        store->Healthy(),
        store->Create(NewTestSession("floor/oracle", 5), 0).status(),
        store->CheckRoom("", 0),
        store->Acquire(id, "").status(),
        store->Close(id, ""),
        store->Count().status(),
        store->CountByModel().status(),
    };
    for (const absl::Status& st : results) {
      EXPECT_EQ(st.code(), absl::StatusCode::kUnavailable) << st;
      EXPECT_THAT(st.message(), HasSubstr(b.says));
      EXPECT_THAT(st.message(), HasSubstr("session store redis://"));
      EXPECT_THAT(st.message(), Not(HasSubstr("wrong-password")));
      EXPECT_THAT(st.message(), Not(HasSubstr(kPassword)));
    }
  }
  // Nothing was written: the same keys with the same contents, and the session serves as before.
  EXPECT_EQ(Stored(), before);
  EXPECT_EQ(good->Count().value_or(-1), 1);
  absl::StatusOr<SessionLease> lease = good->Acquire(id, "");
  ASSERT_TRUE(lease.ok()) << lease.status();
  EXPECT_FALSE((*lease)->agent->has_observation());
}

// A password given to a Redis that has none: refused by Redis, UNAVAILABLE here.
TEST(RedisNoPasswordTest, APasswordForARedisWithoutOneIsUnavailable) {
  vts::testing::RedisServer redis;
  RedisClient client(*RedisAddress::Parse("redis://:some-password-123@127.0.0.1:" +
                                          std::to_string(redis.port())),
                     milliseconds(1000));
  const absl::Status st = client.Command({"PING"}).status();
  EXPECT_EQ(st.code(), absl::StatusCode::kUnavailable) << st;
  EXPECT_THAT(st.message(), HasSubstr("refused the credentials"));
  EXPECT_THAT(st.message(), Not(HasSubstr("some-password")));
}

}  // namespace
}  // namespace vts::server
