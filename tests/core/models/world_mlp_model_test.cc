// Tests for WorldMlpModel: a world_mlp_v1 bundle (pseudo-random weights, written without torch
// with its world file) passes the observation model conformance kit on a range and an image
// world; its sizes follow the sizing rule; proposals stay in free space however wrong the
// network; and LoadModel refuses bundles whose tensors, architecture, normalization or world
// files do not fit, saying what is wrong.
#include "core/models/world_mlp_model.h"

#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/domain/world_geometry.h"
#include "core/models/model_loader.h"
#include "tests/core/models/test_world_bundle.h"
#include "tests/testing/observation_model_conformance.h"
#include "tests/testing/status_matchers.h"
#include "tests/testing/test_worlds.h"

namespace vts::models {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::vts::testing::ImageWorldJson;
using ::vts::testing::IsOk;
using ::vts::testing::ParseOrDie;
using ::vts::testing::StatusIs;
using ::vts::testing::TwoRoomsJson;

// A fresh bundle folder of `json`'s world under the test's temporary directory.
std::string FreshBundle(const std::string& name, const std::string& json, int width = 8) {
  const std::string dir = (fs::path(::testing::TempDir()) / "world_mlp_model_test" / name).string();
  fs::remove_all(dir);
  EXPECT_THAT(testing::WriteTestWorldBundle(dir, *ParseOrDie(json), width), IsOk());
  return dir;
}

template <const char* kName, std::string (*kJson)()>
struct WorldBundleCase {
  static std::shared_ptr<const ObservationModel> MakeModel() {
    static const std::string dir = FreshBundle(kName, kJson());
    auto model = LoadObservationModel(dir, ParseOrDie(kJson())->name);
    EXPECT_THAT(model, IsOk());
    return model.ok() ? *model : nullptr;
  }
  static std::unique_ptr<const domain::Domain> MakeDomain() { return vts::testing::MakeWorld(kJson()); }
};
constexpr char kRange[] = "conformance_range";
constexpr char kImage[] = "conformance_image";
using RangeCase = WorldBundleCase<kRange, TwoRoomsJson>;
using ImageCase = WorldBundleCase<kImage, ImageWorldJson>;

TEST(WorldArchitectureTest, SizesFollowTheRule) {
  const WorldArchitecture range = WorldArchitecture::ForWorld(*ParseOrDie(TwoRoomsJson()));
  EXPECT_EQ(range.obs_dim, 8);
  EXPECT_EQ(range.z_obs, (std::vector<int>{8, 256, 256, 256, 128, 16}));
  EXPECT_EQ(range.z_joint, (std::vector<int>{18, 256, 256, 1}));
  EXPECT_EQ(range.p_joint, (std::vector<int>{128, 256, 256, 256, 2}));
  EXPECT_EQ(range.g_dec.back(), 8);
  // The image world's 8×8 RGB crop: 192 values, m = 64.
  const WorldArchitecture image = WorldArchitecture::ForWorld(*ParseOrDie(ImageWorldJson()));
  EXPECT_EQ(image.obs_dim, 192);
  EXPECT_EQ(image.m_dim(), 64);
  EXPECT_EQ(image.z_joint.front(), 66);
  EXPECT_EQ(image.g_enc.front(), 194);
  EXPECT_THAT(range.Validate(), IsOk());
  EXPECT_THAT(image.Validate(), IsOk());
  // Floor's networks are the rule at D = 4.
  const WorldArchitecture floor = WorldArchitecture::ForObservationDim(4);
  EXPECT_EQ(floor.z_obs, (std::vector<int>{4, 256, 256, 256, 128, 16}));
  EXPECT_EQ(floor.g_enc, (std::vector<int>{6, 256, 256, 256, 256, 64}));
  auto round_trip = WorldArchitecture::FromJson(image.ToJson());
  ASSERT_THAT(round_trip, IsOk());
  EXPECT_EQ(round_trip->ToJson(), image.ToJson());
}

TEST(WorldMlpModelTest, SpecsNameTheWorld) {
  auto model = LoadObservationModel(FreshBundle("specs", TwoRoomsJson()), "two_rooms");
  ASSERT_THAT(model, IsOk());
  EXPECT_EQ((*model)->specs().domain, "two_rooms");
  EXPECT_EQ((*model)->specs().name, "two_rooms/test");
  EXPECT_TRUE((*model)->specs().learned);
  EXPECT_EQ((*model)->specs().feature_dim, 16 + 64);
}

// Proposals of an untrained network land anywhere; every one must still be a free point.
TEST(WorldMlpModelTest, ProposalsAreFreePoints) {
  for (const std::string& json : {TwoRoomsJson(), ImageWorldJson()}) {
    const auto world = ParseOrDie(json);
    auto model = LoadObservationModel(FreshBundle("free_" + world->name, json, 16), world->name);
    ASSERT_THAT(model, IsOk());
    const auto domain = vts::testing::MakeWorld(json);
    Rng rng(5);
    StateMatrix states;
    domain->SampleInitialStates(rng, 20, states);
    for (int i = 0; i < states.rows(); ++i) {
      auto f = (*model)->Encode(domain->Sense(states.row(i), rng));
      ASSERT_THAT(f, IsOk());
      StateMatrix p;
      (*model)->Propose(*f, 50, rng, p);
      for (int k = 0; k < p.rows(); ++k) {
        EXPECT_TRUE(domain::IsFreePoint(*world, p(k, 0), p(k, 1)))
            << world->name << ": proposal " << p.row(k);
      }
    }
  }
}

// A proposal in a wall is moved out of it: with P's output pinned to the centre of a wall (the
// last layer's weights zero, its bias the wall's centre), every proposal ends on that wall's
// nearest free face.
TEST(WorldMlpModelTest, ProposalInsideAWallMovesToItsNearestFace) {
  const auto world = ParseOrDie(vts::testing::ImageWorldJson());  // wall [0.9, 0.3, 1.1, 0.7]
  const std::string dir = FreshBundle("pinned", vts::testing::ImageWorldJson());
  auto bundle = ReadBundle(dir);
  ASSERT_THAT(bundle, IsOk());
  const WorldArchitecture arch = WorldArchitecture::ForWorld(*world, 8);
  const std::string last = "p_joint." + std::to_string(arch.p_joint.size() - 2);
  for (float& v : bundle->tensors[last + ".weight"].data) v = 0.0f;
  // Normalized (0.02, 0) is x = 1.02, y = 0.5: nearest face x = 1.1.
  bundle->tensors[last + ".bias"].data = {0.02f, 0.0f};
  auto model = WorldMlpModel::FromBundle(*bundle, world);
  ASSERT_THAT(model, IsOk());
  Features f = Features::Zero((*model)->specs().feature_dim);
  Rng rng(1);
  StateMatrix p;
  (*model)->Propose(f, 10, rng, p);
  for (int k = 0; k < p.rows(); ++k) {
    EXPECT_NEAR(p(k, 0), 1.1f, 1e-6f);
    EXPECT_NEAR(p(k, 1), 0.5f, 1e-6f);
    EXPECT_TRUE(domain::IsFreePoint(*world, p(k, 0), p(k, 1)));
  }
}

// G's imagined images are encoded like real ones: its normalized channels are clipped to what
// 0..255 normalizes to, so a huge output scale cannot leave the range a camera can produce.
TEST(WorldMlpModelTest, ImaginedImagesStayInTheRealRange) {
  const auto world = ParseOrDie(ImageWorldJson());
  const std::string dir = FreshBundle("wide_sigma", ImageWorldJson());
  auto bundle = ReadBundle(dir);
  ASSERT_THAT(bundle, IsOk());
  for (float& v : bundle->tensors["g_log_sigma"].data) v = 5.0f;  // σ ≈ 150 normalized
  auto model = WorldMlpModel::FromBundle(*bundle, world);
  ASSERT_THAT(model, IsOk());
  const WorldNormalization& n = (*model)->normalization();  // 128 ± 80 per channel
  Rng rng(2);
  const StateMatrix s = StateMatrix::Constant(1, 2, 0.5f);
  std::vector<float> o;
  (*model)->Imagine(s.row(0), rng, o);
  ASSERT_EQ(o.size(), 192u);
  int low = 0, high = 0;
  for (size_t k = 0; k < o.size(); ++k) {
    const float lo = -n.obs_mean[k % 3] / n.obs_scale[k % 3];
    const float hi = (255.0f - n.obs_mean[k % 3]) / n.obs_scale[k % 3];
    EXPECT_GE(o[k], lo);
    EXPECT_LE(o[k], hi);
    low += o[k] == lo;
    high += o[k] == hi;
  }
  EXPECT_GT(low, 50);  // σ this wide clips nearly every channel, both ways
  EXPECT_GT(high, 50);
  Features g;
  (*model)->Generate(s.row(0), rng, g);
  EXPECT_TRUE(g.allFinite());
}

class WorldBundleRefusalTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = FreshBundle("refusal", TwoRoomsJson()); }
  nlohmann::json Manifest() const {
    std::ifstream in(fs::path(dir_) / kManifestFile);
    return nlohmann::json::parse(in);
  }
  void WriteManifest(const nlohmann::json& m) const {
    std::ofstream(fs::path(dir_) / kManifestFile) << m.dump(2);
  }
  absl::Status Load() const { return LoadModel(dir_, "two_rooms").status(); }
  std::string dir_;
};

