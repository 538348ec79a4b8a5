#include "core/planner/pft_dpw.h"

#include <atomic>
#include <cstdlib>
#include <new>
#include <utility>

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

// 100 equally weighted particles drawn from Floor Positioning's prior (seed 9).
ParticleSet FloorRoot(const domain::FloorPositioning& floor = domain::FloorPositioning()) {
  Rng init(9);
  ParticleSet root;
  floor.SampleInitialStates(init, 100, root.states);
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
  const ParticleSet root = FloorRoot(floor);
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

// Heap allocations of a 50-query and of a 400-query plan on `threads` search threads, after a
// first plan has warmed the workspace (and started its thread team).
std::pair<long, long> AllocationsOf50And400Queries(int threads) {
  domain::FloorPositioning floor;
  models::FloorOracleModel oracle;
  PlannerOptions options;
  options.max_queries = 400;
  options.threads = threads;
  PftDpwPlanner planner(floor, oracle, options);
  const ParticleSet root = FloorRoot(floor);
  PlannerWorkspace ws;
  Rng rng(3);
  EXPECT_THAT(planner.Plan(root, rng, StopCondition(), ws), IsOk());
  auto count = [&](int64_t queries) {
    const long before = g_allocations.load();
    auto r = planner.Plan(root, rng, StopCondition::Queries(queries), ws);
    EXPECT_THAT(r, IsOk());
    return g_allocations.load() - before;
  };
  const long fifty = count(50);
  return {fifty, count(400)};
}

TEST(PftDpwTest, NoAllocationPerSimulation) {
  // The allocations left (the result's statistics) do not grow with the number of simulations.
  const auto [fifty, four_hundred] = AllocationsOf50And400Queries(1);
  EXPECT_EQ(fifty, four_hundred);
}

TEST(PftDpwTest, TimeBudgetCutsTheSearchShort) {
  domain::FloorPositioning floor;
  models::FloorOracleModel oracle;
  PlannerOptions options;
  options.max_queries = PlannerOptions::kMaxQueries;
  options.time_budget = std::chrono::microseconds(2000);
  PftDpwPlanner planner(floor, oracle, options);
  const ParticleSet root = FloorRoot(floor);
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

// x = 0 at the start. Action 1 ends the episode at once with +10. Action 0 moves to x = 1 (no
// reward), from where action 0 ends with +50 and action 1 with −50. The best plan is 0 then 0
// (0.99·50 = 49.5); a Monte Carlo mean that explores both moves at x = 1 equally values the first
// move 0 at about 0, below the sure +10.
class Fork final : public domain::Domain {
 public:
  Fork() : spec_(vts::testing::LineSpec("fork")) {}
  const domain::DomainSpec& spec() const override { return spec_; }
  void SampleInitialStates(Rng&, int n, StateMatrix& out) const override { out.setZero(n, 1); }
  Eigen::VectorXf ActionVector(int a) const override { return Eigen::VectorXf::Constant(1, a); }
  void Transition(const StateMatrix& in, int a, Rng&, StateMatrix& out,
                  domain::TransitionOutcome& outcome) const override {
    out = in;
    outcome.Resize(static_cast<int>(in.rows()));
    for (int i = 0; i < in.rows(); ++i) {
      const bool start = in(i, 0) == 0.0f;
      out(i, 0) = start && a == 0 ? 1.0f : 2.0f;  // 2: ended
      outcome.terminal[i] = out(i, 0) == 2.0f;
      outcome.rewards[i] = start ? (a == 0 ? 0.0f : 10.0f) : (a == 0 ? 50.0f : -50.0f);
    }
  }
  domain::EnvStep Step(Eigen::Ref<Eigen::RowVectorXf>, int, Rng&) const override { return {}; }
  Observation Sense(StateRow s, Rng&) const override { return Observation::FromValues({s[0]}); }
  double RolloutValue(const ParticleSet&, Rng&) const override { return 0.0; }
  bool IsTerminal(StateRow s) const override { return s[0] == 2.0f; }
  absl::Status ValidateObservation(const Observation&) const override { return absl::OkStatus(); }
  int GreedyAction(const ParticleSet&) const override { return 1; }

 private:
  domain::DomainSpec spec_;
};

TEST(PftDpwTest, MaxBackupValuesAMoveByItsBestContinuation) {
  Fork fork;
  CorridorModel model;  // perfect sensing of x
  ParticleSet root;
  root.states.setZero(100, 1);
  root.weights.setConstant(100, 0.01f);
  PlannerOptions options;
  options.exploration = 1000.0;  // explore both moves everywhere about equally
  const auto plan = [&](double max_backup) {
    options.max_backup = max_backup;
    PftDpwPlanner planner(fork, model, options);
    PlannerWorkspace ws;
    Rng rng(3);
    auto result = planner.Plan(root, rng, StopCondition(), ws);
    EXPECT_THAT(result, IsOk());
    return *result;
  };
  const PlanResult mean = plan(0.0);
  const PlanResult best = plan(1.0);
  // Action 1 is worth exactly 10 either way (every visit ends at once with +10).
  EXPECT_DOUBLE_EQ(mean.root_actions[1].q, 10.0);
  EXPECT_DOUBLE_EQ(best.root_actions[1].q, 10.0);
  EXPECT_EQ(mean.action, 1);
  EXPECT_LT(mean.root_actions[0].q, 10.0);
  // With the best continuation backed up, move 0 approaches 49.5 (visits that ended in a fresh
  // leaf, valued 0, or reached an x = 1 node that had only tried −50, pull it below).
  EXPECT_EQ(best.action, 0);
  EXPECT_GT(best.root_actions[0].q, 25.0);
  EXPECT_LE(best.root_actions[0].q, 49.5 + 1e-9);
}

void ExpectSamePlan(const PlanResult& a, const PlanResult& b) {
  EXPECT_EQ(a.action, b.action);
  EXPECT_EQ(a.queries, b.queries);
  EXPECT_EQ(a.belief_nodes, b.belief_nodes);
  EXPECT_EQ(a.max_depth, b.max_depth);
  ASSERT_EQ(a.root_actions.size(), b.root_actions.size());
  for (size_t i = 0; i < a.root_actions.size(); ++i) {
    EXPECT_EQ(a.root_actions[i].action, b.root_actions[i].action);
    EXPECT_EQ(a.root_actions[i].q, b.root_actions[i].q);
    EXPECT_EQ(a.root_actions[i].visits, b.root_actions[i].visits);
  }
}

// Same seed and thread count ⇒ the same plan, whichever workspace (fresh or warm, its team started
// by a larger search or not) runs it; and the caller's Rng ends in the same state.
TEST(PftDpwTest, ParallelSearchIsDeterministicForASeedAndThreadCount) {
  domain::FloorPositioning floor;
  models::FloorOracleModel oracle;
  const ParticleSet root = FloorRoot();
  for (int threads : {2, 3}) {
    PlannerOptions options;
    options.max_queries = 300;
    options.threads = threads;
    PftDpwPlanner planner(floor, oracle, options);
    PlannerWorkspace fresh, warm;
    PlannerOptions wider = options;
    wider.threads = 4;
    Rng warmup(5);
    ASSERT_THAT(PftDpwPlanner(floor, oracle, wider).Plan(root, warmup, StopCondition(), warm),
                IsOk());
    Rng a(42), b(42);
    auto r1 = planner.Plan(root, a, StopCondition(), fresh);
    auto r2 = planner.Plan(root, b, StopCondition(), warm);
    ASSERT_THAT(r1, IsOk());
    ASSERT_THAT(r2, IsOk());
    EXPECT_EQ(r1->queries, 300);
    ExpectSamePlan(*r1, *r2);
    EXPECT_EQ(a.state(), b.state());
  }
}

// One thread is the serial search: a workspace that ran a 2-thread search before plans exactly as a
// fresh one, and the Rng is used as it always was (these values were recorded before the search
// could run in parallel).
TEST(PftDpwTest, OneThreadIsTheSerialSearch) {
  domain::FloorPositioning floor;
  models::FloorOracleModel oracle;
  const ParticleSet root = FloorRoot();
  PlannerOptions two;
  two.threads = 2;
  PlannerWorkspace used;
  Rng warmup(5);
  ASSERT_THAT(PftDpwPlanner(floor, oracle, two).Plan(root, warmup, StopCondition(), used), IsOk());
  PftDpwPlanner planner(floor, oracle, PlannerOptions{});
  PlannerWorkspace fresh;
  Rng a(42), b(42);
  auto r1 = planner.Plan(root, a, StopCondition(), fresh);
  auto r2 = planner.Plan(root, b, StopCondition(), used);
  ASSERT_THAT(r1, IsOk());
  ASSERT_THAT(r2, IsOk());
  ExpectSamePlan(*r1, *r2);
  EXPECT_EQ(a.state(), b.state());
  EXPECT_EQ(r1->action, 7);
  EXPECT_EQ(r1->belief_nodes, 101);
  EXPECT_EQ(r1->root_actions[7].visits, 64);
  EXPECT_EQ(r1->root_actions[7].q, 0x1.001553f1b6c7ap+6);
  EXPECT_EQ(a.NextU64(), 4857944545513105667ull);
}

TEST(PftDpwTest, ParallelSearchDoesNotAllocatePerSimulation) {
  const auto [fifty, four_hundred] = AllocationsOf50And400Queries(2);
  EXPECT_EQ(fifty, four_hundred);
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
  o = PlannerOptions{};
  o.max_backup = 1.5;
  EXPECT_THAT(o.Validate(), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("max_backup")));
  for (int threads : {0, PlannerOptions::kMaxThreads + 1}) {
    o = PlannerOptions{};
    o.threads = threads;
    EXPECT_THAT(o.Validate(), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("threads")));
  }
}

}  // namespace
}  // namespace vts::planner
