// Each rule of PFT-DPW pinned by a value worked out by hand. The searches run on ScriptedDomain
// with one particle per node and perfect sensing, so that the only randomness left is the order in
// which a node tries its actions, and every expectation below is independent of that order.
#include <cmath>
#include <limits>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/planner/child_selection.h"
#include "core/planner/pft_dpw.h"
#include "tests/testing/corridor.h"
#include "tests/testing/scripted_domain.h"
#include "tests/testing/status_matchers.h"

namespace vts::planner {
namespace {

using vts::testing::CorridorModel;
using vts::testing::IsOk;
using vts::testing::ScriptedDomain;
using vts::testing::ScriptedMove;

// One particle per node; an action node keeps its first belief child and revisits it afterwards
// (0 children ≤ 0.5, 1 child > 0.5 whatever the visits).
PlannerOptions ScriptOptions() {
  PlannerOptions o;
  o.particles_per_node = 1;
  o.observation_widening_k = 0.5;
  o.observation_widening_alpha = 0.0;
  return o;
}

PlanResult PlanFromZero(const ScriptedDomain& domain, const PlannerOptions& options, int queries,
                        uint64_t seed = 1) {
  CorridorModel model;  // perfect sensing of the state label
  PftDpwPlanner planner(domain, model, options);
  ParticleSet root;
  root.states.setZero(options.particles_per_node, 1);
  root.weights.setConstant(options.particles_per_node, 1.0f / options.particles_per_node);
  PlannerWorkspace ws;
  Rng rng(seed);
  auto result = planner.Plan(root, rng, StopCondition::Queries(queries), ws);
  EXPECT_THAT(result, IsOk());
  return *result;
}

// The root's statistics for `action`.
RootActionStats Root(const PlanResult& r, int action) {
  for (const RootActionStats& s : r.root_actions) {
    if (s.action == action) return s;
  }
  ADD_FAILURE() << "action " << action << " was never tried at the root";
  return {};
}

TEST(ChildSelectionTest, UcbIsQPlusCTimesSqrtLogParentVisitsOverVisits) {
  EXPECT_DOUBLE_EQ(UcbScore(1.0, 2, 3, 4.0), 1.0 + 4.0 * std::sqrt(std::log(3.0) / 2.0));
  EXPECT_DOUBLE_EQ(UcbScore(-2.0, 5, 20, 10.0), -2.0 + 10.0 * std::sqrt(std::log(20.0) / 5.0));
  // ln 1 = 0: with one parent visit there is no exploration bonus; ln is never taken of 0.
  EXPECT_DOUBLE_EQ(UcbScore(0.5, 1, 1, 4.0), 0.5);
  EXPECT_DOUBLE_EQ(UcbScore(0.5, 1, 0, 4.0), 0.5);
  EXPECT_EQ(UcbScore(-1e9, 0, 7, 4.0), std::numeric_limits<double>::infinity());
}

TEST(ChildSelectionTest, WideningLimitIsKTimesVisitsToTheAlphaInclusive) {
  // k = 1, α = 1/2: the limit is √N, reached exactly at perfect squares.
  EXPECT_TRUE(MayWiden(0, 0, 1.0, 0.5));   // 0 ≤ 0
  EXPECT_FALSE(MayWiden(1, 0, 1.0, 0.5));
  EXPECT_TRUE(MayWiden(1, 1, 1.0, 0.5));   // 1 ≤ 1
  EXPECT_FALSE(MayWiden(2, 3, 1.0, 0.5));  // 2 > 1.73
  EXPECT_TRUE(MayWiden(2, 4, 1.0, 0.5));   // 2 ≤ 2
  EXPECT_FALSE(MayWiden(3, 8, 1.0, 0.5));  // 3 > 2.83
  EXPECT_TRUE(MayWiden(3, 9, 1.0, 0.5));
  // The defaults k = 3, α = 1/4: 3·16^¼ = 6.
  EXPECT_TRUE(MayWiden(6, 16, 3.0, 0.25));
  EXPECT_FALSE(MayWiden(6, 15, 3.0, 0.25));
  EXPECT_FALSE(MayWiden(7, 16, 3.0, 0.25));
  // α = 0: a fixed number of children, k.
  EXPECT_TRUE(MayWiden(2, 100, 2.0, 0.0));
  EXPECT_FALSE(MayWiden(3, 100, 2.0, 0.0));
}

// Two arms that end the episode: action 0 pays 0, action 1 pays 1. With c = 4 the first two
// simulations try each arm once (Q = 0 and 1); then
//   N = 2: arm 0 scores 4·√(ln 2 / 1) = 3.330, arm 1 1 + 3.330 = 4.330 → arm 1;
//   N = 3: arm 0 scores 4·√(ln 3 / 1) = 4.193, arm 1 1 + 4·√(ln 3 / 2) = 3.965 → arm 0.
// (With √(ln N / (n + 1)) the fourth simulation would go to arm 1 again: 2.965 < 3.420.)
TEST(PftDpwRulesTest, UcbPicksTheLargestQPlusExplorationBonus) {
  const ScriptedDomain bandit({{{1, 0.0f, true}, {2, 1.0f, true}}, {{1}, {1}}, {{2}, {2}}},
                              {0, 0, 0});
  PlannerOptions options = ScriptOptions();
  options.exploration = 4.0;
  for (uint64_t seed : {1, 2, 3}) {
    const PlanResult three = PlanFromZero(bandit, options, 3, seed);
    EXPECT_EQ(Root(three, 0).visits, 1);
    EXPECT_EQ(Root(three, 1).visits, 2);
    const PlanResult four = PlanFromZero(bandit, options, 4, seed);
    EXPECT_EQ(Root(four, 0).visits, 2);
    EXPECT_EQ(Root(four, 1).visits, 2);
  }
}

// Three arms, all ending at once with 0, k_a = 1, α_a = 1/2: the root widens at N = 0 (0 ≤ 0),
// N = 1 (1 ≤ 1) and next at N = 4 (2 ≤ 2), i.e. in simulations 1, 2 and 5.
TEST(PftDpwRulesTest, ActionWideningAddsAChildWhileChildrenAtMostKTimesNToTheAlpha) {
  const ScriptedMove end{1, 0.0f, true};
  const ScriptedDomain arms({{end, end, end}, {end, end, end}}, {0, 0});
  PlannerOptions options = ScriptOptions();
  options.action_widening_k = 1.0;
  options.action_widening_alpha = 0.5;
  EXPECT_EQ(PlanFromZero(arms, options, 1).action_nodes, 1);
  EXPECT_EQ(PlanFromZero(arms, options, 2).action_nodes, 2);
  EXPECT_EQ(PlanFromZero(arms, options, 4).action_nodes, 2);
  EXPECT_EQ(PlanFromZero(arms, options, 5).action_nodes, 3);
  // Never more children than actions.
  EXPECT_EQ(PlanFromZero(arms, options, 20).action_nodes, 3);
}

// Four arms ending at once, 0 and 1 into a trap (−100), 2 and 3 at the shaping cost (−1); k_a = 1,
// α_a = 1/2 as above, so the root has two children after 2 simulations and three after 5. With
// reward-ordered widening the first two are the safe arms whatever the seed; the uniform draw
// picks a trap arm among the first two for some seed.
TEST(PftDpwRulesTest, RewardOrderedWideningTriesTheBestImmediateRewardFirst) {
  const ScriptedMove trap{1, -100.0f, true}, safe{1, -1.0f, true};
  const ScriptedDomain arms({{trap, trap, safe, safe}, {safe, safe, safe, safe}}, {0, 0});
  PlannerOptions options = ScriptOptions();
  options.action_widening_k = 1.0;
  options.action_widening_alpha = 0.5;
  const auto tried = [](const PlanResult& r) {
    std::vector<int> actions;
    for (const RootActionStats& s : r.root_actions) actions.push_back(s.action);
    return actions;
  };
  bool uniform_tried_a_trap = false;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    options.reward_ordered_widening = false;
    const std::vector<int> uniform = tried(PlanFromZero(arms, options, 2, seed));
    uniform_tried_a_trap |= uniform[0] < 2 || uniform[1] < 2;
    options.reward_ordered_widening = true;
    EXPECT_THAT(tried(PlanFromZero(arms, options, 2, seed)), ::testing::ElementsAre(2, 3)) << seed;
    // Once the safe arms are tried, the traps come next (ties drawn uniformly).
    EXPECT_EQ(tried(PlanFromZero(arms, options, 5, seed)).size(), 3u) << seed;
  }
  EXPECT_TRUE(uniform_tried_a_trap);
}

// One action 0 → 1 → 1 → …, no reward, depth 1 (a revisited child is not searched below). With
// k_o = 1, α_o = 1/2 the action makes a new belief child at N(a) = 0, 1 and 4 (children ≤ √N(a)),
// i.e. in simulations 1, 2 and 5, and revisits one in simulations 3 and 4.
TEST(PftDpwRulesTest, ObservationWideningAddsABeliefWhileChildrenAtMostKTimesNToTheAlpha) {
  const ScriptedDomain line({{{1}}, {{1}}}, {0, 0});
  PlannerOptions options = ScriptOptions();
  options.observation_widening_k = 1.0;
  options.observation_widening_alpha = 0.5;
  options.max_depth = 1;
  EXPECT_EQ(PlanFromZero(line, options, 1).belief_nodes, 2);  // the root and one child
  EXPECT_EQ(PlanFromZero(line, options, 2).belief_nodes, 3);
  EXPECT_EQ(PlanFromZero(line, options, 4).belief_nodes, 3);
  EXPECT_EQ(PlanFromZero(line, options, 5).belief_nodes, 4);
}

// Action 0 always ends with 3. Action 1 pays nothing and leads to a leaf worth 10; at depth 1 a
// revisit of that leaf returns 0. Greedy selection (c = 0) then runs: 0 → 3 and 1 → 10 in some
// order, then 1 three times (Q₁ = 10/2, 10/3, 10/4 = 2.5), then 0 (3 > 2.5). After six simulations
// action 1 has four visits and action 0 two, but action 0 has the higher Q and is the plan.
TEST(PftDpwRulesTest, RootPlansTheHighestQNotTheMostVisitedAction) {
  const ScriptedDomain domain({{{1, 3.0f, true}, {2, 0.0f, false}}, {{1}, {1}}, {{2}, {2}}},
                              {0, 0, 10});
  PlannerOptions options = ScriptOptions();
  options.exploration = 0.0;
  options.max_depth = 1;
  for (uint64_t seed : {1, 2, 3}) {
    const PlanResult r = PlanFromZero(domain, options, 6, seed);
    EXPECT_EQ(Root(r, 0).visits, 2);
    EXPECT_DOUBLE_EQ(Root(r, 0).q, 3.0);
    EXPECT_EQ(Root(r, 1).visits, 4);
    EXPECT_DOUBLE_EQ(Root(r, 1).q, 2.5);  // the mean of 10, 0, 0, 0
    EXPECT_EQ(r.action, 0);
    EXPECT_FALSE(r.fallback);
  }
}

// 0 → 1 pays 1 (leaf value 4), 1 → 2 pays 10 and ends (2 is worth 100 as a leaf and pays 1000 if
// ever moved from: neither may count). With γ = 1/2:
//   simulation 1: 1 + ½·4 = 3;  simulation 2: 1 + ½·10 = 6 (the terminal child adds no leaf);
//   simulation 3: 1 + ½·(10 + ½·0) = 6 (a terminal belief returns 0, nothing is searched below).
TEST(PftDpwRulesTest, ReturnsAreDiscountedOncePerStep) {
  const ScriptedDomain chain({{{1, 1.0f, false}}, {{2, 10.0f, true}}, {{2, 1000.0f, true}}},
                             {0, 4, 100}, /*discount=*/0.5);
  PlannerOptions options = ScriptOptions();
  EXPECT_DOUBLE_EQ(Root(PlanFromZero(chain, options, 1), 0).q, 3.0);
  EXPECT_DOUBLE_EQ(Root(PlanFromZero(chain, options, 2), 0).q, (3.0 + 6.0) / 2);
  EXPECT_DOUBLE_EQ(Root(PlanFromZero(chain, options, 3), 0).q, (3.0 + 6.0 + 6.0) / 3);
}

// 0 → 1 ends with 5; state 1 is worth 100 as a leaf and pays 1000 if moved from. Every simulation
// returns exactly 5: no leaf value for a terminal belief, no search below it. (A terminal node's
// particles are never written, so every state is given a nonzero leaf value.)
TEST(PftDpwRulesTest, ATerminalBeliefEndsTheReturn) {
  const ScriptedDomain goal({{{1, 5.0f, true}}, {{1, 1000.0f, true}}}, {7, 100},
                            /*discount=*/0.5);
  PlannerOptions options = ScriptOptions();
  const PlanResult r = PlanFromZero(goal, options, 5);
  EXPECT_DOUBLE_EQ(Root(r, 0).q, 5.0);
  EXPECT_EQ(r.belief_nodes, 2);
  EXPECT_EQ(r.action_nodes, 1);
}

// An uninformative sensor: every particle scores the same, so only the planner's own weighting
// decides which particles a belief keeps.
class BlindModel final : public models::ObservationModel {
 public:
  const models::ObservationModelSpecs& specs() const override { return specs_; }
  absl::StatusOr<Features> Encode(const Observation&) const override {
    return Eigen::VectorXf::Zero(1);
  }
  void Density(const Features&, const StateMatrix& s, Eigen::VectorXf& out) const override {
    out.setZero(s.rows());
  }
  void Propose(const Features&, int n, Rng&, StateMatrix& out) const override { out.setZero(n, 1); }
  void Generate(StateRow, Rng&, Features& out) const override { out.setZero(1); }