TEST_F(WorldBundleRefusalTest, TheFreshBundleLoads) { EXPECT_THAT(Load(), IsOk()); }

TEST_F(WorldBundleRefusalTest, WrongTensorShape) {
  // Consistent between the manifest and weights.bin, so ReadBundle passes; the architecture's
  // shapes are what it breaks.
  auto bundle = ReadBundle(dir_);
  ASSERT_THAT(bundle, IsOk());
  bundle->tensors["z_joint.0.weight"] = Tensor{{8, 17}, std::vector<float>(8 * 17, 0.1f)};
  nlohmann::json m = bundle->manifest;
  m.erase("weights");
  ASSERT_THAT(WriteBundle(dir_, m, bundle->tensors), IsOk());
  EXPECT_THAT(Load(), StatusIs(absl::StatusCode::kInvalidArgument,
                               HasSubstr("z_joint.0.weight of shape 8x18")));
  bundle->tensors.erase("g_log_sigma");
  ASSERT_THAT(WriteBundle(dir_, m, bundle->tensors), IsOk());
  EXPECT_THAT(Load(), StatusIs(absl::StatusCode::kInvalidArgument));
}

TEST_F(WorldBundleRefusalTest, ArchitectureForAnotherSensor) {
  // A bundle sized for 16 beams on the 8-beam world.
  auto bundle = ReadBundle(dir_);
  ASSERT_THAT(bundle, IsOk());
  const WorldArchitecture other = WorldArchitecture::ForObservationDim(16, 8);
  nlohmann::json m = bundle->manifest;
  m.erase("weights");
  m["architecture"] = other.ToJson();
  ASSERT_THAT(WriteBundle(dir_, m, testing::TestWorldTensors(other)), IsOk());
  EXPECT_THAT(Load(), StatusIs(absl::StatusCode::kInvalidArgument,
                               HasSubstr("obs_dim is 16 but world 'two_rooms' observes 8")));
}

