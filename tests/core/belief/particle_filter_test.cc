#include "core/belief/particle_filter.h"

#include <cmath>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/domain/floor_positioning.h"
#include "core/domain/light_dark.h"
#include "core/models/floor_oracle_model.h"
#include "tests/testing/status_matchers.h"

namespace vts::belief {
namespace {

using vts::testing::StatusIs;

class ParticleFilterTest : public ::testing::Test {
 protected:
  domain::FloorPositioning floor_;
  models::FloorOracleModel oracle_;
  ParticleFilter filter_{floor_, oracle_, FilterOptions{}};
  Rng rng_for_predict{0};  // Floor's moves draw nothing
};

TEST_F(ParticleFilterTest, ProposalCountsFollowTheDecaySchedule) {
  // ⌊30·0.9^t⌋ at the resampling steps: 30, 21, 15, 11, ... and none from t = 33.
  EXPECT_EQ(filter_.ProposalCount(0), 30);
  EXPECT_EQ(filter_.ProposalCount(1), 27);
  EXPECT_EQ(filter_.ProposalCount(3), 21);
  EXPECT_EQ(filter_.ProposalCount(6), 15);
  EXPECT_EQ(filter_.ProposalCount(9), 11);
  EXPECT_EQ(filter_.ProposalCount(30), 1);
  EXPECT_EQ(filter_.ProposalCount(33), 0);
}

TEST_F(ParticleFilterTest, MinProposalsIsAFloorUnderTheSchedule) {
  FilterOptions options;
  options.min_proposals = 3;
  ParticleFilter floored(floor_, oracle_, options);
  EXPECT_EQ(floored.ProposalCount(0), 30);   // the schedule where it is higher
  EXPECT_EQ(floored.ProposalCount(30), 3);   // ⌊30·0.9^30⌋ = 1
  EXPECT_EQ(floored.ProposalCount(99), 3);   // 0 without the floor
  options.min_proposals = 101;
  EXPECT_THAT(options.Validate(), StatusIs(absl::StatusCode::kInvalidArgument,
                                           ::testing::HasSubstr("min_proposals is 101")));
  options.min_proposals = -1;
  EXPECT_THAT(options.Validate(), StatusIs(absl::StatusCode::kInvalidArgument));
}

TEST_F(ParticleFilterTest, InitializeGivesUniformWeights) {
  Rng rng(1);
  const ParticleBelief b = filter_.Initialize(rng);
  ASSERT_EQ(b.particles.size(), 100);
  EXPECT_EQ(b.step, 0);
  EXPECT_NEAR(b.particles.weights.sum(), 1.0, 1e-5);
  EXPECT_FLOAT_EQ(b.particles.weights[17], 0.01f);
}

TEST_F(ParticleFilterTest, ReweightNormalizesAndFavoursConsistentParticles) {
  ParticleBelief b;
  b.particles.Resize(2, 2);
  b.particles.states << 1.0f, 0.25f, 1.0f, 0.3f;
  b.particles.SetUniformWeights();
  // Observation of (1.0, 0.25) without noise: particle 0 fits exactly, particle 1 is 0.05 off in
  // d_down and d_up, so its log-likelihood is lower by 2·0.05²/(2·0.01²) = 25.
  Features o(4);
  o << 1.0f, 0.25f, 1.0f, 0.25f;
  ASSERT_TRUE(filter_.Reweight(o, b));
  EXPECT_NEAR(b.particles.weights.sum(), 1.0, 1e-6);
  EXPECT_NEAR(b.particles.weights[1] / b.particles.weights[0], std::exp(-25.0), 1e-12);
}

TEST_F(ParticleFilterTest, ReferenceRuleIsFlat) {
  FilterOptions options;
  options.likelihood_rule = LikelihoodRule::kReferenceAdditive;
  ParticleFilter reference(floor_, oracle_, options);
  ParticleBelief b;
  b.particles.Resize(2, 2);
  b.particles.SetUniformWeights();
  Eigen::VectorXf scores(2), log_w = Eigen::VectorXf::Zero(2);
  scores << 0.0f, -100.0f;  // sigmoid: 0.5 and ~0
  ApplyLikelihood(LikelihoodRule::kReferenceAdditive, scores, log_w);
  EXPECT_NEAR(log_w[0], 0.5, 1e-6);
  EXPECT_NEAR(log_w[1], 0.0, 1e-6);
  log_w.setZero();
  ApplyLikelihood(LikelihoodRule::kProbability, scores, log_w);
  EXPECT_NEAR(log_w[0], std::log(0.5), 1e-6);
  EXPECT_NEAR(log_w[1], -100.0, 1e-3);
}

TEST_F(ParticleFilterTest, DepletionLeavesUniformWeights) {
  ParticleBelief b;
  b.particles.Resize(3, 2);
  b.particles.weights << 0.5f, 0.5f, 0.0f;
  Eigen::VectorXf log_w = b.particles.weights.array().log().matrix();
  log_w.setConstant(-INFINITY);
  EXPECT_FALSE(NormalizeLogWeights(log_w));
  EXPECT_FLOAT_EQ(log_w[2], 1.0f / 3.0f);
}

TEST_F(ParticleFilterTest, ResampleOnlyOnScheduleAndInjectProposals) {
  Rng rng(5);
  ParticleBelief b = filter_.Initialize(rng);
  b.particles.weights.setZero();
  b.particles.weights[0] = 1.0f;  // all mass on particle 0
  const Eigen::RowVectorXf heavy = b.particles.states.row(0);
  Features o(4);
  o << 1.5f, 0.25f, 0.5f, 0.25f;  // a place far from the start region: (1.5, 0.25) or (1.5, 0.75)
  b.step = 1;
  ParticleBelief untouched = b;
  filter_.ResampleIfDue(o, rng, b);
  EXPECT_EQ(b.particles.states, untouched.particles.states);  // step 1: not a resampling step
  b.step = 3;
  filter_.ResampleIfDue(o, rng, b);
  ASSERT_EQ(b.particles.size(), 100);
  EXPECT_FLOAT_EQ(b.particles.weights[0], 0.01f);
  for (int i = 0; i < 79; ++i) EXPECT_EQ(b.particles.states.row(i), heavy);  // 100 - 21
  for (int i = 79; i < 100; ++i) {
    EXPECT_NEAR(b.particles.states(i, 0), 1.5f, 0.05f);  // proposals near the observation
  }
}

// Roughening moves the resampled copies (all of particle 0 here) by about its σ and leaves the
// proposals as P drew them; off, the copies are exact (the test above).
TEST_F(ParticleFilterTest, RougheningJittersTheResampledCopiesOnly) {
  FilterOptions options;
  options.roughening = 0.02;
  ParticleFilter rough(floor_, oracle_, options);
  Rng rng(5);
  ParticleBelief b = rough.Initialize(rng);
  b.particles.weights.setZero();
  b.particles.weights[0] = 1.0f;
  const Eigen::RowVectorXf heavy = b.particles.states.row(0);
  Features o(4);
  o << 1.5f, 0.25f, 0.5f, 0.25f;
  b.step = 3;
  rough.ResampleIfDue(o, rng, b);
  ASSERT_EQ(b.particles.size(), 100);
  double squares = 0.0;
  int moved = 0;
  for (int i = 0; i < 79; ++i) {
    const Eigen::RowVectorXf d = b.particles.states.row(i) - heavy;
    squares += d.squaredNorm();
    if (d.norm() > 0.0f) ++moved;
  }
  EXPECT_EQ(moved, 79);
  // E‖d‖² = 2σ² = 8e-4 for the two coordinates; 79 draws put the mean well within a factor 2.
  EXPECT_NEAR(squares / 79, 8e-4, 4e-4);
  for (int i = 79; i < 100; ++i) EXPECT_NEAR(b.particles.states(i, 0), 1.5f, 0.05f);
  options.roughening = -0.1;
  EXPECT_THAT(options.Validate(), StatusIs(absl::StatusCode::kInvalidArgument,
                                           ::testing::HasSubstr("roughening is -0.1")));
  options.roughening = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(options.Validate(), StatusIs(absl::StatusCode::kInvalidArgument));
}

TEST_F(ParticleFilterTest, PredictMovesEveryParticleAndCountsSteps) {
  ParticleBelief b;
  b.particles.Resize(2, 2);
  b.particles.states << 1.0f, 0.25f, 1.0f, 0.47f;
  b.particles.SetUniformWeights();
  filter_.Predict(2, rng_for_predict, b);  // north
  EXPECT_FLOAT_EQ(b.particles.states(0, 1), 0.3f);
  EXPECT_FLOAT_EQ(b.particles.states(1, 1), 0.47f);  // blocked by the middle wall
  EXPECT_EQ(b.step, 1);
}

TEST_F(ParticleFilterTest, PredictDropsParticlesThatReachedTheGoal) {
  ParticleBelief b;
  b.particles.Resize(2, 2);
  b.particles.states << 1.97f, 0.3f, 1.0f, 0.3f;  // the first one enters the goal (2, 0.25)
  b.particles.weights << 0.75f, 0.25f;
  EXPECT_TRUE(filter_.Predict(0, rng_for_predict, b));  // east
  EXPECT_FLOAT_EQ(b.particles.weights[0], 0.0f);
  EXPECT_FLOAT_EQ(b.particles.weights[1], 1.0f);
  // When every particle reaches the goal while the episode goes on, none is left.
  b.particles.states << 1.97f, 0.3f, 1.97f, 0.25f;
  b.particles.SetUniformWeights();
  EXPECT_FALSE(filter_.Predict(0, rng_for_predict, b));
  EXPECT_FLOAT_EQ(b.particles.weights[0], 0.5f);
}

TEST_F(ParticleFilterTest, HoldGoalParticlesKeepsThemWhereTheyWere) {
  FilterOptions options;
  options.hold_goal_particles = 1;
  const ParticleFilter filter(floor_, oracle_, options);
  ParticleBelief b;
  b.particles.Resize(2, 2);
  b.particles.states << 1.97f, 0.3f, 1.0f, 0.3f;  // the first one enters the goal (2, 0.25)
  b.particles.weights << 0.75f, 0.25f;
  EXPECT_TRUE(filter.Predict(0, rng_for_predict, b));  // east
  EXPECT_FLOAT_EQ(b.particles.states(0, 0), 1.97f);  // held, weight kept
  EXPECT_FLOAT_EQ(b.particles.weights[0], 0.75f);
  EXPECT_FLOAT_EQ(b.particles.states(1, 0), 1.05f);  // moved as before
  EXPECT_EQ(b.step, 1);
  // Even when every particle reaches the goal, the belief is not depleted.
  b.particles.states << 1.97f, 0.3f, 1.97f, 0.25f;
  EXPECT_TRUE(filter.Predict(0, rng_for_predict, b));
  EXPECT_FLOAT_EQ(b.particles.states(1, 0), 1.97f);
}

TEST_F(ParticleFilterTest, MirroredStartPairsEachParticleWithItsOtherFloorImage) {
  FilterOptions options;
  options.mirrored_start = true;
  const ParticleFilter mirrored(floor_, oracle_, options);
  Rng rng(3), same(3);
  const ParticleBelief b = mirrored.Initialize(rng);
  const ParticleBelief plain = filter_.Initialize(same);
  ASSERT_EQ(b.particles.size(), 100);
  int upper = 0;
  for (int i = 0; i < 50; ++i) {
    // The first half is the plain draw; particle i + 50 is particle i on the other floor.
    EXPECT_EQ(b.particles.states.row(i), plain.particles.states.row(i));
    EXPECT_FLOAT_EQ(b.particles.states(i + 50, 0), b.particles.states(i, 0));
    EXPECT_FLOAT_EQ(std::abs(b.particles.states(i + 50, 1) - b.particles.states(i, 1)), 0.5f);
    upper += domain::FloorPositioning::IsUpperFloor(b.particles.states(i, 1)) +
             domain::FloorPositioning::IsUpperFloor(b.particles.states(i + 50, 1));
  }
  EXPECT_EQ(upper, 50);  // exactly even, where 100 independent draws are not
  EXPECT_FLOAT_EQ(b.particles.weights[99], 0.01f);
}

// Light-Dark has no mirror; the start draws stay independent (the model is not consulted).
TEST(ParticleFilterMirrorTest, ADomainWithoutAMirrorKeepsItsIndependentDraws) {
  domain::LightDark light_dark;
  models::FloorOracleModel unused;
  FilterOptions options;
  options.mirrored_start = true;
  Rng rng(4), same(4);
  const ParticleBelief b = ParticleFilter(light_dark, unused, options).Initialize(rng);
  options.mirrored_start = false;
  const ParticleBelief plain = ParticleFilter(light_dark, unused, options).Initialize(same);
  EXPECT_EQ(b.particles.states, plain.particles.states);
  EXPECT_NE(b.particles.states.row(60), b.particles.states.row(10));  // no copies
}

// The oracle's score is the log-density of the sensor noise (σ = 0.01): highest at the true
// distances, far lower 0.1 away. A belief that scores below reseed_below counts as depleted.
TEST_F(ParticleFilterTest, ReseedBelowDepletesABeliefTheObservationRulesOut) {
  ParticleBelief b;
  b.particles.Resize(2, 2);
  b.particles.states << 1.0f, 0.25f, 1.1f, 0.25f;  // distances [1, .25, 1, .25] and [1.1, .25, .9, .25]
  b.particles.weights << 0.5f, 0.5f;
  Features o(4);
  o << 1.0f, 0.25f, 1.0f, 0.25f;  // exactly what (1, 0.25) reads
  Eigen::VectorXf scores;
  oracle_.Density(o, b.particles.states, scores);
  FilterOptions options;
  options.reseed_below = scores[0] - 1.0;  // the first particle passes
  ParticleBelief kept = b;
  EXPECT_TRUE(ParticleFilter(floor_, oracle_, options).Reweight(o, kept));
  EXPECT_GT(kept.particles.weights[0], 0.99f);
  options.reseed_below = scores[0] + 1.0;  // no particle does
  ParticleBelief lost = b;
  lost.particles.weights << 0.9f, 0.1f;
  EXPECT_FALSE(ParticleFilter(floor_, oracle_, options).Reweight(o, lost));
  EXPECT_FLOAT_EQ(lost.particles.weights[0], 0.5f);  // uniform, as on depletion
  EXPECT_EQ(lost.particles.states, b.particles.states);
  // A particle without weight (dropped at the goal) does not count as explaining it.
  ASSERT_LT(scores[1], scores[0] - 10.0f);  // 0.1 off in two distances
  options.reseed_below = (scores[0] + scores[1]) / 2;
  ParticleBelief only_second = b;
  only_second.particles.weights << 0.0f, 1.0f;
  EXPECT_FALSE(ParticleFilter(floor_, oracle_, options).Reweight(o, only_second));
}

TEST_F(ParticleFilterTest, ReseedDrawsEveryParticleFromTheProposer) {
  Rng rng(8);
  ParticleBelief b = filter_.Initialize(rng);
  Features o(4);
  o << 1.5f, 0.25f, 0.5f, 0.25f;
  filter_.Reseed(o, rng, b);
  ASSERT_EQ(b.particles.size(), 100);
  for (int i = 0; i < 100; ++i) EXPECT_NEAR(b.particles.states(i, 0), 1.5f, 0.05f);
  EXPECT_FLOAT_EQ(b.particles.weights[99], 0.01f);
}

TEST(FilterOptionsTest, Validate) {
  FilterOptions o;
  o.num_particles = 0;
  EXPECT_THAT(o.Validate(), StatusIs(absl::StatusCode::kInvalidArgument));
  o = FilterOptions{};
  o.proposal_fraction = 1.5;
  EXPECT_THAT(o.Validate(), StatusIs(absl::StatusCode::kInvalidArgument));
  o = FilterOptions{};
  o.hold_goal_particles = 2;
  EXPECT_THAT(o.Validate(), StatusIs(absl::StatusCode::kInvalidArgument,
                                     ::testing::HasSubstr("hold_goal_particles")));
  o = FilterOptions{};
  EXPECT_TRUE(o.Validate().ok());  // reseed_below -inf: never
  o.reseed_below = -2.5;
  EXPECT_TRUE(o.Validate().ok());
  o.reseed_below = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(o.Validate(), StatusIs(absl::StatusCode::kInvalidArgument,
                                     ::testing::HasSubstr("reseed_below is nan")));
  o.reseed_below = std::numeric_limits<double>::infinity();
  EXPECT_THAT(o.Validate(), StatusIs(absl::StatusCode::kInvalidArgument,
                                     ::testing::HasSubstr("reseed_below is inf")));
}

}  // namespace
}  // namespace vts::belief
