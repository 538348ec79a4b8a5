#include "core/models/floor_oracle_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/models/oracle_factory.h"
#include "tests/testing/observation_model_conformance.h"
#include "tests/testing/status_matchers.h"

namespace vts::models {
namespace {

using ::testing::HasSubstr;
using vts::testing::IsOk;
using vts::testing::StatusIs;

TEST(FloorOracleModelTest, DensityIsTheGaussianLogLikelihood) {
  FloorOracleModel oracle;
  StateMatrix s(2, 2);
  s << 1.0f, 0.25f, 1.02f, 0.25f;
  Features o(4);
  o << 1.0f, 0.25f, 1.0f, 0.25f;
  Eigen::VectorXf out;
  oracle.Density(o, s, out);
  EXPECT_FLOAT_EQ(out[0], 0.0f);
  // Off by 0.02 in left and right: -(2 · 0.02²) / (2 · 0.01²) = -4.
  EXPECT_NEAR(out[1], -4.0f, 1e-3);
}

TEST(FloorOracleModelTest, ProposalsAreConsistentWithTheObservation) {
  FloorOracleModel oracle;
  // A wall-band observation at (0.7, 0.05): left 0.3 (short wall at 0.4), down 0.05. Only the
  // lower floor has a short wall at x = 0.4 with that band, so proposals are unambiguous.
  const auto d = domain::FloorPositioning::WallDistances(0.7f, 0.05f);
  Features o(4);
  o << d[0], d[1], d[2], d[3];
  Rng rng(2);
  StateMatrix proposed;
  oracle.Propose(o, 200, rng, proposed);
  ASSERT_EQ(proposed.rows(), 200);
  for (int i = 0; i < proposed.rows(); ++i) {
    EXPECT_NEAR(proposed(i, 0), 0.7f, 0.03f);
    EXPECT_NEAR(proposed(i, 1), 0.05f, 0.03f);
  }
  // Away from the bands the floors look alike: both must be proposed.
  const auto mid = domain::FloorPositioning::WallDistances(1.0f, 0.25f);
  o << mid[0], mid[1], mid[2], mid[3];
  oracle.Propose(o, 400, rng, proposed);
  int upper = 0;
  for (int i = 0; i < proposed.rows(); ++i) upper += proposed(i, 1) >= 0.5f;
  EXPECT_GT(upper, 100);
  EXPECT_LT(upper, 300);
}

TEST(FloorOracleModelTest, GenerateIsTheNoisySensorInFeatureSpace) {
  FloorOracleModel oracle;
  Rng rng(4);
  Features f;
  const Eigen::RowVector2f s(1.0f, 0.25f);
  double sq = 0.0;
  for (int i = 0; i < 5000; ++i) {
    oracle.Generate(s, rng, f);
    ASSERT_EQ(f.size(), 4);
    sq += (f[1] - 0.25) * (f[1] - 0.25);
  }
  EXPECT_NEAR(std::sqrt(sq / 5000), 0.01, 0.0007);
}

TEST(FloorOracleModelTest, EncodeRejectsMalformedObservations) {
  FloorOracleModel oracle;
  Observation o;
  o.values = {1, 2};
  EXPECT_THAT(oracle.Encode(o), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("2 values")));
  o.values = {0.5f, 0.25f, 1.5f, 0.25f};
  EXPECT_THAT(oracle.Encode(o), IsOk());
}

TEST(OracleFactoryTest, KnowsFloorOnly) {
  EXPECT_THAT(MakeOracleModel("floor"), IsOk());
  EXPECT_THAT(MakeOracleModel("nowhere"), StatusIs(absl::StatusCode::kInvalidArgument));
}

}  // namespace
}  // namespace vts::models

namespace vts::testing {
using FloorOracleCase = DefaultModelCase<models::FloorOracleModel, domain::FloorPositioning>;
INSTANTIATE_TYPED_TEST_SUITE_P(FloorOracle, ObservationModelConformance, FloorOracleCase);
}  // namespace vts::testing