TEST_F(WorldBundleRefusalTest, NormalizationOfAnotherSize) {
  nlohmann::json m = Manifest();
  m["normalization"]["obs_mean"] = {0.5, 0.5, 0.5};
  WriteManifest(m);
  EXPECT_THAT(Load(), StatusIs(absl::StatusCode::kInvalidArgument,
                               HasSubstr("normalization.obs_mean is an array of 3; must be an array of 8")));
}

TEST_F(WorldBundleRefusalTest, MissingWorldFile) {
  fs::remove(fs::path(dir_) / kWorldFile);
  EXPECT_THAT(Load(), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("world.json")));
}

TEST_F(WorldBundleRefusalTest, NoWorldKey) {
  nlohmann::json m = Manifest();
  m.erase(kWorldKey);
  WriteManifest(m);
  EXPECT_THAT(Load(), StatusIs(absl::StatusCode::kInvalidArgument,
                               HasSubstr("carries no world file")));
}

TEST_F(WorldBundleRefusalTest, WrongDigest) {
  nlohmann::json m = Manifest();
  m[kWorldDigestKey] = "0123456789abcdef";
  WriteManifest(m);
  EXPECT_THAT(Load(), StatusIs(absl::StatusCode::kInvalidArgument,
                               HasSubstr("not the one the bundle was trained on")));
}

TEST_F(WorldBundleRefusalTest, EditedWorldFile) {
  // A wall moved after training: same name, other world, caught by the digest.
  std::ifstream in(fs::path(dir_) / kWorldFile);
  std::string text((std::istreambuf_iterator<char>(in)), {});
  text.replace(text.find("0.95, 0.0"), 9, "0.90, 0.0");
  std::ofstream(fs::path(dir_) / kWorldFile) << text;
  EXPECT_THAT(Load(), StatusIs(absl::StatusCode::kInvalidArgument,
                               HasSubstr("not the one the bundle was trained on")));
}

}  // namespace
}  // namespace vts::models

namespace vts::testing {
INSTANTIATE_TYPED_TEST_SUITE_P(WorldMlpRange, ObservationModelConformance, models::RangeCase);
INSTANTIATE_TYPED_TEST_SUITE_P(WorldMlpImage, ObservationModelConformance, models::ImageCase);
}  // namespace vts::testing
