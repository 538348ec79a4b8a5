// File: session_store_test.cc
// The SessionStore contract, one typed suite that every store passes (memory and Redis; a new
// store adds one line to StoreTypes), plus what only a shared store can show: two replicas on
// one Redis see each other's changes, never both apply to one version, and survive Redis trouble.
#include "server/session_store.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <hiredis/hiredis.h>

#include <map>
#include <thread>
#include <vector>

#include "server/memory_session_store.h"
#include "server/redis_session_store.h"
#include "tests/server/store_test_env.h"
#include "tests/testing/redis_server.h"

namespace vts::server {
namespace {

using ::testing::HasSubstr;
using ::testing::MatchesRegex;
using ::testing::Not;
using std::chrono::milliseconds;
using testing::NewTestSession;

// Applies the first observation of an episode through a lease and commits it.
absl::Status ObserveFirst(SessionStore& store, const std::string& id, const std::string& tenant) {
  absl::StatusOr<SessionLease> lease = store.Acquire(id, tenant);
  if (!lease.ok()) return lease.status();
  absl::Status st =
      (*lease)->agent->Observe(std::nullopt, Observation::FromValues(testing::kObservation));
  if (!st.ok()) return st;
  return store.Commit(*lease);
}

struct MemoryStoreMaker {
  std::unique_ptr<SessionStore> Make(int cap, milliseconds idle) {
    return std::make_unique<MemorySessionStore>(cap, idle);
  }
};

struct RedisStoreMaker {
  vts::testing::RedisServer redis;
  std::unique_ptr<SessionStore> Make(int cap, milliseconds idle) {
    return std::make_unique<RedisSessionStore>(*RedisAddress::Parse(redis.url()), "test:", cap,
                                               idle, testing::TestAgentFactory());
  }
};

template <typename Maker>
class SessionStoreTest : public ::testing::Test {
 protected:
  std::unique_ptr<SessionStore> Make(int cap = 8, milliseconds idle = std::chrono::minutes(1)) {
    return maker_.Make(cap, idle);
  }
  std::string CreateSession(SessionStore& store, const std::string& tenant = "",
                            int tenant_cap = 0) {
    absl::StatusOr<SessionLease> lease = store.Create(TenantSession(tenant), tenant_cap);
    EXPECT_TRUE(lease.ok()) << lease.status();
    return lease.ok() ? (*lease)->id : "";
  }
  static Session TenantSession(const std::string& tenant) {
    Session session = NewTestSession("floor/oracle", 7);
    session.tenant = tenant;
    return session;
  }
  Maker maker_;
};

using StoreTypes = ::testing::Types<MemoryStoreMaker, RedisStoreMaker>;
TYPED_TEST_SUITE(SessionStoreTest, StoreTypes);

TYPED_TEST(SessionStoreTest, CommittedChangesAreWhatTheNextCallSees) {
  auto store = this->Make();
  const std::string id = this->CreateSession(*store);
  ASSERT_TRUE(ObserveFirst(*store, id, "").ok());
  absl::StatusOr<SessionLease> lease = store->Acquire(id, "");
  ASSERT_TRUE(lease.ok()) << lease.status();
  EXPECT_TRUE((*lease)->agent->has_observation());
  EXPECT_EQ((*lease)->model, "floor/oracle");
}

TYPED_TEST(SessionStoreTest, IdsAreLongRandomHex) {
  auto store = this->Make();
  const std::string a = this->CreateSession(*store), b = this->CreateSession(*store);
  EXPECT_THAT(a, MatchesRegex("s-[0-9a-f]{32}"));
  EXPECT_NE(a, b);
}

TYPED_TEST(SessionStoreTest, UnknownIdsAreNotFoundAndQuotedShort) {
  auto store = this->Make();
  const std::string huge(1 << 20, 'x');
  const absl::Status st = store->Acquire(huge, "").status();
  EXPECT_EQ(st.code(), absl::StatusCode::kNotFound);
  EXPECT_LT(st.message().size(), 200u);
  EXPECT_THAT(st.message(), HasSubstr("1048576 bytes"));
  const absl::Status forged = store->Acquire("a'}\n{\"x\":1", "").status();
  EXPECT_THAT(forged.message(), Not(HasSubstr("\n")));
  EXPECT_EQ(store->Close("nope", "").code(), absl::StatusCode::kNotFound);
}

TYPED_TEST(SessionStoreTest, AnotherTenantCannotSeeOrCloseASession) {
  auto store = this->Make();
  const std::string id = this->CreateSession(*store, "alice");
  const absl::Status theirs = store->Acquire(id, "bob").status();
  EXPECT_EQ(theirs.code(), absl::StatusCode::kNotFound);
  // Exactly what a session that does not exist gives, so ids cannot be probed.
  EXPECT_EQ(theirs.message(), SessionNotFound(id).message());
  EXPECT_EQ(store->Close(id, "bob").code(), absl::StatusCode::kNotFound);
  EXPECT_TRUE(store->Acquire(id, "alice").ok());
}

TYPED_TEST(SessionStoreTest, TheCapCountsLiveSessions) {
  auto store = this->Make(/*cap=*/2);
  const std::string a = this->CreateSession(*store);
  this->CreateSession(*store);
  EXPECT_EQ(store->Count().value_or(-1), 2);
  EXPECT_EQ(store->CheckRoom("", 0).code(), absl::StatusCode::kResourceExhausted);
  EXPECT_EQ(store->Create(NewTestSession("floor/oracle", 1), 0).status().code(),
            absl::StatusCode::kResourceExhausted);
  ASSERT_TRUE(store->Close(a, "").ok());
  EXPECT_EQ(store->Acquire(a, "").status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(store->Count().value_or(-1), 1);
  EXPECT_TRUE(store->CheckRoom("", 0).ok());
}

TYPED_TEST(SessionStoreTest, ATenantAtItsCapDoesNotStopAnother) {
  auto store = this->Make(/*cap=*/8);
  std::vector<std::string> rejected;
  store->on_rejected = [&rejected](const std::string& tenant) { rejected.push_back(tenant); };
  const std::string first = this->CreateSession(*store, "alice", /*tenant_cap=*/2);
  this->CreateSession(*store, "alice", 2);
  const absl::Status full = store->CheckRoom("alice", 2);
  EXPECT_EQ(full.code(), absl::StatusCode::kResourceExhausted);
  // It names the tenant's own cap, nothing of the fleet's or another tenant's.
  EXPECT_EQ(full.message(),
            "tenant 'alice' has its cap of 2 live sessions; close one of its sessions or retry "
            "later");
  const absl::Status refused = store->Create(this->TenantSession("alice"), 2).status();
  EXPECT_EQ(refused, full);
  EXPECT_EQ(store->Count().value_or(-1), 2);  // the refused one left nothing behind
  EXPECT_EQ(rejected, (std::vector<std::string>{"alice", "alice"}));
  // Bob, with the same cap, and a tenant without a cap of its own are not affected.
  EXPECT_TRUE(store->CheckRoom("bob", 2).ok());
  this->CreateSession(*store, "bob", 2);
  this->CreateSession(*store, "bob", 2);
  this->CreateSession(*store, "carol", 0);
  this->CreateSession(*store, "carol", 0);
  this->CreateSession(*store, "carol", 0);
  EXPECT_EQ(store->CheckRoom("bob", 2).code(), absl::StatusCode::kResourceExhausted);
  // Another tenant's session cannot be closed to make room; alice's own can.
  EXPECT_EQ(store->Close(first, "bob").code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(store->CheckRoom("alice", 2).code(), absl::StatusCode::kResourceExhausted);
  ASSERT_TRUE(store->Close(first, "alice").ok());
  EXPECT_TRUE(store->CheckRoom("alice", 2).ok());
  this->CreateSession(*store, "alice", 2);
  EXPECT_EQ(store->Count().value_or(-1), 7);
}

TYPED_TEST(SessionStoreTest, ExpiryFreesATenantsSlots) {
  // The idle time is long enough that the session is surely still live at the first check, even
  // on a loaded machine (50 ms was not: a CI run expired it before CheckRoom).
  auto store = this->Make(/*cap=*/8, /*idle=*/milliseconds(1500));
  this->CreateSession(*store, "alice", /*tenant_cap=*/1);
  EXPECT_EQ(store->CheckRoom("alice", 1).code(), absl::StatusCode::kResourceExhausted);
  std::this_thread::sleep_for(milliseconds(1900));
  store->ExpireIdle();
  EXPECT_TRUE(store->CheckRoom("alice", 1).ok());
  this->CreateSession(*store, "alice", 1);
}

TYPED_TEST(SessionStoreTest, CountsSessionsByModel) {
  auto store = this->Make();
  EXPECT_TRUE(store->CountByModel().value_or(std::map<std::string, int>{{"x", -1}}).empty());
  const std::string a = this->CreateSession(*store), b = this->CreateSession(*store);
  EXPECT_EQ(store->CountByModel().value_or(std::map<std::string, int>{}),
            (std::map<std::string, int>{{"floor/oracle", 2}}));
  {
    // A Reset that restarts a session may put it on another model.
    absl::StatusOr<SessionLease> lease = store->Acquire(b, "");
    ASSERT_TRUE(lease.ok()) << lease.status();
    (*lease)->model = "floor/other";
    ASSERT_TRUE(store->Commit(*lease).ok());
  }
  EXPECT_EQ(store->CountByModel().value_or(std::map<std::string, int>{}),
            (std::map<std::string, int>{{"floor/oracle", 1}, {"floor/other", 1}}));
  ASSERT_TRUE(store->Close(a, "").ok());
  ASSERT_TRUE(store->Close(b, "").ok());
  EXPECT_EQ(store->CountByModel().value_or(std::map<std::string, int>{}),
            (std::map<std::string, int>{{"floor/oracle", 0}, {"floor/other", 0}}));
}

TYPED_TEST(SessionStoreTest, IdleSessionsExpire) {
  auto store = this->Make(/*cap=*/4, /*idle=*/milliseconds(50));
  const std::string id = this->CreateSession(*store);
  std::this_thread::sleep_for(milliseconds(400));
  store->ExpireIdle();  // memory: the sweep; Redis: the key's TTL has done it already
  EXPECT_EQ(store->Acquire(id, "").status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(store->Count().value_or(-1), 0);
}

TEST(MemorySessionStoreTest, NamesSessionsWithTheIdSourceItIsGiven) {
  int made = 0;
  MemorySessionStore store(4, std::chrono::minutes(1),
                           [&made] { return "s-counted-" + std::to_string(++made); });
  absl::StatusOr<SessionLease> first = store.Create(NewTestSession("floor/oracle", 7), 0);
  ASSERT_TRUE(first.ok()) << first.status();
  EXPECT_EQ((*first)->id, "s-counted-1");
  first = absl::UnknownError("released");
  absl::StatusOr<SessionLease> second = store.Create(NewTestSession("floor/oracle", 7), 0);
  ASSERT_TRUE(second.ok()) << second.status();
  EXPECT_EQ((*second)->id, "s-counted-2");
  second = absl::UnknownError("released");
  EXPECT_TRUE(store.Acquire("s-counted-1", "").ok());
  // By default the ids are random.
  MemorySessionStore random(4, std::chrono::minutes(1));
  absl::StatusOr<SessionLease> lease = random.Create(NewTestSession("floor/oracle", 7), 0);
  ASSERT_TRUE(lease.ok()) << lease.status();
  EXPECT_THAT((*lease)->id, ::testing::MatchesRegex("s-[0-9a-f]{32}"));
}

// --- A shared store: two replicas (two stores with their own caches) on one Redis. ---

class RedisReplicasTest : public ::testing::Test {
 protected:
  std::unique_ptr<RedisSessionStore> Replica() {
    return std::make_unique<RedisSessionStore>(*RedisAddress::Parse(redis_.url()), "test:", 8,
                                               std::chrono::minutes(1),
                                               testing::TestAgentFactory());
  }
  vts::testing::RedisServer redis_{/*persistent=*/true};
};

TEST_F(RedisReplicasTest, ATenantsCapHoldsAcrossReplicas) {
  auto a = Replica(), b = Replica();
  std::string first;
  for (RedisSessionStore* replica : {a.get(), b.get()}) {
    Session session = NewTestSession("floor/oracle", 2);
    session.tenant = "alice";
    absl::StatusOr<SessionLease> lease = replica->Create(std::move(session), /*tenant_cap=*/2);
    ASSERT_TRUE(lease.ok()) << lease.status();
    if (first.empty()) first = (*lease)->id;
  }
  for (RedisSessionStore* replica : {a.get(), b.get()}) {
    const absl::Status full = replica->CheckRoom("alice", 2);
    EXPECT_EQ(full.code(), absl::StatusCode::kResourceExhausted);
    EXPECT_THAT(full.message(), HasSubstr("tenant 'alice' has its cap of 2"));
  }
  EXPECT_TRUE(a->CheckRoom("bob", 2).ok());
  // Closed on one replica, the slot is free on the other.
  ASSERT_TRUE(a->Close(first, "alice").ok());
  EXPECT_TRUE(b->CheckRoom("alice", 2).ok());
}

TEST_F(RedisReplicasTest, AnyReplicaContinuesASessionExactly) {
  auto a = Replica(), b = Replica();
  std::string id;
  {
    absl::StatusOr<SessionLease> lease = a->Create(NewTestSession("floor/oracle", 3), 0);
    ASSERT_TRUE(lease.ok()) << lease.status();
    id = (*lease)->id;
  }
  ASSERT_TRUE(ObserveFirst(*a, id, "").ok());
  // b plans from what a left; a then sees b's random state advanced, exactly.
  planner::PlannerWorkspace ws;
  int b_action = -1;
  agent::AgentState after_b;
  {
    absl::StatusOr<SessionLease> lease = b->Acquire(id, "");
    ASSERT_TRUE(lease.ok()) << lease.status();
    absl::StatusOr<planner::PlanResult> plan = (*lease)->agent->Plan(StopCondition(), ws);
    ASSERT_TRUE(plan.ok());
    b_action = plan->action;
    after_b = (*lease)->agent->state();
    ASSERT_TRUE(b->Commit(*lease).ok());
  }
  absl::StatusOr<SessionLease> lease = a->Acquire(id, "");
  ASSERT_TRUE(lease.ok()) << lease.status();
  EXPECT_EQ((*lease)->agent->state().rng, after_b.rng);
  EXPECT_EQ((*lease)->agent->belief().particles.states, after_b.belief.particles.states);
  EXPECT_GE(b_action, 0);
}

TEST_F(RedisReplicasTest, TwoReplicasRacingOnOneSessionNeverBothApply) {
  auto a = Replica(), b = Replica();
  std::string id;
  {
    absl::StatusOr<SessionLease> lease = a->Create(NewTestSession("floor/oracle", 4), 0);
    ASSERT_TRUE(lease.ok());
    id = (*lease)->id;
  }
  ASSERT_TRUE(ObserveFirst(*a, id, "").ok());
  // Both replicas hold the same version at once, as two calls in flight on two replicas would.
  absl::StatusOr<SessionLease> on_a = a->Acquire(id, ""), on_b = b->Acquire(id, "");
  ASSERT_TRUE(on_a.ok() && on_b.ok());
  const Observation o = Observation::FromValues(testing::kObservation);
  ASSERT_TRUE((*on_a)->agent->Observe(0, o).ok());
  ASSERT_TRUE((*on_b)->agent->Observe(1, o).ok());
  const agent::AgentState winner = (*on_a)->agent->state();
  EXPECT_TRUE(a->Commit(*on_a).ok());
  const absl::Status loser = b->Commit(*on_b);
  EXPECT_EQ(loser.code(), absl::StatusCode::kAborted);
  EXPECT_THAT(loser.message(), HasSubstr("changed by another call"));
  on_a = absl::UnknownError("released");
  on_b = absl::UnknownError("released");
  // Both replicas now agree on the winner's state: one step, the winner's particles.
  for (RedisSessionStore* replica : {a.get(), b.get()}) {
    absl::StatusOr<SessionLease> lease = replica->Acquire(id, "");
    ASSERT_TRUE(lease.ok()) << lease.status();
    EXPECT_EQ((*lease)->agent->belief().step, 1);
    EXPECT_EQ((*lease)->agent->belief().particles.states, winner.belief.particles.states);
  }
}

TEST_F(RedisReplicasTest, ACorruptOrTruncatedSnapshotIsDataLoss) {
  auto a = Replica();
  std::string id;
  {
    absl::StatusOr<SessionLease> lease = a->Create(NewTestSession("floor/oracle", 5), 0);
    ASSERT_TRUE(lease.ok());
    id = (*lease)->id;
  }
  RedisClient raw(*RedisAddress::Parse(redis_.url()), milliseconds(1000));
  absl::StatusOr<RedisReply> stored = raw.Command({"HGET", "test:session:" + id, "s"});
  ASSERT_TRUE(stored.ok());
  const std::string bytes((*stored)->str, (*stored)->len);
  for (const std::string& bad : {std::string("garbage"), bytes.substr(0, bytes.size() / 2),
                                 bytes.substr(0, bytes.size() - 1)}) {
    // A new version, so that even a replica holding the session decodes the stored bytes.
    ASSERT_TRUE(raw.Command({"HSET", "test:session:" + id, "s", bad}).ok());
    ASSERT_TRUE(raw.Command({"HINCRBY", "test:session:" + id, "v", "1"}).ok());
    const absl::Status st = Replica()->Acquire(id, "").status();
    EXPECT_EQ(st.code(), absl::StatusCode::kDataLoss) << bad.size() << " bytes: " << st;
    EXPECT_EQ(a->Acquire(id, "").status().code(), absl::StatusCode::kDataLoss);
  }
}

TEST_F(RedisReplicasTest, RedisDownIsUnavailableAndServingResumesWhenItIsBack) {
  auto a = Replica();
  std::string id;
  {
    absl::StatusOr<SessionLease> lease = a->Create(NewTestSession("floor/oracle", 6), 0);
    ASSERT_TRUE(lease.ok());
    id = (*lease)->id;
  }
  ASSERT_TRUE(ObserveFirst(*a, id, "").ok());
  redis_.Stop();
  const absl::Status down = a->Acquire(id, "").status();
  EXPECT_EQ(down.code(), absl::StatusCode::kUnavailable);
  EXPECT_THAT(down.message(), HasSubstr("unreachable"));
  EXPECT_EQ(a->Healthy().code(), absl::StatusCode::kUnavailable);
  redis_.Start();  // persistence on: the session survives the restart
  EXPECT_TRUE(a->Healthy().ok());
  absl::StatusOr<SessionLease> lease = a->Acquire(id, "");
  ASSERT_TRUE(lease.ok()) << lease.status();
  EXPECT_TRUE((*lease)->agent->has_observation());
}

}  // namespace
}  // namespace vts::server
