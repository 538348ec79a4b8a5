#include "core/domain/floor_positioning.h"

#include <array>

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

constexpr int kEast = 0, kNorthEast = 1, kNorth = 2, kWest = 4, kSouth = 6;

Eigen::RowVectorXf State(float x, float y) { return Eigen::RowVector2f(x, y); }

TEST(FloorPositioningTest, WallDistancesInOpenSpace) {
  // (1.0, 0.25): no short wall in band; lower floor spans [0, 0.5].
  const auto d = FloorPositioning::WallDistances(1.0f, 0.25f);
  EXPECT_THAT(d[0], FloatNear(1.0f, 1e-6));
  EXPECT_THAT(d[1], FloatNear(0.25f, 1e-6));
  EXPECT_THAT(d[2], FloatNear(1.0f, 1e-6));
  EXPECT_THAT(d[3], FloatNear(0.25f, 1e-6));
  // Upper floor (0.3, 0.7): down to the middle wall 0.2, up to the ceiling 0.3.
  const auto u = FloorPositioning::WallDistances(0.3f, 0.7f);
  EXPECT_THAT(u[1], FloatNear(0.2f, 1e-6));
  EXPECT_THAT(u[3], FloatNear(0.3f, 1e-6));
}

TEST(FloorPositioningTest, ShortWallsCountOnlyInsideTheirBand) {
  // Lower band y in (0, 0.1): wall at x = 0.4 is 0.3 to the left of x = 0.7.
  const auto in_band = FloorPositioning::WallDistances(0.7f, 0.05f);
  EXPECT_THAT(in_band[0], FloatNear(0.3f, 1e-6));
  EXPECT_THAT(in_band[2], FloatNear(1.3f, 1e-6));
  // Same x at y = 0.2 is outside every band: the left distance is x itself.
  EXPECT_THAT(FloorPositioning::WallDistances(0.7f, 0.2f)[0], FloatNear(0.7f, 1e-6));
  // Upper floor band y in (0.9, 1): wall at x = 1.2 is 0.2 to the right of x = 1.0.
  EXPECT_THAT(FloorPositioning::WallDistances(1.0f, 0.95f)[2], FloatNear(0.2f, 1e-6));
  // Upper band (0.5, 0.6) at x = 1.5: wall 0.3 to the left.
  EXPECT_THAT(FloorPositioning::WallDistances(1.5f, 0.55f)[0], FloatNear(0.3f, 1e-6));
}

TEST(FloorPositioningTest, WallBands) {
  EXPECT_TRUE(FloorPositioning::InWallBand(0.05f));
  EXPECT_TRUE(FloorPositioning::InWallBand(0.45f));
  EXPECT_TRUE(FloorPositioning::InWallBand(0.55f));
  EXPECT_TRUE(FloorPositioning::InWallBand(0.95f));
  EXPECT_FALSE(FloorPositioning::InWallBand(0.25f));
  EXPECT_FALSE(FloorPositioning::InWallBand(0.75f));
}

// The mirror swaps the floors; the sensor reads the same at a state and its image wherever the
// floors look alike, which covers the start box x ∈ [0.8, 1.2], y ∈ (0.1, 0.4) ∪ (0.6, 0.9).
TEST(FloorPositioningTest, MirrorSwapsTheFloorsWhereTheyLookAlike) {
  FloorPositioning floor;
  StateMatrix s(3, 2);
  s << 1.0f, 0.2f, 0.9f, 0.85f, 1.2f, 0.5f;
  ASSERT_TRUE(floor.Mirror(s));
  EXPECT_FLOAT_EQ(s(0, 1), 0.7f);
  EXPECT_FLOAT_EQ(s(1, 1), 0.35f);
  EXPECT_FLOAT_EQ(s(2, 1), 0.0f);  // y = 0.5 counts as the upper floor
  EXPECT_FLOAT_EQ(s(1, 0), 0.9f);  // x is kept
  // Inside the box (its edges touch the bands, where a short wall counts or not by a float ulp).
  for (float x : {0.8f, 1.0f, 1.2f}) {
    for (float y : {0.11f, 0.25f, 0.39f}) {
      const std::array<float, 4> lower = FloorPositioning::WallDistances(x, y);
      const std::array<float, 4> upper = FloorPositioning::WallDistances(x, y + 0.5f);
      for (int k = 0; k < 4; ++k) EXPECT_NEAR(lower[k], upper[k], 1e-6) << x << ", " << y << ", " << k;
    }
  }
}

