#include "core/agent/agent.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/domain/floor_positioning.h"
#include "core/models/floor_oracle_model.h"
#include "tests/testing/corridor.h"
#include "tests/testing/status_matchers.h"

namespace vts::agent {
namespace {

using ::testing::HasSubstr;
using vts::testing::IsOk;
using vts::testing::StatusIs;

std::unique_ptr<Agent> MakeAgent(AgentOptions options = {}) {
  auto agent = Agent::Create(std::make_shared<domain::FloorPositioning>(),
                             std::make_shared<models::FloorOracleModel>(), options);
  EXPECT_THAT(agent, IsOk());
  return std::move(agent).value();
}

Observation Obs(float l, float d, float r, float u) { return Observation::FromValues({l, d, r, u}); }

TEST(AgentTest, PlanBeforeTheFirstObservationIsAPreconditionError) {
  auto agent = MakeAgent();
  planner::PlannerWorkspace ws;
  EXPECT_THAT(agent->Plan(StopCondition(), ws),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("before the first")));
  EXPECT_THAT(agent->Observe(3, Obs(1, 0.25f, 1, 0.25f)),
              StatusIs(absl::StatusCode::kFailedPrecondition));
}

TEST(AgentTest, RejectedObservationsLeaveTheBeliefUnchanged) {
  auto agent = MakeAgent();
  agent->Reset(5);
  ASSERT_THAT(agent->Observe(std::nullopt, Obs(1, 0.25f, 1, 0.25f)), IsOk());
  const belief::ParticleBelief before = agent->belief();
  EXPECT_THAT(agent->Observe(8, Obs(1, 0.25f, 1, 0.25f)),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("action 8 is out of range")));
  EXPECT_THAT(agent->Observe(0, Obs(1, NAN, 1, 0.25f)),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("not finite")));
  EXPECT_THAT(agent->Observe(0, Observation::FromValues({1, 2, 3})),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("3 values")));
  EXPECT_EQ(agent->belief().particles.states, before.particles.states);
  EXPECT_EQ(agent->belief().particles.weights, before.particles.weights);
  EXPECT_EQ(agent->belief().step, before.step);
}

TEST(AgentTest, ObserveWithAnActionAdvancesTheStep) {
  auto agent = MakeAgent();
  agent->Reset(5);
  ASSERT_THAT(agent->Observe(std::nullopt, Obs(1, 0.25f, 1, 0.25f)), IsOk());
  EXPECT_EQ(agent->belief().step, 0);
  ASSERT_THAT(agent->Observe(0, Obs(1.05f, 0.25f, 0.95f, 0.25f)), IsOk());
  EXPECT_EQ(agent->belief().step, 1);
  EXPECT_NEAR(agent->belief().particles.weights.sum(), 1.0, 1e-5);
}

TEST(AgentTest, SameSeedSameDecisions) {
  auto a = MakeAgent(), b = MakeAgent();
  planner::PlannerWorkspace ws;
  a->Reset(11);
  b->Reset(11);
  const Observation o = Obs(1, 0.2f, 1, 0.3f);
  ASSERT_THAT(a->Observe(std::nullopt, o), IsOk());
  ASSERT_THAT(b->Observe(std::nullopt, o), IsOk());
  auto pa = a->Plan(StopCondition(), ws);
  auto pb = b->Plan(StopCondition(), ws);
  ASSERT_THAT(pa, IsOk());
  ASSERT_THAT(pb, IsOk());
  EXPECT_EQ(pa->action, pb->action);
  EXPECT_EQ(pa->belief_nodes, pb->belief_nodes);
}

TEST(AgentTest, BeliefThatCannotExplainTheHistoryIsReseededFromTheProposer) {
  // Every corridor particle starts at x = 2; "right" takes them all into the goal x = 3. An episode
  // that goes on after that contradicts the whole belief, so the agent starts over from P(o).
  auto agent = Agent::Create(std::make_shared<vts::testing::Corridor>(),
                             std::make_shared<vts::testing::CorridorModel>(), AgentOptions{});
  ASSERT_THAT(agent, IsOk());
  (*agent)->Reset(1);
  ASSERT_THAT((*agent)->Observe(std::nullopt, Observation::FromValues({2.0f})), IsOk());
  EXPECT_FALSE((*agent)->depleted());
  ASSERT_THAT((*agent)->Observe(1, Observation::FromValues({-4.0f})), IsOk());
  EXPECT_TRUE((*agent)->depleted());
  const ParticleSet& p = (*agent)->belief().particles;
  ASSERT_EQ(p.size(), 100);
  EXPECT_FLOAT_EQ(p.states(42, 0), -4.0f);  // the corridor proposer returns the observed x
  EXPECT_FLOAT_EQ(p.weights[42], 0.01f);
  EXPECT_EQ((*agent)->belief().step, 1);
}

