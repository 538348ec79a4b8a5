// File: domain_conformance.h
// The contract of domain::Domain as type-parameterized tests, so that every domain is held to the
// same promises: consistent shapes, determinism under a seed, clear errors for bad observations,
// and nothing changed by a failed call. A domain gets the whole suite with one line in its test:
//   INSTANTIATE_TYPED_TEST_SUITE_P(Floor, DomainConformance,
//                                  vts::testing::DefaultConstructed<domain::FloorPositioning>);
// The type parameter is any class with `static std::unique_ptr<const domain::Domain> Make()`.
#pragma once

#include <cmath>
#include <memory>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/domain/domain.h"
#include "tests/testing/misshapen_observations.h"
#include "tests/testing/status_matchers.h"

namespace vts::testing {

template <class D>
struct DefaultConstructed {
  static std::unique_ptr<const domain::Domain> Make() { return std::make_unique<D>(); }
};

template <class Maker>
class DomainConformance : public ::testing::Test {
 protected:
  DomainConformance() : domain_(Maker::Make()), spec_(domain_->spec()) {}

  StateMatrix Starts(uint64_t seed, int n = 16) const {
    Rng rng(seed);
    StateMatrix s;
    domain_->SampleInitialStates(rng, n, s);
    return s;
  }

  std::unique_ptr<const domain::Domain> domain_;
  const domain::DomainSpec& spec_;
};

TYPED_TEST_SUITE_P(DomainConformance);

TYPED_TEST_P(DomainConformance, SpecIsConsistent) {
  const domain::DomainSpec& spec = this->spec_;
  EXPECT_FALSE(spec.name.empty());
  EXPECT_GT(spec.state_dim, 0);
  EXPECT_GE(spec.num_actions, 1);
  EXPECT_LE(spec.num_actions, 32);  // the planner's tried-action mask
  EXPECT_GT(spec.discount, 0.0);
  EXPECT_LE(spec.discount, 1.0);
  EXPECT_GT(spec.max_steps, 0);
  ASSERT_EQ(spec.state_lower.size(), spec.state_dim);
  ASSERT_EQ(spec.state_upper.size(), spec.state_dim);
  EXPECT_TRUE((spec.state_lower.array() <= spec.state_upper.array()).all());
  const bool image = spec.observation_dim == 0;
  if (image) {
    EXPECT_GT(spec.image_height * spec.image_width * spec.image_channels, 0);
  }
  for (int a = 0; a < spec.num_actions; ++a) {
    EXPECT_EQ(this->domain_->ActionVector(a).size(), spec.action_dim) << "action " << a;
  }
}

TYPED_TEST_P(DomainConformance, InitialStatesHaveTheStateShapeLieInBoundsAndRepeatUnderASeed) {
  const StateMatrix s = this->Starts(5, 64);
  ASSERT_EQ(s.rows(), 64);
  ASSERT_EQ(s.cols(), this->spec_.state_dim);
  for (int i = 0; i < s.rows(); ++i) {
    EXPECT_TRUE((s.row(i).transpose().array() >= this->spec_.state_lower.array()).all() &&
                (s.row(i).transpose().array() <= this->spec_.state_upper.array()).all())
        << "start " << i << " = " << s.row(i);
  }
  EXPECT_EQ(this->Starts(5, 64), s);
}

TYPED_TEST_P(DomainConformance, TransitionKeepsShapesIsDeterministicUnderASeedAndMayAlias) {
  const StateMatrix in = this->Starts(11);
  const int n = static_cast<int>(in.rows());
  for (int a = 0; a < this->spec_.num_actions; ++a) {
    StateMatrix out;
    domain::TransitionOutcome outcome;
    Rng rng(100 + a);
    this->domain_->Transition(in, a, rng, out, outcome);
    ASSERT_EQ(out.rows(), n);
    ASSERT_EQ(out.cols(), this->spec_.state_dim);
    ASSERT_EQ(outcome.rewards.size(), n);
    ASSERT_EQ(static_cast<int>(outcome.terminal.size()), n);
    EXPECT_TRUE(outcome.rewards.allFinite());
    for (int i = 0; i < n; ++i) {
      EXPECT_TRUE((out.row(i).transpose().array() >= this->spec_.state_lower.array()).all() &&
                  (out.row(i).transpose().array() <= this->spec_.state_upper.array()).all())
          << "action " << a << " moved " << in.row(i) << " out of bounds to " << out.row(i);
    }
    StateMatrix again;
    domain::TransitionOutcome outcome_again;
    Rng rng_again(100 + a);
    this->domain_->Transition(in, a, rng_again, again, outcome_again);
    EXPECT_EQ(again, out) << "action " << a;
    EXPECT_EQ(outcome_again.rewards, outcome.rewards);
    EXPECT_EQ(outcome_again.terminal, outcome.terminal);
    EXPECT_EQ(rng_again.state(), rng.state()) << "the same draws, the same count";
    StateMatrix aliased = in;
    domain::TransitionOutcome outcome_aliased;
    Rng rng_aliased(100 + a);
    this->domain_->Transition(aliased, a, rng_aliased, aliased, outcome_aliased);
    EXPECT_EQ(aliased, out) << "action " << a << " with out aliasing in";
  }
}

// Step and Transition draw a row's noise the same way: stepping each row alone with the generator
// that a batch transition leaves after the rows before it gives the batch's rows.
TYPED_TEST_P(DomainConformance, StepMovesLikeTransition) {
  const StateMatrix in = this->Starts(13);
  for (int a = 0; a < this->spec_.num_actions; ++a) {
    StateMatrix out;
    domain::TransitionOutcome outcome;
    Rng batch_rng(200 + a);
    this->domain_->Transition(in, a, batch_rng, out, outcome);
    Rng step_rng(200 + a);
    for (int i = 0; i < in.rows(); ++i) {
      Eigen::RowVectorXf s = in.row(i);
      const domain::EnvStep step = this->domain_->Step(s, a, step_rng);
      EXPECT_EQ(s, out.row(i)) << "action " << a << " from " << in.row(i);
      EXPECT_EQ(step.reached_goal, outcome.terminal[i] != 0) << "action " << a;
      EXPECT_TRUE(std::isfinite(step.reward));
    }
    EXPECT_EQ(step_rng.state(), batch_rng.state()) << "action " << a;
  }
}

TYPED_TEST_P(DomainConformance, SensedObservationsAreValidAndRepeatUnderASeed) {
  const StateMatrix s = this->Starts(17, 8);
  for (int i = 0; i < s.rows(); ++i) {
    Rng a(21), b(21);
    const Observation o = this->domain_->Sense(s.row(i), a);
    EXPECT_THAT(this->domain_->ValidateObservation(o), IsOk());
    if (this->spec_.observation_dim > 0) {
      EXPECT_EQ(static_cast<int>(o.values.size()), this->spec_.observation_dim);
    } else {
      EXPECT_EQ(o.height, this->spec_.image_height);
      EXPECT_EQ(o.width, this->spec_.image_width);
      EXPECT_EQ(o.channels, this->spec_.image_channels);
    }
    const Observation again = this->domain_->Sense(s.row(i), b);
    EXPECT_EQ(again.values, o.values);
    EXPECT_EQ(again.pixels, o.pixels);
  }
}

TYPED_TEST_P(DomainConformance, RejectsMisshapenObservationsAndStaysUnchanged) {
  const StateMatrix s = this->Starts(19, 4);
  Rng before_rng(23);
  const Observation before = this->domain_->Sense(s.row(0), before_rng);
  for (const Observation& bad : MisshapenObservations(this->spec_)) {
    const absl::Status status = this->domain_->ValidateObservation(bad);
    EXPECT_THAT(status, StatusIs(absl::StatusCode::kInvalidArgument))
        << bad.values.size() << " values, image " << bad.height << "x" << bad.width;
    EXPECT_FALSE(status.message().empty());
  }
  Rng after_rng(23);
  const Observation after = this->domain_->Sense(s.row(0), after_rng);
  EXPECT_EQ(after.values, before.values);
  EXPECT_EQ(after.pixels, before.pixels);
}

TYPED_TEST_P(DomainConformance, RolloutValueIsFiniteAndRepeatsUnderASeed) {
  ParticleSet belief;
  belief.states = this->Starts(29, 32);
  belief.weights.setConstant(32, 1.0f / 32);
  Rng a(31), b(31);
  const double v = this->domain_->RolloutValue(belief, a);
  EXPECT_TRUE(std::isfinite(v));
  EXPECT_EQ(this->domain_->RolloutValue(belief, b), v);
}

TYPED_TEST_P(DomainConformance, GreedyActionIsAnAction) {
  ParticleSet belief;
  belief.states = this->Starts(37, 32);
  belief.weights.setConstant(32, 1.0f / 32);
  const int a = this->domain_->GreedyAction(belief);
  EXPECT_GE(a, 0);
  EXPECT_LT(a, this->spec_.num_actions);
}

TYPED_TEST_P(DomainConformance, BeliefErrorIsZeroAtTheTruth) {
  const StateMatrix s = this->Starts(41, 2);
  EXPECT_EQ(this->domain_->BeliefError(s.row(0), s.row(0)), 0.0);
  EXPECT_GE(this->domain_->BeliefError(s.row(0), s.row(1)), 0.0);
}

// A domain with a mirror (FilterOptions::mirrored_start) maps each start to a state within the
// bounds that the sensor cannot tell from it, and mirroring twice is the identity.
TYPED_TEST_P(DomainConformance, MirrorKeepsStartsAndWhatTheSensorReads) {
  const StateMatrix starts = this->Starts(43);
  StateMatrix mirrored = starts;
  if (!this->domain_->Mirror(mirrored)) {
    EXPECT_EQ(mirrored, starts) << "a domain without a mirror changes nothing";
    return;
  }
  StateMatrix back = mirrored;
  ASSERT_TRUE(this->domain_->Mirror(back));
  for (int i = 0; i < starts.rows(); ++i) {
    EXPECT_TRUE(back.row(i).isApprox(starts.row(i), 1e-6f)) << "start " << i;
    EXPECT_TRUE((mirrored.row(i).transpose().array() >= this->spec_.state_lower.array()).all() &&
                (mirrored.row(i).transpose().array() <= this->spec_.state_upper.array()).all())
        << "mirror of start " << i << " = " << mirrored.row(i);
    Rng a(i), b(i);
    const Observation seen = this->domain_->Sense(starts.row(i), a);
    const Observation image = this->domain_->Sense(mirrored.row(i), b);
    ASSERT_EQ(seen.values.size(), image.values.size());
    for (size_t k = 0; k < seen.values.size(); ++k) {
      EXPECT_NEAR(seen.values[k], image.values[k], 1e-5) << "start " << i << ", value " << k;
    }
    EXPECT_EQ(seen.pixels, image.pixels) << "start " << i;
  }
}

REGISTER_TYPED_TEST_SUITE_P(DomainConformance, SpecIsConsistent,
                            InitialStatesHaveTheStateShapeLieInBoundsAndRepeatUnderASeed,
                            TransitionKeepsShapesIsDeterministicUnderASeedAndMayAlias,
                            StepMovesLikeTransition, SensedObservationsAreValidAndRepeatUnderASeed,
                            RejectsMisshapenObservationsAndStaysUnchanged,
                            RolloutValueIsFiniteAndRepeatsUnderASeed, GreedyActionIsAnAction,
                            BeliefErrorIsZeroAtTheTruth, MirrorKeepsStartsAndWhatTheSensorReads);

}  // namespace vts::testing