 private:
  models::ObservationModelSpecs specs_{"blind", "scripted", 1, 1, false};
};

// Two particles of weight ½: from 0 one reaches the goal 1 (+10, worth 100 as a leaf), from 3 the
// other moves to 4 (0, worth 2). The child's reward is the weighted mean ½·10 = 5; the goal
// particle leaves the belief, so the leaf is valued on state 4 alone: 5 + ½·2 = 6 (keeping it
// would give 5 + ½·(100 + 2)/2 = 30.5).
TEST(PftDpwRulesTest, ParticlesThatReachTheGoalLeaveTheBelief) {
  const ScriptedDomain split({{{1, 10.0f, true}}, {{1}}, {{2}}, {{4, 0.0f, false}}, {{4}}},
                             {0, 100, 0, 0, 2}, /*discount=*/0.5);
  BlindModel blind;
  PlannerOptions options = ScriptOptions();
  options.particles_per_node = 2;
  PftDpwPlanner planner(split, blind, options);
  ParticleSet root;
  root.states.resize(2, 1);
  root.states << 0.0f, 3.0f;
  root.weights.setConstant(2, 0.5f);
  PlannerWorkspace ws;
  Rng rng(1);
  auto r = planner.Plan(root, rng, StopCondition::Queries(1), ws);
  ASSERT_THAT(r, IsOk());
  EXPECT_DOUBLE_EQ(Root(*r, 0).q, 6.0);
}

// A chain 0 → 1 → 2 → … paying 1 per step, leaves worth 0, depth 2:
//   simulation 1: 1 (new child 1, leaf 0);  simulation 2: 1 + 1 (new child 2 below it);
//   simulation 3: 1 + 1 + 0 (child 2 is revisited at depth 0, where the search stops).
TEST(PftDpwRulesTest, SearchStopsAtTheDepthLimit) {
  std::vector<std::vector<ScriptedMove>> moves;
  for (int s = 0; s < 6; ++s) moves.push_back({{std::min(s + 1, 5), 1.0f, false}});
  const ScriptedDomain chain(moves, std::vector<double>(6, 0.0));
  PlannerOptions options = ScriptOptions();
  options.max_depth = 2;
  const PlanResult r = PlanFromZero(chain, options, 3);
  EXPECT_DOUBLE_EQ(Root(r, 0).q, (1.0 + 2.0 + 2.0) / 3);
  EXPECT_EQ(r.belief_nodes, 3);
  EXPECT_EQ(r.max_depth, 2);
  // Many more simulations never build below depth 2 nor collect more than two rewards.
  const PlanResult many = PlanFromZero(chain, options, 50);
  EXPECT_EQ(many.max_depth, 2);
  EXPECT_LE(Root(many, 0).q, 2.0);
}

// A chain 0 → 1 → 2 with no reward; state 2 is worth 8 as a leaf, depth 2. Simulation 1 returns
// 0 (leaf 1); simulation 2 returns 8 (node 1's only action now has Q = 8); in simulation 3 node 1
// revisits 2 at depth 0, its action's Q becomes (8 + 0)/2 = 4, and it passes up
// (1 − w)·0 + w·4. With w = 1/4 the root's Q is (0 + 8 + 1)/3 = 3; with w = 0, 8/3; with w = 1, 4.
TEST(PftDpwRulesTest, MaxBackupBlendsTheSampledReturnWithTheBestActionValue) {
  const ScriptedDomain chain({{{1}}, {{2}}, {{3}}, {{3}}}, {0, 0, 8, 0});
  PlannerOptions options = ScriptOptions();
  options.max_depth = 2;
  options.max_backup = 0.25;
  EXPECT_DOUBLE_EQ(Root(PlanFromZero(chain, options, 2), 0).q, 4.0);
  EXPECT_DOUBLE_EQ(Root(PlanFromZero(chain, options, 3), 0).q, 3.0);
  options.max_backup = 0.0;
  EXPECT_DOUBLE_EQ(Root(PlanFromZero(chain, options, 3), 0).q, 8.0 / 3);
  options.max_backup = 1.0;
  EXPECT_DOUBLE_EQ(Root(PlanFromZero(chain, options, 3), 0).q, 4.0);
}

// Root-parallel search merges the trees' root statistics: visits add up and Q is the
// visit-weighted mean, i.e. the mean of every simulation's return through that action. Arm 0 ends
// at once with 0; arm 1 leads to a state worth 10 as a leaf, from which both actions end with +4.
// With c = 0 each tree tries both arms once and then always arm 1, whose returns are 10 (the
// leaf), then 4 per revisit. 7 queries on 2 threads: tree 0 runs 4 (arm 1: 10, 4, 4 → Q 6),
// tree 1 runs 3 (arm 1: 10, 4 → Q 7); merged, arm 1 has 5 visits and Q (3·6 + 2·7)/5 = 6.4, arm 0
// 2 visits and Q 0. One tree of 7 would give arm 1 Q (10 + 5·4)/6 = 5.
TEST(PftDpwRulesTest, ParallelTreesMergeVisitsAndVisitWeightedQAtTheRoot) {
  const ScriptedDomain arms({{{1, 0.0f, true}, {2, 0.0f, false}},
                             {{1}, {1}},
                             {{3, 4.0f, true}, {3, 4.0f, true}},
                             {{3}, {3}}},
                            {0, 0, 10, 0});
  PlannerOptions options = ScriptOptions();
  options.exploration = 0.0;
  EXPECT_DOUBLE_EQ(Root(PlanFromZero(arms, options, 7), 1).q, 5.0);
  options.threads = 2;
  for (uint64_t seed : {1, 2, 3}) {
    const PlanResult r = PlanFromZero(arms, options, 7, seed);
    EXPECT_EQ(r.queries, 7);
    EXPECT_EQ(Root(r, 0).visits, 2);
    EXPECT_DOUBLE_EQ(Root(r, 0).q, 0.0);
    EXPECT_EQ(Root(r, 1).visits, 5);
    EXPECT_DOUBLE_EQ(Root(r, 1).q, 6.4);
    EXPECT_EQ(r.action, 1);
    // Tree 0: the root, two arm children and two below arm 1; tree 1: one fewer below arm 1.
    EXPECT_EQ(r.belief_nodes, 5 + 4);
    EXPECT_EQ(r.action_nodes, 4 + 3);
    EXPECT_EQ(r.max_depth, 2);
  }
}

// The merged choice is the highest merged Q, not the most visited action. Arm 0 returns 10 (its
// leaf) and then 1 per revisit, arm 1 a sure 3. With c = 0 each tree of 6 simulations tries both,
// then arm 0 while its Q (10, 5.5, 4, 3.25) beats 3, ending at 5 visits and Q 14/5 = 2.8.
// Merged over 2 trees: arm 0 has 10 visits and Q 2.8, arm 1 2 visits and Q 3: arm 1 is chosen.
TEST(PftDpwRulesTest, ParallelTreesChooseTheHighestMergedQ) {
  const ScriptedDomain arms({{{2, 0.0f, false}, {1, 3.0f, true}},
                             {{1}, {1}},
                             {{3, 1.0f, true}, {3, 1.0f, true}},
                             {{3}, {3}}},
                            {0, 0, 10, 0});
  PlannerOptions options = ScriptOptions();
  options.exploration = 0.0;
  options.threads = 2;
  const PlanResult r = PlanFromZero(arms, options, 12);
  EXPECT_EQ(Root(r, 0).visits, 10);
  EXPECT_DOUBLE_EQ(Root(r, 0).q, 2.8);
  EXPECT_EQ(Root(r, 1).visits, 2);
  EXPECT_DOUBLE_EQ(Root(r, 1).q, 3.0);
  EXPECT_EQ(r.action, 1);
}

}  // namespace
}  // namespace vts::planner
