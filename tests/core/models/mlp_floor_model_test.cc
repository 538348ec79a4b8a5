// Tests for MlpFloorModel: output shapes and ranges on a small synthetic bundle, thread safety of
// concurrent const calls, and the shipped default bundle (models/floor/v1) loading and reaching a
// solid success rate on a small seeded evaluation.
#include "core/models/mlp_floor_model.h"

#include <thread>

#include <gtest/gtest.h>

#include "core/domain/floor_positioning.h"
#include "core/models/model_loader.h"
#include "core/training/quick_eval.h"
#include "tests/core/models/test_bundle.h"
#include "tests/testing/observation_model_conformance.h"
#include "tests/testing/status_matchers.h"

namespace vts::models {
namespace {

using ::vts::testing::IsOk;
using ::vts::testing::StatusIs;

std::unique_ptr<MlpFloorModel> TestModel() {
  const FloorArchitecture arch = testing::TestArchitecture();
  auto model = MlpFloorModel::FromBundle(
      Bundle{"mem", testing::TestManifest(arch), testing::TestTensors(arch)});
  EXPECT_THAT(model, IsOk());
  return std::move(*model);
}

TEST(MlpFloorModelTest, ShapesAndRanges) {
  auto model = TestModel();
  EXPECT_EQ(model->specs().domain, "floor");
  EXPECT_EQ(model->specs().state_dim, 2);
  Observation o;
  o.values = {1.0f, 0.2f, 1.0f, 0.3f};
  auto f = model->Encode(o);
  ASSERT_THAT(f, IsOk());
  EXPECT_EQ(f->size(), model->specs().feature_dim);
  StateMatrix states = StateMatrix::Constant(100, 2, 0.5f);
  Eigen::VectorXf out;
  model->Density(*f, states, out);
  EXPECT_EQ(out.size(), 100);
  EXPECT_TRUE(out.allFinite());
  Rng rng(1);
  StateMatrix proposals;
  model->Propose(*f, 30, rng, proposals);
  ASSERT_EQ(proposals.rows(), 30);
  EXPECT_TRUE((proposals.col(0).array() >= 0).all() && (proposals.col(0).array() <= 2).all());
  EXPECT_TRUE((proposals.col(1).array() >= 0).all() && (proposals.col(1).array() <= 1).all());
  Features g;
  model->Generate(states.row(0), rng, g);
  EXPECT_EQ(g.size(), model->specs().feature_dim);
}

TEST(MlpFloorModelTest, EncodeRejectsBadObservations) {
  auto model = TestModel();
  Observation o;
  o.values = {1.0f, 2.0f, 3.0f};
  EXPECT_THAT(model->Encode(o), StatusIs(absl::StatusCode::kInvalidArgument));
  o.values = {1.0f, 2.0f, 3.0f, std::nanf("")};
  EXPECT_THAT(model->Encode(o), StatusIs(absl::StatusCode::kInvalidArgument));
}

TEST(MlpFloorModelTest, DuplicateStatesScoreLikeSingleOnes) {
  // Density evaluates each distinct state once; results must equal one-row calls bit for bit.
  auto model = TestModel();
  Observation o;
  o.values = {0.5f, 0.05f, 1.5f, 0.45f};
  const Features f = *model->Encode(o);
  StateMatrix states(40, 2);
  for (int i = 0; i < 40; ++i) states.row(i) << 0.1f * (i % 7), 0.05f * (i % 5);
  states(39, 0) = -0.0f;  // distinct bits from +0.0 must still be handled
  Eigen::VectorXf batch, single;
  model->Density(f, states, batch);
  for (int i = 0; i < 40; ++i) {
    StateMatrix one = states.row(i);
    model->Density(f, one, single);
    EXPECT_EQ(batch[i], single[0]) << i;
  }
}

TEST(MlpFloorModelTest, ConcurrentCallsAgree) {
  auto model = TestModel();
  Observation o;
  o.values = {0.5f, 0.05f, 1.5f, 0.45f};
  const Features f = *model->Encode(o);
  StateMatrix states(64, 2);
  for (int i = 0; i < 64; ++i) states.row(i) << 0.03f * i, 0.015f * i;
  Eigen::VectorXf expected;
  model->Density(f, states, expected);
  std::vector<std::thread> threads;
  std::vector<int> mismatches(4, 0);
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      Eigen::VectorXf out;
      for (int r = 0; r < 200; ++r) {
        model->Density(f, states, out);
        if (out != expected) ++mismatches[t];
      }
    });
  }
  for (auto& th : threads) th.join();
  for (int m : mismatches) EXPECT_EQ(m, 0);
}

// The shipped bundle must load and solve most episodes. Measured 99.5 % over 200 episodes (see
// docs/learned-models.md); the threshold sits well below that so the test is not flaky.
TEST(ShippedBundleTest, SolvesMostEpisodes) {
  auto model = LoadObservationModel(std::string(VTS_SOURCE_DIR) + "/models/floor/v1", "floor");
  ASSERT_THAT(model, IsOk());
  training::QuickEvalOptions options;
  options.episodes = 20;
  options.seed = 7;
  options.threads = 2;
  auto result = training::RunQuickEval(*model, options);
  ASSERT_THAT(result, IsOk());
  EXPECT_GE(result->success_rate, 0.75) << result->successes << "/" << result->episodes;
}

}  // namespace
}  // namespace vts::models

namespace vts::testing {
// The shipped learned Floor bundle, held to the same contract as the oracle.
struct FloorV1Case {
  static std::shared_ptr<const models::ObservationModel> MakeModel() {
    auto model = models::LoadObservationModel(std::string(VTS_SOURCE_DIR) + "/models/floor/v1",
                                              "floor");
    EXPECT_TRUE(model.ok()) << model.status();
    return model.ok() ? *model : nullptr;
  }
  static std::unique_ptr<const domain::Domain> MakeDomain() {
    return std::make_unique<domain::FloorPositioning>();
  }
};
INSTANTIATE_TYPED_TEST_SUITE_P(FloorV1, ObservationModelConformance, FloorV1Case);
}  // namespace vts::testing
