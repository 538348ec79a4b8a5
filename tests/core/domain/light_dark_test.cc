// File: light_dark_test.cc
// LightDark dynamics and rewards with hand-computed expectations: moves into pockets and into the
// solid band, heading updates, goal and trap rewards, the start distribution, the planner's
// heuristics, observation validation and the factory's "lightdark" branch.
#include "core/domain/light_dark.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/domain/domain_factory.h"
#include "tests/testing/domain_conformance.h"
#include "tests/testing/status_matchers.h"

namespace vts::domain {
namespace {

// The built-in domains' moves are deterministic and draw nothing from their Rng.
Rng move_rng(0);

using ::testing::FloatNear;
using ::testing::HasSubstr;
using vts::testing::IsOk;
using vts::testing::StatusIs;

constexpr int kEast = 0, kNorthEast = 1, kNorth = 2, kWest = 4, kSouth = 6, kSouthEast = 7;
constexpr float kPi = 3.14159265f;

Eigen::RowVectorXf State(float x, float y, float theta = 0.0f) {
  return Eigen::RowVector3f(x, y, theta);
}

TEST(LightDarkTest, SpecMatchesThePaper) {
  const LightDark ld;
  EXPECT_EQ(ld.spec().name, "lightdark");
  EXPECT_EQ(ld.spec().state_dim, 3);
  EXPECT_EQ(ld.spec().num_actions, 8);
  EXPECT_EQ(ld.spec().image_height, 32);
  EXPECT_EQ(ld.spec().image_channels, 3);
  EXPECT_EQ(ld.spec().max_steps, 200);
  EXPECT_DOUBLE_EQ(ld.spec().discount, 0.99);
  EXPECT_THAT(ld.ActionVector(kNorthEast)[0], FloatNear(0.2f, 1e-6));
  EXPECT_THAT(ld.ActionVector(kNorthEast)[1], FloatNear(0.2f, 1e-6));
}

TEST(LightDarkTest, FreeSpaceAndSolidBand) {
  EXPECT_TRUE(Hallway::IsFree(1.0f, 0.25f));    // the band's top edge is free
  EXPECT_FALSE(Hallway::IsFree(1.0f, 0.2f));    // solid band
  EXPECT_TRUE(Hallway::IsFree(4.2f, 0.05f));    // goal pocket
  EXPECT_TRUE(Hallway::IsFree(1.75f, 0.0f));    // trap pocket floor edge
  EXPECT_FALSE(Hallway::IsFree(3.9f, 0.1f));    // just west of the goal pocket
  EXPECT_FALSE(Hallway::IsFree(-0.01f, 1.0f));  // outside the arena
  EXPECT_FALSE(Hallway::IsFree(5.0f, 1.51f));
}

TEST(LightDarkTest, MoveIntoThePocketReachesTheGoal) {
  const LightDark ld;
  Eigen::RowVectorXf s = State(4.2f, 0.35f, 0.0f);
  const EnvStep step = ld.Step(s, kSouth, move_rng);  // (4.2, 0.15): inside the goal pocket
  EXPECT_TRUE(step.reached_goal);
  EXPECT_FALSE(step.blocked);
  EXPECT_DOUBLE_EQ(step.reward, 100.0);
  EXPECT_THAT(s[1], FloatNear(0.15f, 1e-6));
  EXPECT_THAT(s[2], FloatNear(6 * kPi / 4, 1e-5));  // heading became south
  EXPECT_TRUE(ld.IsTerminal(s));
}

TEST(LightDarkTest, MoveIntoTheSolidBandIsBlockedAndKeepsTheHeading) {
  const LightDark ld;
  Eigen::RowVectorXf s = State(3.0f, 0.35f, kPi / 2);
  const EnvStep step = ld.Step(s, kSouth, move_rng);  // (3.0, 0.15): solid
  EXPECT_TRUE(step.blocked);
  EXPECT_DOUBLE_EQ(step.reward, 0.0);
  EXPECT_FLOAT_EQ(s[0], 3.0f);
  EXPECT_FLOAT_EQ(s[1], 0.35f);
  EXPECT_FLOAT_EQ(s[2], kPi / 2);
  // Sideways out of a pocket into the band is blocked too: (1.9, 0.1) east → (2.1, 0.1).
  Eigen::RowVectorXf p = State(1.9f, 0.1f, 0.0f);
  EXPECT_TRUE(ld.Step(p, kEast, move_rng).blocked);
}

TEST(LightDarkTest, ArenaBoundsBlock) {
  const LightDark ld;
  Eigen::RowVectorXf s = State(8.4f, 1.4f, 0.0f);
  EXPECT_TRUE(ld.Step(s, kNorthEast, move_rng).blocked);  // (8.6, 1.6)
  EXPECT_TRUE(ld.Step(s, kEast, move_rng).blocked);       // (8.6, 1.4)
  EXPECT_FALSE(ld.Step(s, kWest, move_rng).blocked);      // (8.2, 1.4)
  EXPECT_FLOAT_EQ(s[2], kPi);                   // heading west
}

TEST(LightDarkTest, SuccessfulMoveSetsTheHeading) {
  const LightDark ld;
  for (int a = 0; a < 8; ++a) {
    Eigen::RowVectorXf s = State(5.0f, 1.0f, 0.0f);
    ASSERT_FALSE(ld.Step(s, a, move_rng).blocked);
    EXPECT_THAT(s[2], FloatNear(a * kPi / 4, 1e-5)) << "action " << a;
  }
}

TEST(LightDarkTest, TrapCostsEveryStepAndDoesNotEndTheEpisode) {
  const LightDark ld;
  Eigen::RowVectorXf s = State(1.7f, 0.35f);
  EnvStep step = ld.Step(s, kSouth, move_rng);  // (1.7, 0.15): trap pocket [1.5, 2]
  EXPECT_DOUBLE_EQ(step.reward, -100.0);
  EXPECT_FALSE(step.reached_goal);
  EXPECT_FALSE(ld.IsTerminal(s));
  step = ld.Step(s, kSouth, move_rng);  // (1.7, -0.05): outside the arena, blocked, not in the trap
  EXPECT_TRUE(step.blocked);
  EXPECT_DOUBLE_EQ(step.reward, 0.0);
  step = ld.Step(s, kEast, move_rng);  // (1.9, 0.15): still in the trap: costs again
  EXPECT_DOUBLE_EQ(step.reward, -100.0);
}

TEST(LightDarkTest, TransitionRewardsShapingAndTerminalMask) {
  const LightDark ld;
  StateMatrix in(4, 3);
  in << 4.2f, 0.35f, 0.0f,  // → goal
      1.7f, 0.35f, 0.0f,    // → trap
      3.0f, 0.35f, 0.0f,    // → blocked by the band
      3.0f, 1.0f, 0.0f;     // → free move
  StateMatrix out;
  TransitionOutcome outcome;
  ld.Transition(in, kSouth, move_rng, out, outcome);
  EXPECT_FLOAT_EQ(outcome.rewards[0], 100.0f);
  EXPECT_FLOAT_EQ(outcome.rewards[1], -100.0f);
  EXPECT_FLOAT_EQ(outcome.rewards[2], -1.0f);
  EXPECT_FLOAT_EQ(outcome.rewards[3], -1.0f);
  EXPECT_EQ(outcome.terminal, (std::vector<unsigned char>{1, 0, 0, 0}));
  EXPECT_FLOAT_EQ(out(2, 1), 0.35f);
  EXPECT_FLOAT_EQ(out(2, 2), 0.0f);  // blocked: heading kept
  EXPECT_THAT(out(3, 1), FloatNear(0.8f, 1e-6));
  EXPECT_THAT(out(3, 2), FloatNear(6 * kPi / 4, 1e-5));
}

TEST(LightDarkTest, GoalOverrideMakesTheDefaultPocketOrdinarySpace) {
  StateMatrix in(1, 3);
  in.row(0) = Eigen::RowVector3f(4.2f, 0.1f, 3 * kPi / 2);
  StateMatrix out;
  TransitionOutcome outcome;
  LightDarkTask task;
  task.goal = Rect{6.5f, 0.0f, 0.5f, 0.25f};
  const LightDark other(task);
  other.Transition(in.topRows(1), kSouth, move_rng, out, outcome);
  EXPECT_FLOAT_EQ(out(0, 0), 4.2f);  // blocked by the arena's south edge
  EXPECT_FLOAT_EQ(out(0, 1), 0.1f);
}

TEST(LightDarkTest, ExtraTrapsAndGoalOverride) {
  LightDarkTask task;
  task.extra_traps.push_back(Rect{2.0f, 0.5f, 0.5f, 0.5f});
  task.goal = Rect{6.5f, 0.0f, 0.5f, 0.25f};  // the east trap pocket becomes the goal
  const LightDark ld(task);
  Eigen::RowVectorXf s = State(2.1f, 0.4f);
  EXPECT_DOUBLE_EQ(ld.Step(s, kNorth, move_rng).reward, -100.0);  // (2.1, 0.6) in the extra trap
  Eigen::RowVectorXf g = State(6.7f, 0.35f);
  const EnvStep step = ld.Step(g, kSouth, move_rng);  // goal and (still) trap pocket: +100 - 100
  EXPECT_TRUE(step.reached_goal);
  EXPECT_DOUBLE_EQ(step.reward, 0.0);
}

TEST(LightDarkTest, SpuriousTrapsFollowTheSpec) {
  Rng rng(3);
  for (int k = 0; k < 200; ++k) {
    const std::vector<Rect> t = LightDarkTask::SampleSpuriousTraps(rng);
    ASSERT_EQ(t.size(), 2u);
    EXPECT_GE(t[0].x, 0.0f);
    EXPECT_LT(t[0].x, 4.0f);
    EXPECT_GE(t[1].x, 4.5f);
    EXPECT_LT(t[1].x, 8.0f);
    for (const Rect& r : t) {
      EXPECT_GE(r.y, 0.5f);
      EXPECT_LT(r.y, 0.75f);
      EXPECT_FLOAT_EQ(r.width, 0.5f);
      EXPECT_FLOAT_EQ(r.height, 0.5f);
    }
  }
}

TEST(LightDarkTest, StartDistributionBounds) {
  const LightDark ld;
  Rng rng(7);
  StateMatrix s;
  ld.SampleInitialStates(rng, 5000, s);
  ASSERT_EQ(s.rows(), 5000);
  std::vector<int> headings(8, 0);
  for (int i = 0; i < s.rows(); ++i) {
    EXPECT_GE(s(i, 0), 0.0f);
    EXPECT_LE(s(i, 0), 8.5f);
    EXPECT_FALSE(Hallway::OverPocket(s(i, 0))) << s(i, 0);
    EXPECT_GE(s(i, 1), 0.25f);
    EXPECT_LE(s(i, 1), 0.5f);
    const int k = static_cast<int>(std::lround(s(i, 2) / (kPi / 4)));
    ASSERT_GE(k, 0);
    ASSERT_LT(k, 8);
    EXPECT_THAT(s(i, 2), FloatNear(k * kPi / 4, 1e-5));
    ++headings[k];
  }
  for (int k = 0; k < 8; ++k) EXPECT_GT(headings[k], 5000 / 8 - 150) << k;
}

TEST(LightDarkTest, RolloutValueRewardsAConcentratedBelief) {
  const LightDark ld;
  Rng rng(1);
  ParticleSet tight, spread, spread_light;
  tight.Resize(10, 3);
  spread.Resize(10, 3);
  spread_light.Resize(10, 3);
  for (int i = 0; i < 10; ++i) {
    tight.states.row(i) = Eigen::RowVector3f(4.25f, 0.35f, 0.0f);  // one step from the goal
    spread.states.row(i) = Eigen::RowVector3f(0.8f * i + 0.2f, 0.35f, 0.0f);
    spread_light.states.row(i) = Eigen::RowVector3f(0.8f * i + 0.2f, 1.0f, 0.0f);
  }
  tight.SetUniformWeights();
  spread.SetUniformWeights();
  spread_light.SetUniformWeights();
  // n = 1 step: -1 + 0.99·100·1 (walking straight beats the detour to the light).
  EXPECT_NEAR(ld.RolloutValue(tight, rng), -1.0 + 99.0, 1e-4);  // float weights
  // In the light there is no better option than walking: a spread belief is worth little.
  EXPECT_LT(ld.RolloutValue(spread_light, rng), 0.0);
  // In the dark a spread belief is worth the detour north into the light, then the walk, at
  // kLightAgreement: positive, but below the concentrated belief.
  const double v = ld.RolloutValue(spread, rng);
  EXPECT_GT(v, 0.0);
  EXPECT_LT(v, ld.RolloutValue(tight, rng) - 20.0);
  // Deterministic (an expectation over the particles, not a draw), and closer to the light is
  // worth more.
  EXPECT_EQ(ld.RolloutValue(spread, rng), v);
  ParticleSet north = spread;
  north.states.col(1).setConstant(0.55f);
  EXPECT_GT(ld.RolloutValue(north, rng), v);
}

TEST(LightDarkTest, RolloutValueChargesABlindClimbThroughAnExtraTrap) {
  // Two far-apart particles in the dark: neither agrees with the other, so each is worth the
  // detour north. The one at x = 1 climbs 3 steps (y 0.55, 0.75, 0.95) inside the extra trap
  // x ∈ [0.9, 1.4], y ∈ [0.5, 1]: 100 + 99 + 98.01 = 297.01, more than the detour is worth, so its
  // value falls from the detour's (15 steps at agreement 0.8: 0.8·100·0.99^15 − (1 − 0.99^15)/0.01
  // = 54.8105) to walking now with agreement 0 (−13.9942). Mean of two: −34.4024.
  ParticleSet belief;
  belief.Resize(2, 3);
  belief.states.row(0) = Eigen::RowVector3f(1.0f, 0.35f, 0.0f);
  belief.states.row(1) = Eigen::RowVector3f(3.0f, 0.35f, 0.0f);
  belief.SetUniformWeights();
  Rng rng(1);
  const double free_climb = LightDark().RolloutValue(belief, rng);
  LightDarkTask task;
  task.extra_traps.push_back(Rect{0.9f, 0.5f, 0.5f, 0.5f});
  EXPECT_NEAR(LightDark(task).RolloutValue(belief, rng) - free_climb, -34.4024, 1e-3);
  // A trap beside the columns, or above the light line the climb stops at, changes nothing.
  LightDarkTask beside, above;
  beside.extra_traps.push_back(Rect{1.5f, 0.5f, 0.5f, 0.5f});
  above.extra_traps.push_back(Rect{0.9f, 1.0f, 0.5f, 0.5f});
  EXPECT_EQ(LightDark(beside).RolloutValue(belief, rng), free_climb);
  EXPECT_EQ(LightDark(above).RolloutValue(belief, rng), free_climb);
}

// Roughening moves (x, y) only, never into solid wall or the goal: particles at the goal
// pocket's mouth and against the wall beside it stay free and outside the goal, headings kept.
TEST(LightDarkTest, RoughenKeepsHeadingsAndFreeSpaceOutsideTheGoal) {
  const LightDark ld;
  StateMatrix states(200, 3);
  for (int i = 0; i < 200; ++i) {
    states.row(i) = i % 2 == 0 ? State(4.25f, 0.26f, kPi / 2) : State(3.9f, 0.26f, kPi);
  }
  const StateMatrix before = states;
  Rng rng(3);
  ld.Roughen(states, 150, 0.1, rng);
  int moved = 0;
  for (int i = 0; i < 200; ++i) {
    EXPECT_EQ(states(i, 2), before(i, 2));
    EXPECT_TRUE(Hallway::IsFree(states(i, 0), states(i, 1))) << i;
    EXPECT_FALSE(ld.IsTerminal(states.row(i))) << i;
    if (states.row(i) != before.row(i)) ++moved;
    if (i >= 150) {
      EXPECT_EQ(states.row(i), before.row(i));  // beyond `count`
    }
  }
  EXPECT_GT(moved, 100);  // about half of the draws at the goal's mouth land in the pocket
}

TEST(LightDarkTest, GreedyActionWalksToThePocket) {
  const LightDark ld;
  ParticleSet b;
  b.Resize(1, 3);
  b.SetUniformWeights();
  b.states.row(0) = Eigen::RowVector3f(1.0f, 0.4f, 0.0f);
  EXPECT_EQ(ld.GreedyAction(b), kEast);
  b.states.row(0) = Eigen::RowVector3f(1.0f, 1.2f, 0.0f);
  EXPECT_EQ(ld.GreedyAction(b), kSouthEast);
  b.states.row(0) = Eigen::RowVector3f(4.3f, 0.4f, 0.0f);
  EXPECT_EQ(ld.GreedyAction(b), kSouth);
  b.states.row(0) = Eigen::RowVector3f(6.0f, 0.4f, 0.0f);
  EXPECT_EQ(ld.GreedyAction(b), kWest);
}

TEST(LightDarkTest, BeliefErrorIgnoresTheHeading) {
  const LightDark ld;
  EXPECT_NEAR(ld.BeliefError(State(1.0f, 1.0f, 0.0f), State(1.3f, 1.4f, 3.0f)), 0.5, 1e-6);
}

TEST(LightDarkTest, ValidateObservation) {
  const LightDark ld;
  Rng rng(2);
  EXPECT_THAT(ld.ValidateObservation(ld.Sense(State(2.0f, 1.0f), rng)), IsOk());
  Observation vec;
  vec.values = {1, 2, 3, 4};
  EXPECT_THAT(ld.ValidateObservation(vec),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("32x32x3")));
  Observation small;
  small.height = small.width = 16;
  small.channels = 3;
  small.pixels.resize(16 * 16 * 3);
  EXPECT_THAT(ld.ValidateObservation(small),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("16x16x3")));
  Observation short_buffer = ld.RenderClean(State(2.0f, 1.0f));
  short_buffer.pixels.pop_back();
  EXPECT_THAT(ld.ValidateObservation(short_buffer),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("3071 bytes")));
}

