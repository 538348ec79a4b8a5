// File: replicas_test.cc
// The service over a shared store, in one process: two in-process replicas on one real Redis,
// a client that alternates between them, and the safe-retry protocol (expected_step) on both
// stores. Process-level failover (kill -9, rolling restarts, a proxy): tests/client/fleet_harness.py.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "server/redis_session_store.h"
#include "tests/server/rpc_helpers.h"
#include "tests/server/test_server.h"
#include "tests/testing/redis_server.h"

namespace vts::server {
namespace {

using namespace testing;  // NOLINT: the test helpers

StoreFactory RedisStore(const vts::testing::RedisServer& redis) {
  return [url = redis.url()](SessionAgentFactory make_agent) {
    return std::make_unique<RedisSessionStore>(*RedisAddress::Parse(url), "replicas:", 16,
                                               std::chrono::minutes(1), std::move(make_agent));
  };
}

grpc::Status ObserveAndPlan(v1::PlannerService::Stub& stub, const std::string& id,
                            std::optional<int> action, std::optional<int> expected_step,
                            v1::ObserveAndPlanResponse* resp) {
  grpc::ClientContext ctx;
  v1::ObserveAndPlanRequest req;
  req.set_session_id(id);
  if (action) req.set_executed_action(*action);
  if (expected_step) req.set_expected_step(*expected_step);
  *req.mutable_observation() = Vector(kObservation);
  return stub.ObserveAndPlan(&ctx, req, resp);
}

// The actions of `steps` decisions, each call sent to stubs[t % stubs.size()].
std::vector<int> Episode(const std::vector<v1::PlannerService::Stub*>& stubs, uint64_t seed,
                         int steps) {
  const std::string id = Reset(*stubs[0], seed);
  std::vector<int> actions;
  std::optional<int> action;
  int step = 0;
  for (int t = 0; t < steps; ++t) {
    v1::ObserveAndPlanResponse resp;
    const grpc::Status st = ObserveAndPlan(*stubs[t % stubs.size()], id, action, step, &resp);
    EXPECT_TRUE(st.ok()) << st.error_message();
    EXPECT_FALSE(resp.observe().replayed());
    step = resp.observe().step();
    action = resp.plan().action();
    actions.push_back(*action);
  }
  return actions;
}

TEST(ReplicasTest, AnyReplicaServesAnySessionWithTheSameDecisions) {
  vts::testing::RedisServer redis;
  InProcessServer alone;
  InProcessServer a(InProcessServer::DefaultOptions(), true, RedisStore(redis));
  InProcessServer b(InProcessServer::DefaultOptions(), true, RedisStore(redis));
  const std::vector<int> expected = Episode({&alone.stub()}, 17, 8);
  EXPECT_EQ(Episode({&a.stub(), &b.stub()}, 17, 8), expected);
  EXPECT_EQ(Episode({&b.stub()}, 17, 8), expected);
}

// expected_step on both stores: a retry of an applied call is answered from the record, a call
// for another step is refused, and neither changes the session.
class SafeRetryTest : public ::testing::TestWithParam<bool> {
 protected:
  void SetUp() override {
    server_ = std::make_unique<InProcessServer>(InProcessServer::DefaultOptions(), true,
                                                GetParam() ? RedisStore(redis_) : nullptr);
  }
  vts::testing::RedisServer redis_;
  std::unique_ptr<InProcessServer> server_;
};

TEST_P(SafeRetryTest, ARetriedCallIsAnsweredNotAppliedTwice) {
  auto& stub = server_->stub();
  const std::string id = Reset(stub, 3);
  v1::ObserveAndPlanResponse first, again;
  ASSERT_TRUE(ObserveAndPlan(stub, id, std::nullopt, 0, &first).ok());
  ASSERT_TRUE(ObserveAndPlan(stub, id, first.plan().action(), 0, &first).ok());  // step 1 now
  const v1::GetBeliefResponse before = Belief(stub, id);
  ASSERT_TRUE(ObserveAndPlan(stub, id, first.plan().action(), 0, &again).ok());  // same call
  EXPECT_TRUE(again.observe().replayed());
  EXPECT_EQ(again.plan().action(), first.plan().action());
  EXPECT_EQ(again.observe().step(), 1);
  ExpectSameBelief(before, Belief(stub, id));
  // The same step with another action is another call: refused, nothing applied.
  v1::ObserveAndPlanResponse other;
  const int different = (first.plan().action() + 1) % 8;
  ExpectCode(ObserveAndPlan(stub, id, different, 0, &other), grpc::StatusCode::FAILED_PRECONDITION,
             "expected_step is 0 but the session is at step 1");
  ExpectCode(ObserveAndPlan(stub, id, different, 5, &other), grpc::StatusCode::FAILED_PRECONDITION,
             "expected_step is 5");
  ExpectSameBelief(before, Belief(stub, id));
  // The next step goes on normally.
  v1::ObserveAndPlanResponse next;
  ASSERT_TRUE(ObserveAndPlan(stub, id, first.plan().action(), 1, &next).ok());
  EXPECT_FALSE(next.observe().replayed());
  EXPECT_EQ(next.observe().step(), 2);
}

INSTANTIATE_TEST_SUITE_P(BothStores, SafeRetryTest, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "Redis" : "Memory"; });

}  // namespace
}  // namespace vts::server
