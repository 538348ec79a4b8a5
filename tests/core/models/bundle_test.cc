// Tests for the model bundle format and LoadObservationModel: a save-then-load round trip gives
// bit-identical outputs, and every damaged bundle fails with its own status code and message.
#include "core/models/bundle.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "core/models/model_loader.h"
#include "tests/core/models/test_bundle.h"
#include "tests/testing/status_matchers.h"

namespace vts::models {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::vts::testing::IsOk;
using ::vts::testing::StatusIs;

class BundleTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::path(::testing::TempDir()) /
            ("bundle_test_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(root_);
    dir_ = (root_ / "floor" / "v1").string();
    arch_ = testing::TestArchitecture();
    ASSERT_THAT(WriteBundle(dir_, testing::TestManifest(arch_), testing::TestTensors(arch_)), IsOk());
  }
  void TearDown() override { fs::remove_all(root_); }

  std::string Weights() const { return (fs::path(dir_) / kWeightsFile).string(); }
  std::string ReadAll(const std::string& f) const {
    std::ifstream in(f, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  void WriteAll(const std::string& f, const std::string& s) const {
    std::ofstream(f, std::ios::binary | std::ios::trunc) << s;
  }
  void EditManifest(const std::function<void(nlohmann::json&)>& edit) const {
    const std::string path = (fs::path(dir_) / kManifestFile).string();
    nlohmann::json m = nlohmann::json::parse(ReadAll(path));
    edit(m);
    WriteAll(path, m.dump());
  }

  fs::path root_;
  std::string dir_;
  FloorArchitecture arch_;
};

TEST_F(BundleTest, RoundTripIsBitIdentical) {
  Bundle in_memory{dir_, testing::TestManifest(arch_), testing::TestTensors(arch_)};
  auto direct = MlpFloorModel::FromBundle(in_memory);
  ASSERT_THAT(direct, IsOk());
  auto loaded = LoadObservationModel(dir_, "floor");
  ASSERT_THAT(loaded, IsOk());
  EXPECT_TRUE((*loaded)->specs().learned);
  EXPECT_EQ((*loaded)->specs().feature_dim, arch_.z_obs.back() + 4);

  Observation o;
  o.values = {0.3f, 0.05f, 1.7f, 0.45f};
  auto fa = (*direct)->Encode(o), fb = (*loaded)->Encode(o);
  ASSERT_THAT(fa, IsOk());
  ASSERT_THAT(fb, IsOk());
  EXPECT_EQ(*fa, *fb);
  StateMatrix states(5, 2);
  states << 0.1f, 0.1f, 1.0f, 0.5f, 1.9f, 0.95f, 0.4f, 0.45f, 1.2f, 0.55f;
  Eigen::VectorXf da, db;
  (*direct)->Density(*fa, states, da);
  (*loaded)->Density(*fb, states, db);
  EXPECT_EQ(da, db);
  Rng ra(3), rb(3);
  StateMatrix pa, pb;
  (*direct)->Propose(*fa, 17, ra, pa);
  (*loaded)->Propose(*fb, 17, rb, pb);
  EXPECT_EQ(pa, pb);
  Features ga, gb;
  (*direct)->Generate(states.row(1), ra, ga);
  (*loaded)->Generate(states.row(1), rb, gb);
  EXPECT_EQ(ga, gb);
}

TEST_F(BundleTest, OracleByName) {
  auto oracle = LoadObservationModel("oracle", "floor");
  ASSERT_THAT(oracle, IsOk());
  EXPECT_FALSE((*oracle)->specs().learned);
}

TEST_F(BundleTest, MissingFolder) {
  EXPECT_THAT(LoadObservationModel((root_ / "nope").string()),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("not found")));
}

TEST_F(BundleTest, MissingManifest) {
  fs::remove(fs::path(dir_) / kManifestFile);
  EXPECT_THAT(LoadObservationModel(dir_),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("manifest.json")));
}

TEST_F(BundleTest, MissingWeights) {
  fs::remove(Weights());
  EXPECT_THAT(LoadObservationModel(dir_),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("weights file")));
}

TEST_F(BundleTest, TruncatedWeights) {
  const std::string s = ReadAll(Weights());
  WriteAll(Weights(), s.substr(0, s.size() / 2));
  EXPECT_THAT(LoadObservationModel(dir_),
              StatusIs(absl::StatusCode::kDataLoss, HasSubstr("truncated")));
}

TEST_F(BundleTest, CorruptWeights) {
  std::string s = ReadAll(Weights());
  s[s.size() - 100] ^= 0x5a;  // inside the last tensor's data
  WriteAll(Weights(), s);
  EXPECT_THAT(LoadObservationModel(dir_),
              StatusIs(absl::StatusCode::kDataLoss, HasSubstr("checksum")));
  WriteAll(Weights(), "garbage!");
  EXPECT_THAT(LoadObservationModel(dir_), StatusIs(absl::StatusCode::kDataLoss));
}

TEST_F(BundleTest, ManifestNotJson) {
  WriteAll((fs::path(dir_) / kManifestFile).string(), "{not json");
  EXPECT_THAT(LoadObservationModel(dir_),
              StatusIs(absl::StatusCode::kDataLoss, HasSubstr("not valid JSON")));
}