TEST(FloorPositioningTest, CollisionsWithBoxMiddleWallAndShortWalls) {
  EXPECT_TRUE(FloorPositioning::Collides(1.0f, 0.47f, 1.0f, 0.52f));   // crosses y = 0.5
  EXPECT_TRUE(FloorPositioning::Collides(0.02f, 0.3f, -0.03f, 0.3f));  // leaves the box
  EXPECT_FALSE(FloorPositioning::Collides(0.02f, 0.3f, 0.0f, 0.3f));   // x = 0 is inside
  EXPECT_TRUE(FloorPositioning::Collides(0.38f, 0.05f, 0.43f, 0.05f));  // short wall, in band
  EXPECT_FALSE(FloorPositioning::Collides(0.38f, 0.2f, 0.43f, 0.2f));   // same x, out of band
  // Ending inside the band is enough: s.y = 0.38 is out, s'.y = 0.43 is in (0.4, 0.5).
  EXPECT_TRUE(FloorPositioning::Collides(0.38f, 0.38f, 0.43f, 0.43f));
}

// The boundary cases below are where the reference environment's rules (closed walls judged in
// double) differ from a half-open or float reading of the same geometry.

TEST(FloorPositioningBoundaryTest, MiddleWallMayBeReachedButNotLeftVertically) {
  // Arriving exactly on y = 0.5 from either side is allowed: the move does not cross it.
  EXPECT_FALSE(FloorPositioning::Collides(1.0, 0.45, 1.0, 0.5));
  EXPECT_FALSE(FloorPositioning::Collides(1.0, 0.55, 1.0, 0.5));
  // From a point on the wall every move off it crosses it, upwards and downwards alike.
  EXPECT_TRUE(FloorPositioning::Collides(1.0, 0.5, 1.0, 0.55));
  EXPECT_TRUE(FloorPositioning::Collides(1.0, 0.5, 1.0, 0.45));
  EXPECT_TRUE(FloorPositioning::Collides(1.0, 0.5, 1.05, 0.55));
  EXPECT_FALSE(FloorPositioning::Collides(1.0, 0.5, 1.05, 0.5));

  FloorPositioning floor;
  Eigen::RowVectorXf on_wall = State(1.0f, 0.5f);
  EXPECT_TRUE(floor.Step(on_wall, kNorth, move_rng).blocked);
  EXPECT_TRUE(floor.Step(on_wall, kSouth, move_rng).blocked);
  EXPECT_FALSE(floor.Step(on_wall, kEast, move_rng).blocked);
  EXPECT_FLOAT_EQ(on_wall[0], 1.05f);
  EXPECT_EQ(on_wall[1], 0.5f);
}

TEST(FloorPositioningBoundaryTest, ShortWallMayBeReachedButNotLeftAcross) {
  // Wall x = 0.4 over y in (0, 0.1), at y = 0.05 (inside the band).
  EXPECT_FALSE(FloorPositioning::Collides(0.35, 0.05, 0.4, 0.05));  // arrives on it
  EXPECT_TRUE(FloorPositioning::Collides(0.4, 0.05, 0.45, 0.05));   // leaves it eastwards
  EXPECT_TRUE(FloorPositioning::Collides(0.4, 0.05, 0.35, 0.05));   // leaves it westwards
  EXPECT_FALSE(FloorPositioning::Collides(0.4, 0.05, 0.4, 0.1));    // moves along it
  // The band is open: on its edges y = 0 and y = 0.1 the wall does not block.
  EXPECT_FALSE(FloorPositioning::Collides(0.38, 0.1, 0.43, 0.1));
  EXPECT_FALSE(FloorPositioning::Collides(0.38, 0.0, 0.43, 0.0));
  // Either end of the move inside the band blocks the crossing.
  EXPECT_TRUE(FloorPositioning::Collides(0.38, 0.12, 0.43, 0.07));
  EXPECT_TRUE(FloorPositioning::Collides(0.38, 0.07, 0.43, 0.12));
  // Wall x = 1.2 over y in (0.5, 0.6): y = 0.5 itself is outside the band.
  EXPECT_FALSE(FloorPositioning::Collides(1.18, 0.5, 1.23, 0.5));
  EXPECT_TRUE(FloorPositioning::Collides(1.2, 0.55, 1.25, 0.55));
}

