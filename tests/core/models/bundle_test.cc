// Tests for the model bundle format and LoadObservationModel: a save-then-load round trip gives
// bit-identical outputs, and every damaged bundle fails with its own status code and message; a
// manifest field of the wrong kind or range fails the load naming the field and the rule, and
// never throws (core/models/manifest_fields.h).
#include "core/models/bundle.h"

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/models/lightdark_model.h"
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

// A manifest edit and the error its load must give.
struct BadManifest {
  std::function<void(nlohmann::json&)> edit;
  std::string error;
};

// Every field the Floor bundle reader takes, of the wrong kind or out of range: the load is
// INVALID_ARGUMENT naming the field and the rule, nothing is loaded, and ListModels still lists
// the bundle (domain empty when the domain itself is bad). Before manifest_fields.h several of
// these threw nlohmann's type_error out of the reader ("domain": 1 ended vts-server) and others
// wrapped silently (a width of 2^32 + 8 read as 8).
TEST_F(BundleTest, EveryManifestFieldOfTheWrongKindIsRefusedNamingTheFieldAndTheRule) {
  using Json = nlohmann::json;
  const std::string path = (fs::path(dir_) / kManifestFile).string();
  const std::string original = ReadAll(path);
  const std::vector<BadManifest> cases = {
      {[](Json& m) { m["domain"] = 1; }, "domain is 1; must be a string"},
      {[](Json& m) { m["domain"] = nullptr; }, "domain is null; must be a string"},
      {[](Json& m) { m["domain"] = {"floor"}; }, "domain is an array of 1; must be a string"},
      {[](Json& m) { m.erase("domain"); }, "domain is missing; must be a string"},
      {[](Json& m) { m["weights"] = "weights.bin"; },
       "weights is \"weights.bin\"; must be an object"},
      {[](Json& m) { m["weights"]["file"] = 7; }, "weights.file is 7; must be a string"},
      {[](Json& m) { m["weights"]["file"] = "../v2/weights.bin"; },
       "weights.file is \"../v2/weights.bin\"; must be the name of a file in the bundle folder"},
      {[](Json& m) { m["weights"]["tensors"] = Json::array(); },
       "weights.tensors is an array of 0; must be an object"},
      {[](Json& m) { m["weights"]["tensors"]["g_log_sigma"] = "4"; },
       "weights.tensors.g_log_sigma is \"4\"; must be an array of 0 to 8 integers in [0, "
       "268435456]"},
      {[](Json& m) { m["weights"]["tensors"]["g_log_sigma"] = {4.5}; },
       "weights.tensors.g_log_sigma[0] is 4.5; must be an integer in [0, 268435456]"},
      {[](Json& m) { m["weights"]["tensors"]["g_log_sigma"] = {-4}; },
       "weights.tensors.g_log_sigma[0] is -4; must be an integer in [0, 268435456]"},
      {[](Json& m) { m["architecture"] = "mlp"; }, "architecture is \"mlp\"; must be an object"},
      {[](Json& m) { m.erase("architecture"); }, "architecture is missing; must be an object"},
      {[](Json& m) { m["architecture"]["type"] = 3; }, "architecture.type is 3; must be a string"},
      {[](Json& m) { m["architecture"]["z_obs"] = "4,8"; },
       "architecture.z_obs is \"4,8\"; must be an array of 2 to 65 integers in [1, 65536]"},
      {[](Json& m) { m["architecture"]["z_obs"][1] = "8"; },
       "architecture.z_obs[1] is \"8\"; must be an integer in [1, 65536]"},
      {[](Json& m) { m["architecture"]["z_obs"][1] = (uint64_t{1} << 32) + 8; },
       "architecture.z_obs[1] is 4294967304; must be an integer in [1, 65536]"},
      {[](Json& m) { m["architecture"]["latent_dim"] = "64"; },
       "architecture.latent_dim is \"64\"; must be an integer in [1, 65536]"},
      {[](Json& m) { m["architecture"]["noise_dim"] = 64.0; },
       "architecture.noise_dim is 64.0; must be an integer in [1, 65536]"},
      {[](Json& m) { m["architecture"]["noise_dim"] = -(int64_t{1} << 40); },
       "architecture.noise_dim is -1099511627776; must be an integer in [1, 65536]"},
      {[](Json& m) { m["architecture"]["fold_floors"] = 1; },
       "architecture.fold_floors is 1; must be true or false"},
      {[](Json& m) { m["normalization"] = Json::array(); },
       "normalization is an array of 0; must be an object"},
      {[](Json& m) { m.erase("normalization"); }, "normalization is missing; must be an object"},
      {[](Json& m) { m["normalization"]["obs_mean"][2] = "0.5"; },
       "normalization.obs_mean[2] is \"0.5\"; must be a finite number"},
      {[](Json& m) { m["normalization"]["obs_scale"] = Json::object(); },
       "normalization.obs_scale is an object; must be an array of 4 finite numbers"},
      {[](Json& m) { m["normalization"]["state_mean"][0] = 1e39; },
       "normalization.state_mean[0] is 1e+39; must be a finite number"},
      {[](Json& m) { m["name"] = 5; }, "name is 5; must be a string"},
      {[](Json& m) { m["world"] = 3; }, "manifest.json's \"world\" must be a file name"},
  };
  for (const BadManifest& bad : cases) {
    WriteAll(path, original);
    EditManifest(bad.edit);
    SCOPED_TRACE(ReadAll(path).substr(0, 300));
    EXPECT_THAT(LoadModel(dir_, "floor"),
                StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr(bad.error)));
    absl::StatusOr<std::vector<BundleInfo>> list = ListModels(root_.string());
    ASSERT_THAT(list, IsOk());
    ASSERT_EQ(list->size(), 1u);
    EXPECT_EQ((*list)[0].name, "floor/v1");
  }
  // The read errors name the file too.
  EditManifest([](Json& m) { m["domain"] = 1; });
  EXPECT_THAT(ReadBundle(dir_), StatusIs(absl::StatusCode::kInvalidArgument,
                                         HasSubstr(path + ": domain is 1; must be a string")));
  EXPECT_EQ((*ListModels(root_.string()))[0].domain, "");
  WriteAll(path, original);
  EXPECT_THAT(LoadModel(dir_, "floor"), IsOk());
}