TEST_F(BundleTest, TensorShapeDisagreesWithManifest) {
  EditManifest([](nlohmann::json& m) { m["weights"]["tensors"]["z_joint.0.weight"] = {8, 99}; });
  EXPECT_THAT(LoadObservationModel(dir_),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("tensor z_joint.0.weight has shape [8, 18]")));
}

TEST_F(BundleTest, ArchitectureDisagreesWithWeights) {
  EditManifest([](nlohmann::json& m) { m["architecture"]["z_joint"] = {18, 16, 8, 1}; });
  EXPECT_THAT(LoadObservationModel(dir_),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("z_joint.0.weight")));
}

TEST_F(BundleTest, MissingTensor) {
  TensorMap t = testing::TestTensors(arch_);
  t.erase("g_log_sigma");
  ASSERT_THAT(WriteBundle(dir_, testing::TestManifest(arch_), t), IsOk());
  EXPECT_THAT(LoadObservationModel(dir_),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("g_log_sigma")));
}

TEST_F(BundleTest, WrongDomain) {
  EditManifest([](nlohmann::json& m) { m["domain"] = "lightdark"; });
  EXPECT_THAT(LoadObservationModel(dir_, "floor"),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("domain 'lightdark'")));
}

TEST_F(BundleTest, UnknownArchitecture) {
  EditManifest([](nlohmann::json& m) { m["architecture"]["type"] = "transformer"; });
  EXPECT_THAT(LoadObservationModel(dir_),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("architecture")));
}

TEST_F(BundleTest, ListsBundles) {
  auto list = ListModels(root_.string());
  ASSERT_THAT(list, IsOk());
  ASSERT_EQ(list->size(), 1u);
  EXPECT_EQ((*list)[0].name, "floor/v1");
  EXPECT_EQ((*list)[0].domain, "floor");
  EXPECT_THAT(ListModels((root_ / "missing").string()), StatusIs(absl::StatusCode::kNotFound));
}

// A version being copied in under a dot name is not a version yet; nor is a dot-named model.
TEST_F(BundleTest, SkipsFoldersWhoseNameStartsWithADot) {
  fs::copy(dir_, root_ / "floor" / ".v2");
  fs::create_directories(root_ / ".trash");
  fs::copy(dir_, root_ / ".trash" / "v1");
  auto list = ListModels(root_.string());
  ASSERT_THAT(list, IsOk());
  ASSERT_EQ(list->size(), 1u);
  EXPECT_EQ((*list)[0].name, "floor/v1");
}

// The manifest's agent_defaults reach the loaded model untouched; an oracle and a bundle
// without the section give null.
TEST_F(BundleTest, LoadModelCarriesTheManifestsAgentDefaults) {
  auto none = LoadModel(dir_, "floor");
  ASSERT_THAT(none, IsOk());
  EXPECT_TRUE(none->agent_defaults.is_null());
  const nlohmann::json defaults = {{"planner", {{"max_backup", 0.5}}}};
  EditManifest([&](nlohmann::json& m) { m[kAgentDefaultsKey] = defaults; });
  auto with = LoadModel(dir_, "floor");
  ASSERT_THAT(with, IsOk());
  EXPECT_EQ(with->agent_defaults, defaults);
  auto oracle = LoadModel("oracle", "floor");
  ASSERT_THAT(oracle, IsOk());
  EXPECT_TRUE(oracle->agent_defaults.is_null());
}

// A broken manifest is listed (so that loading reports it) rather than silently skipped.
TEST_F(BundleTest, ListsABundleWhoseManifestDoesNotParse) {
  fs::create_directories(root_ / "floor" / "v2");
  std::ofstream(root_ / "floor" / "v2" / "manifest.json") << "{\"domain\": \"floor\",";
  auto list = ListModels(root_.string());
  ASSERT_THAT(list, IsOk());
  ASSERT_EQ(list->size(), 2u);
  EXPECT_EQ((*list)[1].name, "floor/v2");
  EXPECT_EQ((*list)[1].domain, "");
  EXPECT_THAT(LoadObservationModel((*list)[1].path, "floor"),
              StatusIs(absl::StatusCode::kDataLoss));
}

// Both learned models read their normalization constants through ReadNormalization; a bad array
// is refused naming its key, and `out` keeps what it held.
TEST(ReadNormalizationTest, ReadsExactlySizeNumbers) {
  const nlohmann::json j = {{"good", {0.5, -2}}, {"short", {1}}, {"text", {1, "x"}}, {"flat", 3}};
  float out[2] = {7.0f, 7.0f};
  ASSERT_THAT(ReadNormalization(j, "good", 2, out), IsOk());
  EXPECT_EQ(out[0], 0.5f);
  EXPECT_EQ(out[1], -2.0f);
  float kept[2] = {7.0f, 7.0f};
  EXPECT_THAT(ReadNormalization(j, "short", 2, kept),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("normalization.short must be an array of 2 numbers")));
  EXPECT_THAT(ReadNormalization(j, "flat", 2, kept),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("normalization.flat")));
  EXPECT_THAT(ReadNormalization(j, "missing", 2, kept),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("normalization.missing")));
  EXPECT_EQ(kept[0], 7.0f);
  EXPECT_EQ(kept[1], 7.0f);
  EXPECT_THAT(ReadNormalization(j, "text", 2, kept),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("normalization.text is not numeric")));
}

}  // namespace
}  // namespace vts::models