TEST(FloorPositioningBoundaryTest, BandEdgesAreJudgedInDouble) {
  FloorPositioning floor;
  // 0.4f is 0.4000000059604645 > 0.4, so y = 0.4f lies strictly inside the band (0.4, 0.5) of the
  // wall at x = 0.4 (a float comparison with 0.4f would say it is on the edge, outside).
  Eigen::RowVectorXf s = State(0.38f, 0.4f);
  EXPECT_TRUE(floor.Step(s, kEast, move_rng).blocked);
  EXPECT_NEAR(FloorPositioning::WallDistances(0.7f, 0.4f)[0], 0.7f - 0.4, 1e-7);
  // Moving south from 0.05f (0.0500000007450581) proposes 0.05f - 0.05 = 7.45e-10 > 0, not 0: the
  // agent stays strictly inside the lowest band, where the wall at x = 0.4 is seen.
  Eigen::RowVectorXf low = State(0.43f, 0.05f);
  EXPECT_FALSE(floor.Step(low, kSouth, move_rng).blocked);
  EXPECT_NEAR(low[1], 7.4505806e-10, 1e-15);
  EXPECT_NEAR(FloorPositioning::WallDistances(low[0], low[1])[0], 0.43f - 0.4, 1e-7);
}

TEST(FloorPositioningBoundaryTest, RadarIgnoresAShortWallItStandsOn) {
  // On the wall x = 0.4 inside its band: the wall is neither to the left nor to the right.
  const auto on = FloorPositioning::WallDistances(0.4, 0.05);
  EXPECT_DOUBLE_EQ(on[0], 0.4f);  // the box side
  EXPECT_DOUBLE_EQ(on[2], 1.6f);
  // A hair to the right, the wall is to the left.
  EXPECT_NEAR(FloorPositioning::WallDistances(0.4 + 1e-6, 0.05)[0], 1e-6, 1e-9);
  // On a band edge (y = 0.1) the wall is not seen at all.
  EXPECT_FLOAT_EQ(FloorPositioning::WallDistances(0.7, 0.1)[0], 0.7f);
}

TEST(FloorPositioningBoundaryTest, RadarSeesTheMiddleWallOnlyStrictlyAboveOrBelowAndInside) {
  // On y = 0.5 the middle wall is neither below nor above: the floor and the ceiling are.
  const auto on = FloorPositioning::WallDistances(1.0, 0.5);
  EXPECT_FLOAT_EQ(on[1], 0.5f);
  EXPECT_FLOAT_EQ(on[3], 0.5f);
  // On the side walls x = 0 and x = 2 the middle wall (open interval 0 < x < 2) is not seen.
  const auto left_side = FloorPositioning::WallDistances(0.0, 0.25);
  EXPECT_FLOAT_EQ(left_side[1], 0.25f);
  EXPECT_FLOAT_EQ(left_side[3], 0.75f);
  const auto right_side = FloorPositioning::WallDistances(2.0, 0.75);
  EXPECT_FLOAT_EQ(right_side[1], 0.75f);
  EXPECT_FLOAT_EQ(right_side[3], 0.25f);
  // Just inside, it is.
  EXPECT_FLOAT_EQ(FloorPositioning::WallDistances(0.01, 0.25)[3], 0.25f);
  EXPECT_FLOAT_EQ(FloorPositioning::WallDistances(1.99, 0.75)[1], 0.25f);
}

TEST(FloorPositioningBoundaryTest, DiscRadiusIsTheReferenceTenthInDouble) {
  // d² + 1e-6 = 0.0100000001: outside radius 0.1 (0.01), though inside 0.1f (0.0100000003).
  const double d = std::sqrt(0.01 - 1e-6 + 1e-10);
  EXPECT_FALSE(InDisc(FloorTask{}.goals[0], 2.0 - d, 0.25));
  EXPECT_TRUE(InDisc(FloorTask{}.goals[0], 2.0 - d + 1e-7, 0.25));
}

TEST(FloorPositioningTest, BlockedMoveStaysPutAndCostsShaping) {
  FloorPositioning floor;
  StateMatrix in(1, 2), out;
  in << 1.0f, 0.47f;
  TransitionOutcome outcome;
  floor.Transition(in, kNorth, move_rng, out, outcome);
  EXPECT_FLOAT_EQ(out(0, 0), 1.0f);
  EXPECT_FLOAT_EQ(out(0, 1), 0.47f);
  EXPECT_FLOAT_EQ(outcome.rewards[0], -1.0f);
  EXPECT_EQ(outcome.terminal[0], 0);
  Eigen::RowVectorXf s = State(1.0f, 0.47f);
  const EnvStep step = floor.Step(s, kNorth, move_rng);
  EXPECT_TRUE(step.blocked);
  EXPECT_EQ(step.reward, 0.0);
}

