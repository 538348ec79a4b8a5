// Tests for MlpFloorModel: output shapes and ranges on a small synthetic bundle, thread safety of
// concurrent const calls, folding the floors, the shipped bundle models/floor/v1 loading and
// reaching a solid success rate on a small seeded evaluation, and floor/v2 folding v1's weights.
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

// `state_mean_y`: where P's proposals centre (the default 0.5 puts them in the wall bands).
std::unique_ptr<MlpFloorModel> TestModel(bool fold_floors = false, float state_mean_y = 0.5f) {
  FloorArchitecture arch = testing::TestArchitecture();
  arch.fold_floors = fold_floors;
  nlohmann::json manifest = testing::TestManifest(arch);
  manifest["normalization"]["state_mean"][1] = state_mean_y;
  auto model = MlpFloorModel::FromBundle(
      Bundle{"mem", manifest, testing::TestTensors(arch)});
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

// Look-alike states (off the wall bands, between the side walls) and their mirror on the other
// floor: (x, y − 0.5) and (x, y).
StateMatrix LookAlikePairs() {
  StateMatrix states(8, 2);
  for (int i = 0; i < 4; ++i) {
    states.row(2 * i + 1) << 0.3f + 0.4f * i, 0.65f + 0.07f * i;
    states.row(2 * i) << states(2 * i + 1, 0), states(2 * i + 1, 1) - 0.5f;
  }
  return states;
}

TEST(MlpFloorModelTest, FoldedFloorsScoreLookAlikeStatesAlike) {
  Observation o;
  o.values = {0.7f, 0.2f, 1.3f, 0.3f};
  const StateMatrix pairs = LookAlikePairs();
  Eigen::VectorXf folded, plain;
  auto model = TestModel(/*fold_floors=*/true);
  model->Density(*model->Encode(o), pairs, folded);
  auto unfolded = TestModel();
  unfolded->Density(*unfolded->Encode(o), pairs, plain);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(folded[2 * i], folded[2 * i + 1]) << i;
    EXPECT_NE(plain[2 * i], plain[2 * i + 1]) << i;  // the weights alone do not make them equal
    EXPECT_EQ(folded[2 * i], plain[2 * i]) << i;     // the lower floor is scored as before
  }
  // In the wall bands, and on the side walls, the floors look different: no folding there.
  StateMatrix apart(4, 2);
  apart << 0.7f, 0.05f, 0.7f, 0.55f, 0.0f, 0.2f, 0.0f, 0.7f;
  model->Density(*model->Encode(o), apart, folded);
  unfolded->Density(*unfolded->Encode(o), apart, plain);
  EXPECT_EQ(folded, plain);
}

TEST(MlpFloorModelTest, FoldedFloorsImagineLookAlikeStatesAlike) {
  auto model = TestModel(/*fold_floors=*/true);
  const StateMatrix pairs = LookAlikePairs();
  for (int i = 0; i < 4; ++i) {
    Rng a(5), b(5);
    Features lower, upper;
    model->Generate(pairs.row(2 * i), a, lower);
    model->Generate(pairs.row(2 * i + 1), b, upper);
    EXPECT_EQ(lower, upper) << i;
  }
}

TEST(MlpFloorModelTest, FoldedFloorsProposeOnBothFloors) {
  Observation o;
  o.values = {0.7f, 0.2f, 1.3f, 0.3f};
  auto model = TestModel(/*fold_floors=*/true, /*state_mean_y=*/0.25f);
  auto unfolded = TestModel(/*fold_floors=*/false, /*state_mean_y=*/0.25f);
  Rng a(3), b(3);
  StateMatrix folded, plain;
  model->Propose(*model->Encode(o), 200, a, folded);
  unfolded->Propose(*unfolded->Encode(o), 200, b, plain);
  int look_alike = 0;
  for (int i = 0; i < 200; ++i) {
    const float x = plain(i, 0), y = plain(i, 1);
    EXPECT_EQ(folded(i, 0), x);
    if (x > 0.0f && x < 2.0f && !domain::FloorPositioning::InWallBand(y)) {
      ++look_alike;
      // Same place within the floor; the floor alternates with the proposal's index.
      EXPECT_FLOAT_EQ(folded(i, 1), (y >= 0.5f ? y - 0.5f : y) + (i % 2 == 1 ? 0.5f : 0.0f)) << i;
    } else {
      EXPECT_EQ(folded(i, 1), y) << i;
    }
  }
  EXPECT_GT(look_alike, 0);
}

TEST(MlpFloorModelTest, FoldFloorsIsReadFromTheManifest) {
  FloorArchitecture arch = testing::TestArchitecture();
  nlohmann::json j = arch.ToJson();
  EXPECT_FALSE(FloorArchitecture::FromJson(j)->fold_floors);
  j.erase("fold_floors");  // manifests written before the key existed (floor/v1)
  EXPECT_FALSE(FloorArchitecture::FromJson(j)->fold_floors);
  arch.fold_floors = true;
  EXPECT_TRUE(FloorArchitecture::FromJson(arch.ToJson())->fold_floors);
  j["fold_floors"] = 1;
  EXPECT_THAT(FloorArchitecture::FromJson(j),
              StatusIs(absl::StatusCode::kInvalidArgument, ::testing::HasSubstr("fold_floors")));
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

// floor/v2 is floor/v1's weights with the floors folded; v1 still loads without folding.
TEST(ShippedBundleTest, FloorV2FoldsTheFloorsOfV1sWeights) {
  auto v1 = LoadModel(std::string(VTS_SOURCE_DIR) + "/models/floor/v1", "floor");
  auto v2 = LoadModel(std::string(VTS_SOURCE_DIR) + "/models/floor/v2", "floor");
  ASSERT_THAT(v1, IsOk());
  ASSERT_THAT(v2, IsOk());
  EXPECT_EQ(v2->model->specs().name, "floor/v2");
  EXPECT_FALSE(dynamic_cast<const MlpFloorModel&>(*v1->model).architecture().fold_floors);
  EXPECT_TRUE(dynamic_cast<const MlpFloorModel&>(*v2->model).architecture().fold_floors);
  Observation o;
  o.values = {0.7f, 0.2f, 1.3f, 0.3f};
  const StateMatrix pairs = LookAlikePairs();
  Eigen::VectorXf s1, s2;
  v1->model->Density(*v1->model->Encode(o), pairs, s1);
  v2->model->Density(*v2->model->Encode(o), pairs, s2);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(s2[2 * i], s1[2 * i]) << i;       // the lower floor as v1 scores it
    EXPECT_EQ(s2[2 * i + 1], s1[2 * i]) << i;   // the upper floor likewise
    EXPECT_NE(s1[2 * i + 1], s1[2 * i]) << i;   // where v1 prefers one floor
  }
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

struct FloorV2Case : FloorV1Case {
  static std::shared_ptr<const models::ObservationModel> MakeModel() {
    auto model = models::LoadObservationModel(std::string(VTS_SOURCE_DIR) + "/models/floor/v2",
                                              "floor");
    EXPECT_TRUE(model.ok()) << model.status();
    return model.ok() ? *model : nullptr;
  }
};
INSTANTIATE_TYPED_TEST_SUITE_P(FloorV2, ObservationModelConformance, FloorV2Case);
}  // namespace vts::testing
