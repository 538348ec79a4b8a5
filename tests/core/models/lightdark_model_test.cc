// File: lightdark_model_test.cc
// LightDarkModel (torch-free inference): output shapes of Encode/Density/Propose/Generate on a
// bundle of random weights, bit-identical save/load round trip, clear errors for damaged bundles,
// and a small seeded evaluation of the shipped bundle models/lightdark/v3 (filter + PFT-DPW).
#include "core/models/lightdark_model.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>

#include <gtest/gtest.h>

#include "absl/strings/str_cat.h"
#include "core/agent/agent.h"
#include "core/agent/tuned_options.h"
#include "core/domain/light_dark.h"
#include "core/eval/episode_runner.h"
#include "core/eval/local_controller.h"
#include "core/models/model_loader.h"
#include "tests/testing/observation_model_conformance.h"

namespace vts::models {
namespace {

namespace fs = std::filesystem;

void AddRandom(TensorMap& t, const std::string& name, std::vector<int64_t> shape, Rng& rng) {
  int64_t fan_in = 1, n = 1;
  for (size_t i = 0; i < shape.size(); ++i) {
    n *= shape[i];
    if (i > 0) fan_in *= shape[i];
  }
  Tensor x{shape, std::vector<float>(n)};
  const double scale = shape.size() == 1 ? 0.1 : 1.0 / std::sqrt(static_cast<double>(fan_in));
  for (float& v : x.data) v = static_cast<float>(rng.Normal(0.0, scale));
  t[name] = std::move(x);
}

void AddMlp(TensorMap& t, const std::string& net, const std::vector<int>& d, Rng& rng) {
  for (size_t i = 0; i + 1 < d.size(); ++i) {
    AddRandom(t, absl::StrCat(net, ".", i, ".weight"), {d[i + 1], d[i]}, rng);
    AddRandom(t, absl::StrCat(net, ".", i, ".bias"), {d[i + 1]}, rng);
  }
}

// A bundle folder with random weights for `arch`.
std::string RandomBundle(const LightDarkArchitecture& arch, const std::string& name) {
  Rng rng(7);
  TensorMap t;
  if (arch.pointwise) {
    AddRandom(t, "conv_pw.weight", {3, 3, 1, 1}, rng);
    AddRandom(t, "conv_pw.bias", {3}, rng);
  }
  int in = 3;
  for (size_t i = 0; i < arch.conv_channels.size(); ++i) {
    AddRandom(t, absl::StrCat("conv.", i, ".weight"), {arch.conv_channels[i], in, 3, 3}, rng);
    AddRandom(t, absl::StrCat("conv.", i, ".bias"), {arch.conv_channels[i]}, rng);
    in = arch.conv_channels[i];
  }
  AddMlp(t, "fc", arch.fc, rng);
  AddMlp(t, "z_obs", arch.z_obs, rng);
  AddMlp(t, "z_joint", arch.z_joint, rng);
  AddMlp(t, "p_obs", arch.p_obs, rng);
  AddMlp(t, "p_joint", arch.p_joint, rng);
  AddMlp(t, "p_heading", arch.p_heading, rng);
  AddMlp(t, "g_dec", arch.g_dec, rng);
  AddRandom(t, "g_log_sigma", {arch.feature_dim()}, rng);
  const std::string dir = (fs::path(::testing::TempDir()) / name).string();
  nlohmann::json manifest{{"domain", "lightdark"}, {"name", name}, {"architecture", arch.ToJson()},
                          {"normalization", LightDarkNormalization().ToJson()}};
  EXPECT_TRUE(WriteBundle(dir, manifest, t).ok());
  return dir;
}

std::unique_ptr<LightDarkModel> Load(const std::string& dir) {
  auto bundle = ReadBundle(dir, "lightdark");
  EXPECT_TRUE(bundle.ok()) << bundle.status();
  auto model = LightDarkModel::FromBundle(*bundle);
  EXPECT_TRUE(model.ok()) << model.status();
  return model.ok() ? std::move(*model) : nullptr;
}

TEST(LightDarkModelTest, ShapesOfEveryCall) {
  for (const auto& arch : {LightDarkArchitecture(), LightDarkArchitecture::Reference()}) {
    ASSERT_TRUE(arch.Validate().ok()) << arch.Validate();
    auto model = Load(RandomBundle(arch, absl::StrCat("shapes_", arch.feature_dim())));
    ASSERT_NE(model, nullptr);
    const domain::LightDark domain;
    Rng rng(1);
    StateMatrix s;
    domain.SampleFreeStates(rng, 100, s);
    auto f = model->Encode(domain.Sense(s.row(0), rng));
    ASSERT_TRUE(f.ok()) << f.status();
    EXPECT_EQ(f->size(), arch.m_dim() + arch.feature_dim());
    EXPECT_EQ(model->specs().feature_dim, f->size());
    Eigen::VectorXf scores;
    model->Density(*f, s, scores);
    ASSERT_EQ(scores.size(), 100);
    EXPECT_TRUE(scores.allFinite());
    StateMatrix proposed;
    model->Propose(*f, 50, rng, proposed);
    ASSERT_EQ(proposed.rows(), 50);
    ASSERT_EQ(proposed.cols(), 3);
    for (int i = 0; i < 50; ++i) {
      EXPECT_TRUE(domain::Hallway::IsFree(proposed(i, 0), proposed(i, 1)));
      const float k = proposed(i, 2) / static_cast<float>(M_PI / 4);
      EXPECT_NEAR(k, std::round(k), 1e-4);
    }
    Features g;
    model->Generate(s.row(1), rng, g);
    EXPECT_EQ(g.size(), f->size());
    EXPECT_TRUE(g.allFinite());
  }
}

TEST(LightDarkModelTest, RejectsWrongObservationsAndDamagedBundles) {
  const std::string dir = RandomBundle(LightDarkArchitecture(), "damaged");
  auto model = Load(dir);
  ASSERT_NE(model, nullptr);
  EXPECT_EQ(model->Encode(Observation::FromValues({1, 2, 3, 4})).status().code(),
            absl::StatusCode::kInvalidArgument);
  auto bundle = ReadBundle(dir, "lightdark");
  ASSERT_TRUE(bundle.ok());
  bundle->tensors.erase("z_joint.0.weight");
  EXPECT_EQ(LightDarkModel::FromBundle(*bundle).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(ReadBundle(dir, "floor").status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(LightDarkModelTest, SaveLoadRoundTripIsBitIdentical) {
  const std::string dir = RandomBundle(LightDarkArchitecture(), "roundtrip");
  auto first = ReadBundle(dir, "lightdark");
  ASSERT_TRUE(first.ok());
  const std::string copy = dir + "_copy";
  ASSERT_TRUE(WriteBundle(copy, first->manifest, first->tensors).ok());
  auto second = ReadBundle(copy, "lightdark");
  ASSERT_TRUE(second.ok());
  ASSERT_EQ(first->tensors.size(), second->tensors.size());
  for (const auto& [name, t] : first->tensors) {
    EXPECT_EQ(t.shape, second->tensors.at(name).shape) << name;
    EXPECT_EQ(t.data, second->tensors.at(name).data) << name;  // exact float equality
  }
  auto a = Load(dir), b = Load(copy);
  const domain::LightDark domain;
  Rng rng(3);
  StateMatrix s;
  domain.SampleFreeStates(rng, 20, s);
  const Observation o = domain.Sense(s.row(0), rng);
  auto fa = a->Encode(o), fb = b->Encode(o);
  ASSERT_TRUE(fa.ok() && fb.ok());
  EXPECT_EQ(*fa, *fb);
  Eigen::VectorXf da, db;
  a->Density(*fa, s, da);
  b->Density(*fb, s, db);
  EXPECT_EQ(da, db);
}

// The shipped default bundle must localize and reach the goal on a small seeded evaluation, and
// do so about as fast as the paper (18 steps; v3 averages 16.3 over 500 episodes, v1 took 35).
TEST(LightDarkModelTest, ShippedBundleSucceeds) {
  const std::string dir = std::string(VTS_SOURCE_DIR) + "/models/lightdark/v3";
  auto model = LoadModel(dir, "lightdark");
  ASSERT_TRUE(model.ok()) << model.status();
  auto tuned = agent::TunedAgentOptions(model->agent_defaults, dir);
  ASSERT_TRUE(tuned.ok()) << tuned.status();
  auto domain = std::make_shared<const domain::LightDark>();
  constexpr int kEpisodes = 8;
  int successes = 0, success_steps = 0;
  for (int e = 0; e < kEpisodes; ++e) {
    auto agent = agent::Agent::Create(domain, model->model, *tuned);
    ASSERT_TRUE(agent.ok()) << agent.status();
    eval::LocalController controller(std::move(*agent));
    auto r = eval::RunEpisode(*domain, controller, 1, e);
    ASSERT_TRUE(r.ok()) << r.status();
    successes += r->success;
    if (r->success) success_steps += r->steps;
  }
  EXPECT_GE(successes, kEpisodes - 1) << successes << "/" << kEpisodes;
  EXPECT_LE(success_steps, 25 * std::max(successes, 1)) << success_steps << " steps";
}

}  // namespace
}  // namespace vts::models

namespace vts::testing {
// The shipped learned Light-Dark bundle (image observations), held to the same contract as the
// Floor models.
struct LightDarkV3Case {
  static std::shared_ptr<const models::ObservationModel> MakeModel() {
    auto model = models::LoadObservationModel(
        std::string(VTS_SOURCE_DIR) + "/models/lightdark/v3", "lightdark");
    EXPECT_TRUE(model.ok()) << model.status();
    return model.ok() ? *model : nullptr;
  }
  static std::unique_ptr<const domain::Domain> MakeDomain() {
    return std::make_unique<domain::LightDark>();
  }
};
INSTANTIATE_TYPED_TEST_SUITE_P(LightDarkV3, ObservationModelConformance, LightDarkV3Case);
}  // namespace vts::testing