TEST(FloorPositioningTest, MoveIntoGoalThroughTheBoxWallIsAllowed) {
  FloorPositioning floor;
  // (1.97, 0.3) → (2.02, 0.3) leaves the box, but lies 0.054 from the goal (2, 0.25).
  Eigen::RowVectorXf s = State(1.97f, 0.3f);
  const EnvStep step = floor.Step(s, kEast, move_rng);
  EXPECT_TRUE(step.reached_goal);
  EXPECT_EQ(step.reward, 100.0);
  EXPECT_FLOAT_EQ(s[0], 2.02f);
  EXPECT_TRUE(floor.IsTerminal(s));
}

TEST(FloorPositioningTest, GoalBelongsToTheCurrentFloor) {
  FloorPositioning floor;
  // On the upper floor the goal is (0, 0.75); (2, 0.75) is the trap there.
  Eigen::RowVectorXf upper = State(1.87f, 0.75f);
  const EnvStep into_trap = floor.Step(upper, kEast, move_rng);
  EXPECT_FALSE(into_trap.reached_goal);
  EXPECT_EQ(into_trap.reward, -100.0);  // entered the trap disc: distance 0.13 → 0.08
  // Moving on inside the trap costs nothing more: only entering is punished.
  const EnvStep inside = floor.Step(upper, kEast, move_rng);
  EXPECT_EQ(inside.reward, 0.0);
  Eigen::RowVectorXf near_goal = State(0.08f, 0.75f);
  EXPECT_TRUE(floor.Step(near_goal, kWest, move_rng).reached_goal);
}

TEST(FloorPositioningTest, DiscBoundaryFollowsTheReferenceEpsilon) {
  // Squared distance exactly 0.01 (distance 0.1) is outside: d² + 1e-6 is not below 0.01.
  EXPECT_FALSE(InDisc(Disc{2.0f, 0.25f, 0.1f}, 1.9f, 0.25f));
  EXPECT_TRUE(InDisc(Disc{2.0f, 0.25f, 0.1f}, 1.91f, 0.25f));
}

TEST(FloorPositioningTest, PlannerRewardsPerParticle) {
  FloorPositioning floor;
  StateMatrix in(3, 2), out;
  in << 1.97f, 0.3f,   // reaches the goal
      1.87f, 0.75f,    // enters the upper trap
      1.0f, 0.25f;     // plain move
  TransitionOutcome outcome;
  floor.Transition(in, kEast, move_rng, out, outcome);
  EXPECT_FLOAT_EQ(outcome.rewards[0], 100.0f);
  EXPECT_FLOAT_EQ(outcome.rewards[1], -100.0f);
  EXPECT_FLOAT_EQ(outcome.rewards[2], -1.0f);
  EXPECT_EQ(outcome.terminal[0], 1);
  EXPECT_EQ(outcome.terminal[1], 0);
  EXPECT_FLOAT_EQ(out(2, 0), 1.05f);
}

TEST(FloorPositioningTest, DiagonalMoveIsLonger) {
  FloorPositioning floor;
  EXPECT_FLOAT_EQ(floor.ActionVector(kNorthEast).norm(), 0.05f * std::sqrt(2.0f));
  EXPECT_FLOAT_EQ(floor.ActionVector(kSouth)[1], -0.05f);
}

TEST(FloorPositioningTest, StartDistribution) {
  FloorPositioning floor;
  Rng rng(7);
  StateMatrix states;
  floor.SampleInitialStates(rng, 4000, states);
  int upper = 0;
  for (int i = 0; i < states.rows(); ++i) {
    EXPECT_GE(states(i, 0), 0.8f);
    EXPECT_LE(states(i, 0), 1.2f);
    const float y = states(i, 1) >= 0.5f ? states(i, 1) - 0.5f : states(i, 1);
    EXPECT_GE(y, 0.1f);
    EXPECT_LE(y, 0.4f);
    upper += states(i, 1) >= 0.5f;
  }
  // Bernoulli(0.5) floor: 2000 ± 4.5 standard deviations (sd = 31.6).
  EXPECT_NEAR(upper, 2000, 142);
}

TEST(FloorPositioningTest, SensorNoiseHasTheSpecifiedSpread) {
  FloorPositioning floor;
  Rng rng(3);
  const Eigen::RowVectorXf s = State(1.0f, 0.25f);
  double sum = 0, sq = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double e = floor.Sense(s, rng).values[0] - 1.0;
    sum += e;
    sq += e * e;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.0005);
  EXPECT_NEAR(std::sqrt(sq / n), 0.01, 0.0005);
}

