// File: session_snapshot_test.cc
// A session saved and restored continues bit-identically, for both domains and for the oracle
// and learned models; every damaged snapshot is DATA_LOSS, never a crash or a different session.
#include "server/session_snapshot.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/eval/environment.h"
#include "core/domain/domain_factory.h"
#include "tests/server/store_test_env.h"

namespace vts::server {
namespace {

// The built-in domains' moves are deterministic and draw nothing from their Rng.
Rng move_rng(0);

using ::testing::HasSubstr;
using testing::NewTestSession;
using testing::TestAgentFactory;

const std::string kModels = VTS_SOURCE_DIR "/models";

// One decision of `session` on the observation of `state`: observe, then plan.
int Decide(Session& session, std::optional<int> action, const Observation& o,
           planner::PlannerWorkspace& ws) {
  EXPECT_TRUE(session.agent->Observe(action, o).ok());
  absl::StatusOr<planner::PlanResult> plan = session.agent->Plan(StopCondition(), ws);
  EXPECT_TRUE(plan.ok()) << plan.status();
  return plan.ok() ? plan->action : -1;
}

void ExpectRoundTripIsExact(const std::string& model, int steps_before, int steps_after) {
  SCOPED_TRACE(model);
  Session original = NewTestSession(model, 21, kModels);
  ASSERT_NE(original.agent, nullptr);
  const domain::Domain& domain = original.agent->domain();
  Rng env_rng(99);
  StateMatrix start;
  domain.SampleInitialStates(env_rng, 1, start);
  Eigen::RowVectorXf state = start.row(0);
  planner::PlannerWorkspace ws;
  std::optional<int> action;
  for (int t = 0; t < steps_before; ++t) {
    const int a = Decide(original, action, domain.Sense(state, env_rng), ws);
    domain.Step(state, a, move_rng);
    action = a;
  }
  original.last_call = AppliedCall{steps_before, 0x1234, "stored reply"};
  const std::string bytes = SerializeSession(original);
  absl::StatusOr<Session> restored = ParseSession("s-test", bytes, TestAgentFactory(kModels));
  ASSERT_TRUE(restored.ok()) << restored.status();
  EXPECT_EQ(SerializeSession(*restored), bytes);
  ASSERT_TRUE(restored->last_call.has_value());
  EXPECT_EQ(restored->last_call->response, "stored reply");
  for (int t = 0; t < steps_after; ++t) {
    const Observation o = domain.Sense(state, env_rng);
    const int a = Decide(original, action, o, ws);
    const int b = Decide(*restored, action, o, ws);
    ASSERT_EQ(a, b) << "step " << t;
    domain.Step(state, a, move_rng);
    action = a;
  }
  EXPECT_EQ(restored->agent->belief().particles.states, original.agent->belief().particles.states);
  EXPECT_EQ(restored->agent->state().rng, original.agent->state().rng);
}

TEST(SessionSnapshotTest, FloorOracleRoundTripIsExact) { ExpectRoundTripIsExact("floor/oracle", 4, 8); }
TEST(SessionSnapshotTest, FloorLearnedRoundTripIsExact) { ExpectRoundTripIsExact("floor/v1", 3, 4); }
TEST(SessionSnapshotTest, LightDarkLearnedRoundTripIsExact) {
  ExpectRoundTripIsExact("lightdark/v3", 3, 3);
}

TEST(SessionSnapshotTest, ASessionBeforeItsFirstObservationRoundTrips) {
  Session fresh = NewTestSession("floor/oracle", 2);
  absl::StatusOr<Session> restored =
      ParseSession("s-test", SerializeSession(fresh), TestAgentFactory());
  ASSERT_TRUE(restored.ok()) << restored.status();
  EXPECT_FALSE(restored->agent->has_observation());
}

// An episode the client keeps going past the domain's step limit is still a session the store
// must hand back (the agent does not stop at max_steps).
TEST(SessionSnapshotTest, ASessionPastTheStepLimitRoundTrips) {
  Session session = NewTestSession("floor/oracle", 2);
  const Observation o = Observation::FromValues(testing::kObservation);
  ASSERT_TRUE(session.agent->Observe(std::nullopt, o).ok());
  const int limit = session.agent->domain().spec().max_steps;
  for (int t = 0; t <= limit; ++t) ASSERT_TRUE(session.agent->Observe(0, o).ok());
  ASSERT_EQ(session.agent->belief().step, limit + 1);
  absl::StatusOr<Session> restored =
      ParseSession("s-test", SerializeSession(session), TestAgentFactory());
  ASSERT_TRUE(restored.ok()) << restored.status();
  EXPECT_EQ(restored->agent->belief().step, limit + 1);
}

// Found by fuzz_session: finite but huge values overflowed floor/v1's encoder, the session kept
// infinite features and could no longer be restored.
TEST(SessionSnapshotTest, AnObservationThatEncodesToNonFiniteFeaturesIsRefused) {
  Session session = NewTestSession("floor/v1", 2, kModels);
  ASSERT_NE(session.agent, nullptr);
  const std::string before = SerializeSession(session);
  const absl::Status st =
      session.agent->Observe(std::nullopt, Observation::FromValues({3e38f, 3e38f, -3e38f, 3e38f}));
  EXPECT_EQ(st.code(), absl::StatusCode::kInvalidArgument) << st;
  EXPECT_EQ(SerializeSession(session), before);
}

// Found by fuzz_session (regress-wall-distance-overflows-proposer): a wall distance of -5e37
// still encoded to finite floor/v1 features, but the proposer overflowed on them; the session
// re-seeded its depleted belief with NaN states, which no replica could then restore.
TEST(SessionSnapshotTest, AWallDistanceThatOverflowsTheProposerIsRefused) {
  Session session = NewTestSession("floor/v1", 5, kModels);
  ASSERT_NE(session.agent, nullptr);
  const std::string before = SerializeSession(session);
  const Observation huge = Observation::FromValues({1.10338f, 0.378971f, -5.03185e37f, -2.66061e-18f});
  const absl::Status st = session.agent->Observe(std::nullopt, huge);
  EXPECT_EQ(st.code(), absl::StatusCode::kInvalidArgument) << st;
  EXPECT_TRUE(session.agent->belief().particles.states.allFinite());
  EXPECT_EQ(SerializeSession(session), before);
  // The session goes on with a real observation and still restores.
  ASSERT_TRUE(session.agent->Observe(std::nullopt, Observation::FromValues(testing::kObservation)).ok());
  EXPECT_TRUE(ParseSession("s-test", SerializeSession(session), TestAgentFactory(kModels)).ok());
}

TEST(SessionSnapshotTest, EveryTruncationIsDataLoss) {
  Session session = NewTestSession("floor/oracle", 2);
  ASSERT_TRUE(session.agent->Observe(std::nullopt, Observation::FromValues(testing::kObservation)).ok());
  const std::string bytes = SerializeSession(session);
  for (size_t n = 0; n < bytes.size(); ++n) {
    const absl::Status st = ParseSession("s-test", bytes.substr(0, n), TestAgentFactory()).status();
    ASSERT_EQ(st.code(), absl::StatusCode::kDataLoss) << n << " of " << bytes.size() << " bytes";
  }
  std::string flipped = bytes;
  flipped[flipped.size() / 2] ^= 0x01;
  EXPECT_EQ(ParseSession("s-test", flipped, TestAgentFactory()).status().code(),
            absl::StatusCode::kDataLoss);
}

// Snapshots that parse but do not describe a session this server can continue.
TEST(SessionSnapshotTest, InconsistentSnapshotsAreDataLossNamingTheProblem) {
  Session session = NewTestSession("floor/oracle", 2);
  internal::v1::SessionSnapshot good;
  SessionToSnapshot(session, &good);
  const auto expect_loss = [&](const internal::v1::SessionSnapshot& s, const std::string& what) {
    const absl::Status st = SessionFromSnapshot("s-test", s, TestAgentFactory()).status();
    EXPECT_EQ(st.code(), absl::StatusCode::kDataLoss) << what;
    EXPECT_THAT(st.message(), HasSubstr(what));
  };
  internal::v1::SessionSnapshot s = good;
  s.set_format(2);
  expect_loss(s, "format 2");
  s = good;
  s.mutable_states()->RemoveLast();
  expect_loss(s, "state values");
  s = good;
  s.mutable_rng()->clear_words();
  expect_loss(s, "random state has 0 words");
  s = good;
  s.mutable_rng()->clear_words();
  for (int i = 0; i < 4; ++i) s.mutable_rng()->add_words(0);
  expect_loss(s, "all-zero");
  s = good;
  s.set_step(-3);
  expect_loss(s, "step -3");
  s = good;
  s.mutable_weights()->Set(0, -1.0f);
  expect_loss(s, "weights >= 0");
  s = good;
  s.mutable_settings()->set_queries(-5);
  expect_loss(s, "queries");
  s = good;
  s.set_has_observation(true);  // but no features
  expect_loss(s, "features");
  // A model this replica does not host is not damage: another replica may host it.
  s = good;
  s.set_model("floor/v999");
  EXPECT_EQ(SessionFromSnapshot("s-test", s, TestAgentFactory()).status().code(),
            absl::StatusCode::kUnavailable);
}

}  // namespace
}  // namespace vts::server
