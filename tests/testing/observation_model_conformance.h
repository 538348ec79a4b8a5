// File: observation_model_conformance.h
// The contract of models::ObservationModel as type-parameterized tests: specs that match the
// domain, features of the promised size, determinism under a seed, INVALID_ARGUMENT for
// observations of the wrong shape, and nothing changed by a failed call. A model gets the suite
// with one line in its test file:
//   INSTANTIATE_TYPED_TEST_SUITE_P(FloorOracle, ObservationModelConformance, FloorOracleCase);
// The type parameter is any class with
//   static std::shared_ptr<const models::ObservationModel> MakeModel();
//   static std::unique_ptr<const domain::Domain> MakeDomain();   // the domain it observes
#pragma once

#include <memory>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/domain/domain.h"
#include "core/models/observation_model.h"
#include "tests/testing/misshapen_observations.h"
#include "tests/testing/status_matchers.h"

namespace vts::testing {

// The case of a default-constructible model of a default-constructible domain.
template <class Model, class Domain>
struct DefaultModelCase {
  static std::shared_ptr<const models::ObservationModel> MakeModel() {
    return std::make_shared<Model>();
  }
  static std::unique_ptr<const domain::Domain> MakeDomain() { return std::make_unique<Domain>(); }
};

template <class Case>
class ObservationModelConformance : public ::testing::Test {
 protected:
  ObservationModelConformance() : model_(Case::MakeModel()), domain_(Case::MakeDomain()) {
    Rng rng(3);
    domain_->SampleInitialStates(rng, 24, states_);
    observation_ = domain_->Sense(states_.row(0), rng);
  }

  Features Encoded() const {
    auto f = model_->Encode(observation_);
    EXPECT_THAT(f, IsOk());
    return f.ok() ? *f : Features();
  }

  std::shared_ptr<const models::ObservationModel> model_;
  std::unique_ptr<const domain::Domain> domain_;
  StateMatrix states_;
  Observation observation_;
};

TYPED_TEST_SUITE_P(ObservationModelConformance);

TYPED_TEST_P(ObservationModelConformance, SpecsMatchTheDomain) {
  const models::ObservationModelSpecs& specs = this->model_->specs();
  EXPECT_FALSE(specs.name.empty());
  EXPECT_EQ(specs.domain, this->domain_->spec().name);
  EXPECT_EQ(specs.state_dim, this->domain_->spec().state_dim);
  EXPECT_GT(specs.feature_dim, 0);
}

TYPED_TEST_P(ObservationModelConformance, EncodeGivesFeatureDimFiniteValuesAndRepeats) {
  const Features f = this->Encoded();
  ASSERT_EQ(f.size(), this->model_->specs().feature_dim);
  EXPECT_TRUE(f.allFinite());
  EXPECT_EQ(this->Encoded(), f);
}

TYPED_TEST_P(ObservationModelConformance, EncodeRejectsMisshapenObservationsAndChangesNothing) {
  const Features before = this->Encoded();
  Eigen::VectorXf density_before;
  this->model_->Density(before, this->states_, density_before);
  for (const Observation& bad : MisshapenObservations(this->domain_->spec())) {
    const auto f = this->model_->Encode(bad);
    EXPECT_THAT(f.status(), StatusIs(absl::StatusCode::kInvalidArgument))
        << bad.values.size() << " values, image " << bad.height << "x" << bad.width;
    EXPECT_FALSE(f.status().message().empty());
  }
  EXPECT_EQ(this->Encoded(), before);
  Eigen::VectorXf density_after;
  this->model_->Density(before, this->states_, density_after);
  EXPECT_EQ(density_after, density_before);
}

TYPED_TEST_P(ObservationModelConformance, DensityScoresEveryParticleWhateverTheOutputHeld) {
  const Features f = this->Encoded();
  Eigen::VectorXf out = Eigen::VectorXf::Constant(3, 1e9f);  // wrong size, stale values
  this->model_->Density(f, this->states_, out);
  ASSERT_EQ(out.size(), this->states_.rows());
  EXPECT_TRUE(out.allFinite());
  Eigen::VectorXf again;
  this->model_->Density(f, this->states_, again);
  EXPECT_EQ(again, out);
  // Row i's score does not depend on the other particles in the batch.
  Eigen::VectorXf one;
  for (int i = 0; i < this->states_.rows(); ++i) {
    this->model_->Density(f, this->states_.row(i), one);
    ASSERT_EQ(one.size(), 1);
    EXPECT_NEAR(one[0], out[i], 1e-4f * (1.0f + std::abs(out[i]))) << "particle " << i;
  }
}

TYPED_TEST_P(ObservationModelConformance, ProposeDrawsStatesInBoundsAndRepeatsUnderASeed) {
  const Features f = this->Encoded();
  const domain::DomainSpec& spec = this->domain_->spec();
  Rng a(7), b(7);
  StateMatrix p, q;
  this->model_->Propose(f, 40, a, p);
  ASSERT_EQ(p.rows(), 40);
  ASSERT_EQ(p.cols(), spec.state_dim);
  for (int i = 0; i < p.rows(); ++i) {
    EXPECT_TRUE((p.row(i).transpose().array() >= spec.state_lower.array()).all() &&
                (p.row(i).transpose().array() <= spec.state_upper.array()).all())
        << "proposal " << i << " = " << p.row(i);
  }
  this->model_->Propose(f, 40, b, q);
  EXPECT_EQ(q, p);
}

TYPED_TEST_P(ObservationModelConformance, GenerateGivesFeatureDimAndRepeatsUnderASeed) {
  for (int i = 0; i < 4; ++i) {
    Rng a(11), b(11);
    Features g, h;
    this->model_->Generate(this->states_.row(i), a, g);
    ASSERT_EQ(g.size(), this->model_->specs().feature_dim);
    EXPECT_TRUE(g.allFinite());
    this->model_->Generate(this->states_.row(i), b, h);
    EXPECT_EQ(h, g);
    // Imagined features are scored like encoded ones.
    Eigen::VectorXf scores;
    this->model_->Density(g, this->states_, scores);
    EXPECT_TRUE(scores.allFinite());
  }
}

REGISTER_TYPED_TEST_SUITE_P(ObservationModelConformance, SpecsMatchTheDomain,
                            EncodeGivesFeatureDimFiniteValuesAndRepeats,
                            EncodeRejectsMisshapenObservationsAndChangesNothing,
                            DensityScoresEveryParticleWhateverTheOutputHeld,
                            ProposeDrawsStatesInBoundsAndRepeatsUnderASeed,
                            GenerateGivesFeatureDimAndRepeatsUnderASeed);

}  // namespace vts::testing