TEST(FloorPositioningTest, RolloutValueOfACertainBelief) {
  FloorPositioning floor;
  ParticleSet belief;
  belief.Resize(2, 2);
  belief.states << 1.7f, 0.25f, 1.7f, 0.25f;  // 0.3 from the goal: ceil((0.3-0.1)/0.05) = 4 steps
  belief.SetUniformWeights();
  Rng rng(1);
  const double g4 = std::pow(0.99, 4);
  EXPECT_NEAR(floor.RolloutValue(belief, rng), -(1 - g4) / 0.01 + g4 * 100.0, 1e-3);
  // Half the belief on the other floor: agreement 0.5 - 0.5 = 0.
  belief.states(1, 1) = 0.75f;
  belief.states(1, 0) = 1.7f;
  const double v = floor.RolloutValue(belief, rng);
  EXPECT_LT(v, 0.0);
}

TEST(FloorPositioningTest, GreedyHeadsForTheGoalOfTheLikelierFloor) {
  FloorPositioning floor;
  ParticleSet belief;
  belief.Resize(3, 2);
  belief.states << 1.0f, 0.75f, 1.0f, 0.75f, 1.0f, 0.25f;
  belief.SetUniformWeights();
  // Mostly upper floor, whose goal is (0, 0.75) to the west; the mean y is 0.583.
  EXPECT_EQ(floor.GreedyAction(belief), 4);
}

TEST(FloorPositioningTest, ValidateObservation) {
  FloorPositioning floor;
  Observation ok;
  ok.values = {0.1f, 0.2f, 0.3f, 0.4f};
  EXPECT_THAT(floor.ValidateObservation(ok), IsOk());
  Observation short_obs;
  short_obs.values = {0.1f, 0.2f, 0.3f};
  EXPECT_THAT(floor.ValidateObservation(short_obs),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("has 3 values")));
  Observation nan_obs = ok;
  nan_obs.values[2] = std::nanf("");
  EXPECT_THAT(floor.ValidateObservation(nan_obs),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("value 2 is not finite")));
  // Sensor noise may take a reading a little past the map; huge finite values are no reading of
  // it (one of -5e37 overflowed floor/v1's proposer, found by fuzz_session).
  Observation noisy = ok;
  noisy.values = {-0.03f, 2.2f, -FloorPositioning::kObservationLimit, FloorPositioning::kObservationLimit};
  EXPECT_THAT(floor.ValidateObservation(noisy), IsOk());
  Observation huge = ok;
  huge.values[2] = -5.03185e37f;
  EXPECT_THAT(floor.ValidateObservation(huge),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("value 2 is -5.03185e+37")));
  huge.values[2] = 100.5f;
  EXPECT_THAT(floor.ValidateObservation(huge),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("lies in [-100, 100]")));
}

TEST(DomainFactoryTest, OverridesAndErrors) {
  TaskOverrides overrides;
  overrides.extra_traps.push_back(Region{1.0f, 0.25f, 0.1f});
  auto domain = MakeDomain("floor", overrides);
  ASSERT_THAT(domain, IsOk());
  Eigen::RowVectorXf s = State(0.88f, 0.25f);
  EXPECT_EQ((*domain)->Step(s, kEast, move_rng).reward, -100.0);  // distance 0.12 → 0.07: entered
  EXPECT_THAT(MakeDomain("maze"), StatusIs(absl::StatusCode::kInvalidArgument,
                                           HasSubstr("unknown domain 'maze'")));
  TaskOverrides bad;
  bad.extra_traps.push_back(Region{3.0f, 0.25f, 0.1f});
  EXPECT_THAT(MakeDomain("floor", bad), StatusIs(absl::StatusCode::kInvalidArgument,
                                                 HasSubstr("extra_traps[0]")));
  TaskOverrides rect;
  rect.goal = Region{1.0f, 0.25f, 0.0f, 0.2f, 0.2f};
  EXPECT_THAT(MakeDomain("floor", rect), StatusIs(absl::StatusCode::kInvalidArgument,
                                                  HasSubstr("goal: Floor Positioning regions are discs")));
}

}  // namespace
}  // namespace vts::domain

namespace vts::testing {
INSTANTIATE_TYPED_TEST_SUITE_P(Floor, DomainConformance,
                               DefaultConstructed<domain::FloorPositioning>);
}  // namespace vts::testing