// The corridor's perfect sensor, but its proposer overflows past 1e30 as floor/v1's did on a
// wall distance of -5e37 (found by fuzz_session): the states it proposes there are NaN.
class OverflowingCorridorModel final : public models::ObservationModel {
 public:
  const models::ObservationModelSpecs& specs() const override { return specs_; }
  absl::StatusOr<Features> Encode(const Observation& o) const override {
    return corridor_.Encode(o);
  }
  void Density(const Features& f, const StateMatrix& s, Eigen::VectorXf& out) const override {
    corridor_.Density(f, s, out);
  }
  void Propose(const Features& f, int n, Rng&, StateMatrix& out) const override {
    out.setConstant(n, 1, std::fabs(f[0]) > 1e30f ? NAN : f[0]);
  }
  void Generate(StateRow s, Rng& rng, Features& out) const override {
    corridor_.Generate(s, rng, out);
  }

 private:
  vts::testing::CorridorModel corridor_;
  models::ObservationModelSpecs specs_{"corridor-overflowing", "corridor", 1, 1, false};
};

TEST(AgentTest, AnUpdateThatLeavesANonFiniteBeliefIsRefusedAndChangesNothing) {
  const auto make = [] {
    auto agent = Agent::Create(std::make_shared<vts::testing::Corridor>(),
                               std::make_shared<OverflowingCorridorModel>(), AgentOptions{});
    EXPECT_THAT(agent, IsOk());
    (*agent)->Reset(1);
    EXPECT_THAT((*agent)->Observe(std::nullopt, Observation::FromValues({2.0f})), IsOk());
    return std::move(agent).value();
  };
  auto agent = make();
  const AgentState before = agent->state();
  // No particle explains x = 3e37, so the belief is re-seeded from the proposer: NaN states.
  EXPECT_THAT(agent->Observe(0, Observation::FromValues({3e37f})),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("non-finite belief")));
  const AgentState after = agent->state();
  EXPECT_EQ(after.belief.particles.states, before.belief.particles.states);
  EXPECT_EQ(after.belief.particles.weights, before.belief.particles.weights);
  EXPECT_EQ(after.belief.step, before.belief.step);
  EXPECT_EQ(after.rng, before.rng);
  EXPECT_EQ(*after.last_features, *before.last_features);
  EXPECT_EQ(after.depleted, before.depleted);
  // It goes on exactly as an agent that never saw the refused observation.
  auto twin = make();
  ASSERT_THAT(agent->Observe(0, Observation::FromValues({1.0f})), IsOk());
  ASSERT_THAT(twin->Observe(0, Observation::FromValues({1.0f})), IsOk());
  EXPECT_EQ(agent->belief().particles.states, twin->belief().particles.states);
  EXPECT_EQ(agent->state().rng, twin->state().rng);
}

TEST(AgentTest, CreateValidates) {
  AgentOptions options;
  options.filter.likelihood_rule = belief::LikelihoodRule::kReferenceAdditive;
  EXPECT_THAT(Agent::Create(std::make_shared<domain::FloorPositioning>(),
                            std::make_shared<models::FloorOracleModel>(), options),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("likelihood rule")));
  auto agent = MakeAgent();
  ASSERT_THAT(agent->Observe(std::nullopt, Obs(1, 0.25f, 1, 0.25f)), IsOk());
  planner::PlannerOptions bad;
  bad.max_depth = 0;
  planner::PlannerWorkspace ws;
  EXPECT_THAT(agent->Plan(StopCondition(), ws, &bad),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("max_depth")));
  EXPECT_EQ(agent->options().planner.max_depth, 10);
  // A mirrored start needs a domain with a mirror: Floor has one, the test corridor not.
  AgentOptions mirrored;
  mirrored.filter.mirrored_start = true;
  EXPECT_THAT(Agent::Create(std::make_shared<domain::FloorPositioning>(),
                            std::make_shared<models::FloorOracleModel>(), mirrored),
              IsOk());
  EXPECT_THAT(Agent::Create(std::make_shared<vts::testing::Corridor>(),
                            std::make_shared<vts::testing::CorridorModel>(), mirrored),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("mirrored_start: domain 'corridor' has no mirror symmetry")));
}