TEST(LightDarkTest, FactoryBuildsLightDarkWithOverrides) {
  TaskOverrides overrides;
  overrides.extra_traps.push_back(Region{.x = 1.0f, .y = 0.5f, .width = 0.5f, .height = 0.5f});
  auto domain = MakeDomain("lightdark", overrides);
  ASSERT_THAT(domain, IsOk());
  EXPECT_EQ((*domain)->spec().name, "lightdark");
  const auto* ld = dynamic_cast<const LightDark*>(domain->get());
  ASSERT_NE(ld, nullptr);
  EXPECT_EQ(ld->traps().size(), 3u);
  auto occluded = MakeDomain("lightdark-occlusion");
  ASSERT_THAT(occluded, IsOk());
  EXPECT_EQ(dynamic_cast<const LightDark&>(**occluded).task().noise, ImageNoise::kOcclusion);
  TaskOverrides disc;
  disc.extra_traps.push_back(Region{.x = 1.0f, .y = 0.5f, .radius = 0.1f});
  EXPECT_THAT(MakeDomain("lightdark", disc),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("rectangles")));
  TaskOverrides outside;
  outside.goal = Region{.x = 8.3f, .y = 0.0f, .width = 0.5f, .height = 0.25f};
  EXPECT_THAT(MakeDomain("lightdark", outside),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("goal")));
}

}  // namespace
}  // namespace vts::domain

namespace vts::testing {
// The three tasks of the paper's table: the plain task, spurious traps, occlusions.
struct LightDarkWithTraps {
  static std::unique_ptr<const domain::Domain> Make() {
    domain::LightDarkTask task;
    task.extra_traps = {{1.0f, 0.5f, 0.5f, 0.5f}, {5.0f, 0.6f, 0.5f, 0.5f}};
    return std::make_unique<domain::LightDark>(task);
  }
};
struct LightDarkWithOcclusions {
  static std::unique_ptr<const domain::Domain> Make() {
    domain::LightDarkTask task;
    task.noise = domain::ImageNoise::kOcclusion;
    return std::make_unique<domain::LightDark>(task);
  }
};
INSTANTIATE_TYPED_TEST_SUITE_P(LightDark, DomainConformance, DefaultConstructed<domain::LightDark>);
INSTANTIATE_TYPED_TEST_SUITE_P(LightDarkTraps, DomainConformance, LightDarkWithTraps);
INSTANTIATE_TYPED_TEST_SUITE_P(LightDarkOcclusions, DomainConformance, LightDarkWithOcclusions);
}  // namespace vts::testing