// A manifest nested without end is refused before anything copies or prints it (both recurse);
// one that is not an object is not a manifest. Both are still listed.
TEST_F(BundleTest, AManifestNestedTooDeepOrNotAnObjectIsRefused) {
  const std::string path = (fs::path(dir_) / kManifestFile).string();
  const int depth = 200000;
  WriteAll(path, "{\"domain\": \"floor\", \"training\": " + std::string(depth, '[') +
                     std::string(depth, ']') + "}");
  EXPECT_THAT(LoadModel(dir_, "floor"), StatusIs(absl::StatusCode::kInvalidArgument,
                                                 HasSubstr("nests deeper than 32 levels")));
  absl::StatusOr<std::vector<BundleInfo>> list = ListModels(root_.string());
  ASSERT_THAT(list, IsOk());
  ASSERT_EQ(list->size(), 1u);
  EXPECT_TRUE((*list)[0].training.is_null());
  WriteAll(path, "[1, 2]");
  EXPECT_THAT(LoadModel(dir_, "floor"),
              StatusIs(absl::StatusCode::kDataLoss, HasSubstr("is an array of 2, not a JSON object")));
  EXPECT_EQ(ListModels(root_.string())->size(), 1u);
}

// The Light-Dark reader's own fields (its architecture and normalization), of the wrong kind.
TEST(LightDarkManifestTest, EveryFieldOfTheWrongKindIsRefusedNamingTheFieldAndTheRule) {
  using Json = nlohmann::json;
  const Json arch = LightDarkArchitecture::Reference().ToJson();
  ASSERT_THAT(LightDarkArchitecture::FromJson(arch), IsOk());
  const std::vector<BadManifest> cases = {
      {[](Json& a) { a["type"] = false; }, "architecture.type is false; must be a string"},
      {[](Json& a) { a["image_size"] = "32"; },
       "architecture.image_size is \"32\"; must be an integer in [1, 4096]"},
      {[](Json& a) { a["latent_dim"] = 16.5; },
       "architecture.latent_dim is 16.5; must be an integer in [1, 65536]"},
      {[](Json& a) { a["pointwise"] = "yes"; },
       "architecture.pointwise is \"yes\"; must be true or false"},
      {[](Json& a) { a.erase("pointwise"); },
       "architecture.pointwise is missing; must be true or false"},
      {[](Json& a) { a["conv_strides"][0] = nullptr; },
       "architecture.conv_strides[0] is null; must be an integer in [1, 65536]"},
      {[](Json& a) { a["fc"] = Json::object(); },
       "architecture.fc is an object; must be an array of 1 to 65 integers in [1, 65536]"},
  };
  for (const BadManifest& bad : cases) {
    Json edited = arch;
    bad.edit(edited);
    EXPECT_THAT(LightDarkArchitecture::FromJson(edited),
                StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr(bad.error)))
        << edited.dump();
  }
  const Json norm = LightDarkNormalization().ToJson();
  ASSERT_THAT(LightDarkNormalization::FromJson(norm), IsOk());
  Json bad_norm = norm;
  bad_norm["pixel_std"][1] = "x";
  EXPECT_THAT(LightDarkNormalization::FromJson(bad_norm),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("normalization.pixel_std[1] is \"x\"; must be a finite number")));
  EXPECT_THAT(LightDarkNormalization::FromJson(Json(3)),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("normalization is 3; must be an object")));
  // The model's own reading of the manifest (domain, name) before any tensor is looked at.
  Json manifest = {{"domain", 1}, {"architecture", arch}, {"normalization", norm}};
  EXPECT_THAT(LightDarkModel::FromBundle(Bundle{"ld", manifest, {}}),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("domain is 1; must be a string")));
  manifest["domain"] = "lightdark";
  manifest["name"] = {{"first", "ld"}};
  EXPECT_THAT(LightDarkModel::FromBundle(Bundle{"ld", manifest, {}}),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("name is an object; must be a string")));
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
                       HasSubstr("normalization.short is an array of 1; must be an array of 2 "
                                 "finite numbers")));
  EXPECT_THAT(ReadNormalization(j, "flat", 2, kept),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("normalization.flat")));
  EXPECT_THAT(ReadNormalization(j, "missing", 2, kept),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("normalization.missing")));
  EXPECT_EQ(kept[0], 7.0f);
  EXPECT_EQ(kept[1], 7.0f);
  EXPECT_THAT(ReadNormalization(j, "text", 2, kept),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("normalization.text[1] is \"x\"; must be a finite number")));
}

}  // namespace
}  // namespace vts::models