// Drives `agent` one step: observe the given wall distances, then plan.
int StepAndPlan(Agent& agent, std::optional<int> action, float l, float d, float r, float u) {
  EXPECT_THAT(agent.Observe(action, Obs(l, d, r, u)), IsOk());
  planner::PlannerWorkspace ws;
  auto plan = agent.Plan(StopCondition(), ws);
  EXPECT_THAT(plan, IsOk());
  return plan.ok() ? plan->action : -1;
}

TEST(AgentStateTest, ARestoredAgentContinuesBitIdentically) {
  auto original = MakeAgent();
  original->Reset(11);
  int action = StepAndPlan(*original, std::nullopt, 1.0f, 0.25f, 1.0f, 0.25f);
  action = StepAndPlan(*original, action, 0.9f, 0.25f, 1.1f, 0.25f);
  // Odd state on purpose: a spare normal may be pending in the generator.
  auto moved = MakeAgent();
  ASSERT_THAT(moved->Restore(original->state()), IsOk());
  for (int t = 0; t < 6; ++t) {
    const int a = StepAndPlan(*original, action, 0.8f + 0.05f * t, 0.25f, 1.2f, 0.25f);
    const int b = StepAndPlan(*moved, action, 0.8f + 0.05f * t, 0.25f, 1.2f, 0.25f);
    ASSERT_EQ(a, b) << "step " << t;
    action = a;
  }
  EXPECT_EQ(moved->belief().particles.states, original->belief().particles.states);
  EXPECT_EQ(moved->belief().particles.weights, original->belief().particles.weights);
  EXPECT_EQ(moved->state().rng, original->state().rng);
}

TEST(AgentStateTest, RestoreRejectsAStateThatDoesNotFitAndChangesNothing) {
  auto agent = MakeAgent();
  agent->Reset(3);
  ASSERT_THAT(agent->Observe(std::nullopt, Obs(1, 0.25f, 1, 0.25f)), IsOk());
  const AgentState before = agent->state();
  AgentState wrong = before;
  wrong.belief.particles.Resize(7, 2);
  EXPECT_THAT(agent->Restore(wrong),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("7x2 states")));
  wrong = before;
  wrong.belief.particles.weights[0] = NAN;
  EXPECT_THAT(agent->Restore(wrong), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("finite")));
  // Found by fuzz_snapshot: weights that are not normalized (all zero, or summing to 1.23) were
  // restored, and the filter and planner then drew from a belief that is no distribution.
  wrong = before;
  wrong.belief.particles.weights.setZero();
  EXPECT_THAT(agent->Restore(wrong),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("weights sum to 0")));
  wrong = before;
  wrong.belief.particles.weights[0] += 0.23f;
  EXPECT_THAT(agent->Restore(wrong),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("weights sum to 1.23")));
  // Found by fuzz_snapshot: a state far outside the domain overflowed Light-Dark's leaf value
  // (a float-to-int cast of an infinite step count).
  wrong = before;
  wrong.belief.particles.states(1, 0) = 1e30f;
  EXPECT_THAT(agent->Restore(wrong),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("particle 1 lies outside")));
  wrong = before;
  wrong.last_features = Features::Zero(3);
  EXPECT_THAT(agent->Restore(wrong),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("features: 3 values")));
  wrong = before;
  wrong.rng = Rng::State{};
  EXPECT_THAT(agent->Restore(wrong), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("rng")));
  wrong = before;
  wrong.belief.step = -1;
  EXPECT_THAT(agent->Restore(wrong), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("step -1")));
  EXPECT_EQ(agent->state().belief.particles.states, before.belief.particles.states);
  EXPECT_EQ(agent->state().rng, before.rng);
}

TEST(AgentTest, DecisionOptionsApplyToOneDecisionOnly) {
  auto agent = MakeAgent();
  agent->Reset(2);
  ASSERT_THAT(agent->Observe(std::nullopt, Obs(1, 0.25f, 1, 0.25f)), IsOk());
  planner::PlannerWorkspace ws;
  planner::PlannerOptions few = agent->options().planner;
  few.max_queries = 7;
  auto once = agent->Plan(StopCondition(), ws, &few);
  ASSERT_THAT(once, IsOk());
  EXPECT_EQ(once->queries, 7);
  auto next = agent->Plan(StopCondition(), ws);
  ASSERT_THAT(next, IsOk());
  EXPECT_EQ(next->queries, agent->options().planner.max_queries);
  few.likelihood_rule = belief::LikelihoodRule::kProbability;
  EXPECT_THAT(agent->Plan(StopCondition(), ws, &few),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("likelihood rule")));
}

}  // namespace
}  // namespace vts::agent
