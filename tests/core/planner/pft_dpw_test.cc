#include "core/planner/pft_dpw.h"

#include <atomic>
#include <cstdlib>
#include <new>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/domain/floor_positioning.h"
#include "core/models/floor_oracle_model.h"
#include "tests/testing/corridor.h"
#include "tests/testing/status_matchers.h"

// Counts heap allocations so that a test can show the search does not allocate per simulation.
// GCC pairs the replaced operator new with free() below and warns; that pairing is intended.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
static std::atomic<long> g_allocations{0};
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace vts::planner {
namespace {

using vts::testing::Corridor;
using vts::testing::CorridorModel;

using ::testing::HasSubstr;
using vts::testing::IsOk;
using vts::testing::StatusIs;

ParticleSet CorridorRoot() {
  ParticleSet root;
  root.states.setConstant(100, 1, 2.0f);
  root.weights.setConstant(100, 0.01f);
  return root;
}

TEST(PftDpwTest, PicksTheKnownBestActionOnATinyDomain) {
  Corridor corridor;
  CorridorModel model;
  PftDpwPlanner planner(corridor, model, PlannerOptions{});
  PlannerWorkspace ws;
  Rng rng(1);
  auto result = planner.Plan(CorridorRoot(), rng, StopCondition(), ws);
  ASSERT_THAT(result, IsOk());
  EXPECT_EQ(result->action, 1);
  EXPECT_EQ(result->queries, 100);
  EXPECT_FALSE(result->truncated);
  EXPECT_FALSE(result->fallback);
  ASSERT_EQ(result->root_actions.size(), 2u);
  // Going right ends the episode with +100 at once: every simulation through it returns 100.
  EXPECT_DOUBLE_EQ(result->root_actions[1].q, 100.0);
  EXPECT_LT(result->root_actions[0].q, 100.0);
  EXPECT_EQ(result->root_actions[0].visits + result->root_actions[1].visits, 100);
  EXPECT_LE(result->belief_nodes, 101);
  EXPECT_GE(result->max_depth, 1);
}

TEST(PftDpwTest, SameSeedSamePlanOnFloorPositioning) {
  domain::FloorPositioning floor;
  models::FloorOracleModel oracle;
  PftDpwPlanner planner(floor, oracle, PlannerOptions{});
  Rng init(9);
  ParticleSet root;
  floor.SampleInitialStates(init, 100, root.states);
  root.weights.setConstant(100, 0.01f);
  PlannerWorkspace ws1, ws2;
  Rng a(42), b(42);
  auto r1 = planner.Plan(root, a, StopCondition(), ws1);
  auto r2 = planner.Plan(root, b, StopCondition(), ws2);
  ASSERT_THAT(r1, IsOk());
  ASSERT_THAT(r2, IsOk());
  EXPECT_EQ(r1->action, r2->action);
  EXPECT_EQ(r1->belief_nodes, r2->belief_nodes);
  ASSERT_EQ(r1->root_actions.size(), r2->root_actions.size());
  for (size_t i = 0; i < r1->root_actions.size(); ++i) {
    EXPECT_EQ(r1->root_actions[i].q, r2->root_actions[i].q);
    EXPECT_EQ(r1->root_actions[i].visits, r2->root_actions[i].visits);
  }
}

TEST(PftDpwTest, NoAllocationPerSimulation) {
  domain::FloorPositioning floor;
  models::FloorOracleModel oracle;
  PlannerOptions options;
  options.max_queries = 400;
  PftDpwPlanner planner(floor, oracle, options);
  Rng init(9);
  ParticleSet root;
  floor.SampleInitialStates(init, 100, root.states);
  root.weights.setConstant(100, 0.01f);
  PlannerWorkspace ws;
  Rng rng(3);
  ASSERT_THAT(planner.Plan(root, rng, StopCondition(), ws), IsOk());  // warms the workspace
  auto count = [&](int64_t queries) {
    const long before = g_allocations.load();
    auto r = planner.Plan(root, rng, StopCondition::Queries(queries), ws);
    EXPECT_THAT(r, IsOk());
    return g_allocations.load() - before;
  };
  // The allocations left (the result's statistics) do not grow with the number of simulations.
  EXPECT_EQ(count(50), count(400));
}

TEST(PftDpwTest, TimeBudgetCutsTheSearchShort) {
  domain::FloorPositioning floor;
  models::FloorOracleModel oracle;
  PlannerOptions options;
  options.max_queries = PlannerOptions::kMaxQueries;
  options.time_budget = std::chrono::microseconds(2000);
  PftDpwPlanner planner(floor, oracle, options);
  Rng init(9);
  ParticleSet root;
  floor.SampleInitialStates(init, 100, root.states);
  root.weights.setConstant(100, 0.01f);
  PlannerWorkspace ws;
  Rng rng(3);
  auto r = planner.Plan(root, rng, StopCondition(), ws);
  ASSERT_THAT(r, IsOk());
  EXPECT_TRUE(r->truncated);
  EXPECT_LT(r->queries, PlannerOptions::kMaxQueries);
}

TEST(PftDpwTest, CancelledBeforeStartFallsBackToGreedy) {
  Corridor corridor;
  CorridorModel model;
  PftDpwPlanner planner(corridor, model, PlannerOptions{});
  std::atomic<bool> cancelled{true};
  PlannerWorkspace ws;
  Rng rng(1);
  auto r = planner.Plan(CorridorRoot(), rng, StopCondition().WithCancelFlag(&cancelled), ws);
  ASSERT_THAT(r, IsOk());
  EXPECT_TRUE(r->fallback);
  EXPECT_TRUE(r->truncated);
  EXPECT_EQ(r->queries, 0);
  EXPECT_EQ(r->action, 0);  // Corridor's greedy action
}

TEST(PftDpwTest, RejectsARootOfTheWrongShape) {
  domain::FloorPositioning floor;
  models::FloorOracleModel oracle;
  PftDpwPlanner planner(floor, oracle, PlannerOptions{});
  ParticleSet root;
  root.states.setZero(10, 3);
  root.weights.setConstant(10, 0.1f);
  PlannerWorkspace ws;
  Rng rng(1);
  EXPECT_THAT(planner.Plan(root, rng, StopCondition(), ws),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("state size 2")));
  EXPECT_THAT(planner.Plan(ParticleSet{}, rng, StopCondition(), ws),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("no particles")));
}

TEST(PlannerOptionsTest, ValidateNamesTheField) {
  PlannerOptions o;
  EXPECT_THAT(o.Validate(), IsOk());
  o.max_queries = 0;
  EXPECT_THAT(o.Validate(), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("max_queries")));
  o = PlannerOptions{};
  o.exploration = std::nan("");
  EXPECT_THAT(o.Validate(), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("exploration")));
  o = PlannerOptions{};
  o.time_budget = std::chrono::seconds(3600);
  EXPECT_THAT(o.Validate(), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("time_budget")));
}

}  // namespace
}  // namespace vts::planner
