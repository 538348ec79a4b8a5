// File: lightdark_training_test.cc
// The Light-Dark trainer and nets: the torch modules and the torch-free LightDarkModel compute the
// same Encode and Density from exported weights; a short training run lowers the heading and G
// losses and writes a loadable bundle; two runs with one seed write identical weights, and so does
// a run stopped and resumed; resuming with other options is refused.
#include "core/training/lightdark_trainer.h"

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "absl/strings/str_cat.h"
#include "core/domain/light_dark.h"
#include "core/models/bundle.h"
#include "core/models/model_loader.h"
#include "core/training/lightdark_data.h"
#include "core/training/lightdark_nets.h"

namespace vts::training {
namespace {

namespace fs = std::filesystem;

LightDarkTrainOptions SmallOptions(const std::string& name) {
  LightDarkTrainOptions o;
  o.loop.out_dir = (fs::path(testing::TempDir()) / name).string();
  o.pool = 512;
  o.refresh = 4;
  o.batch = 32;
  o.particles = 8;
  o.loop.checkpoint_every = 0;
  o.loop.progress = false;
  return o;
}

models::TensorMap Weights(const LightDarkTrainOptions& o) {
  auto w = models::ReadWeights((fs::path(o.loop.out_dir) / models::kWeightsFile).string());
  EXPECT_TRUE(w.ok()) << w.status();
  return w.ok() ? *w : models::TensorMap();
}

std::vector<std::string> LoggedSteps(const LightDarkTrainOptions& o) {
  std::ifstream in(fs::path(o.loop.out_dir) / "train_log.csv");
  std::vector<std::string> steps;
  for (std::string line; std::getline(in, line);) steps.push_back(line.substr(0, line.find(',')));
  return steps;
}

TEST(LightDarkTrainingTest, TorchAndTorchFreeInferenceAgree) {
  torch::manual_seed(5);
  const models::LightDarkArchitecture arch;
  LdZNet z(arch);
  ProposalNet p(arch.p_obs, arch.p_joint);
  CvaeNet g(LightDarkCvaeShape(arch));
  const std::string dir = (fs::path(testing::TempDir()) / "agree").string();
  const models::LightDarkNormalization norm;
  nlohmann::json manifest{{"domain", "lightdark"}, {"architecture", arch.ToJson()},
                          {"normalization", norm.ToJson()}};
  ASSERT_TRUE(models::WriteBundle(dir, manifest, ExportLightDarkTensors(z, p, g)).ok());
  auto model = models::LoadObservationModel(dir, "lightdark");
  ASSERT_TRUE(model.ok()) << model.status();

  const domain::LightDark domain;
  Rng rng(2);
  LightDarkPool pool(domain, 8, rng);
  const torch::Tensor images = pool.Images({0}, 0.4f, norm, rng);
  torch::NoGradGuard no_grad;
  const torch::Tensor m = z->obs->forward(z->encoder->forward(images));
  // Rebuild the same image as an Observation from the normalized tensor.
  Observation o;
  o.height = o.width = 32;
  o.channels = 3;
  o.pixels.resize(32 * 32 * 3);
  const float* img = images.data_ptr<float>();
  for (int pix = 0; pix < 1024; ++pix) {
    for (int c = 0; c < 3; ++c) {
      const float v = (img[c * 1024 + pix] * norm.pixel_std[c] + norm.pixel_mean[c]) * 255.0f;
      o.pixels[pix * 3 + c] = static_cast<uint8_t>(std::lround(v));
    }
  }
  auto f = (*model)->Encode(o);
  ASSERT_TRUE(f.ok());
  for (int k = 0; k < arch.m_dim(); ++k) EXPECT_NEAR((*f)[k], m[0][k].item<float>(), 2e-3) << k;
  StateMatrix s = pool.states();
  Eigen::VectorXf scores;
  (*model)->Density(*f, s, scores);
  const torch::Tensor logits = z->Logit(m.expand({8, -1}), StateInput(s, norm));
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(scores[i], logits[i].item<float>(), 2e-3) << i;
}

TEST(LightDarkTrainingTest, ShortRunLowersLossesAndWritesALoadableBundle) {
  LightDarkTrainOptions o = SmallOptions("short");
  o.zp_steps = 150;
  o.g_steps = 150;
  auto r = TrainLightDarkModels(o);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->steps, 300);
  EXPECT_LT(r->Last("heading_loss"), r->First("heading_loss"));
  EXPECT_LT(r->Last("g_loss"), r->First("g_loss"));
  EXPECT_TRUE(std::isfinite(r->Last("z_loss")) && std::isfinite(r->Last("p_loss")));
  EXPECT_TRUE(fs::exists(fs::path(o.loop.out_dir) / "train_log.csv"));
  auto model = models::LoadObservationModel(o.loop.out_dir, "lightdark");
  ASSERT_TRUE(model.ok()) << model.status();
  EXPECT_TRUE((*model)->specs().learned);
}

TEST(LightDarkTrainingTest, SameSeedSameWeights) {
  models::TensorMap weights[2];
  for (int run = 0; run < 2; ++run) {
    LightDarkTrainOptions o = SmallOptions(run == 0 ? "seed_a" : "seed_b");
    o.zp_steps = 12;
    o.g_steps = 8;
    ASSERT_TRUE(TrainLightDarkModels(o).ok());
    auto w = models::ReadWeights((fs::path(o.loop.out_dir) / models::kWeightsFile).string());
    ASSERT_TRUE(w.ok());
    weights[run] = *w;
  }
  ASSERT_EQ(weights[0].size(), weights[1].size());
  for (const auto& [name, t] : weights[0]) EXPECT_EQ(t.data, weights[1].at(name).data) << name;
}

TEST(LightDarkTrainingTest, StoppedAndResumedRunWritesTheSameWeights) {
  LightDarkTrainOptions straight = SmallOptions("straight");
  straight.zp_steps = 12;
  straight.g_steps = 8;
  straight.loop.log_every = 5;
  auto expected = TrainLightDarkModels(straight);
  ASSERT_TRUE(expected.ok()) << expected.status();
  const models::TensorMap want = Weights(straight);
  for (const int stop : {7, 15}) {  // inside the Z/P phase, inside the G phase
    SCOPED_TRACE(stop);
    LightDarkTrainOptions o = SmallOptions(absl::StrCat("resumed_", stop));
    o.zp_steps = 12;
    o.g_steps = 8;
    o.loop.log_every = 5;
    o.loop.checkpoint_every = 4;
    o.loop.stop_after = stop;
    auto first = TrainLightDarkModels(o);
    ASSERT_TRUE(first.ok()) << first.status();
    EXPECT_EQ(first->steps, stop);
    o.loop.stop_after = 0;
    o.loop.resume = true;
    auto r = TrainLightDarkModels(o);
    ASSERT_TRUE(r.ok()) << r.status();
    EXPECT_EQ(r->steps, 20);
    EXPECT_GE(r->wall_seconds, first->wall_seconds);
    EXPECT_EQ(r->Last("p_loss"), expected->Last("p_loss"));
    EXPECT_EQ(r->First("p_loss"), expected->First("p_loss"));
    EXPECT_EQ(r->Last("g_loss"), expected->Last("g_loss"));
    const models::TensorMap got = Weights(o);
    ASSERT_EQ(got.size(), want.size());
    for (const auto& [name, t] : want) EXPECT_EQ(t.data, got.at(name).data) << name;
    EXPECT_EQ(LoggedSteps(o), LoggedSteps(straight));
    // The resumed part keeps writing the snapshots.
    const std::string next = absl::StrCat("bundle_", (stop / 4 + 1) * 4);
    EXPECT_TRUE(fs::exists(fs::path(o.loop.out_dir) / "checkpoint" / next / "manifest.json")) << next;
  }
}

TEST(LightDarkTrainingTest, ResumeRefusesOtherOptions) {
  LightDarkTrainOptions o = SmallOptions("resume_other");
  o.zp_steps = 12;
  o.g_steps = 8;
  o.loop.stop_after = 5;
  ASSERT_TRUE(TrainLightDarkModels(o).ok());
  o.loop.stop_after = 0;
  o.loop.resume = true;
  LightDarkTrainOptions other_batch = o;
  other_batch.batch = 16;
  absl::Status st = TrainLightDarkModels(other_batch).status();
  EXPECT_EQ(st.code(), absl::StatusCode::kInvalidArgument) << st;
  EXPECT_NE(st.message().find("batch"), std::string::npos) << st;
  LightDarkTrainOptions other_seed = o;
  other_seed.loop.seed = 2;
  st = TrainLightDarkModels(other_seed).status();
  EXPECT_EQ(st.code(), absl::StatusCode::kInvalidArgument) << st;
  EXPECT_NE(st.message().find("seed"), std::string::npos) << st;
  // The refused attempts leave the checkpoint usable.
  auto r = TrainLightDarkModels(o);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->steps, 20);
}

TEST(LightDarkTrainingTest, RejectsBadOptions) {
  LightDarkTrainOptions o = SmallOptions("bad");
  o.zp_steps = o.g_steps = 0;
  EXPECT_EQ(TrainLightDarkModels(o).status().code(), absl::StatusCode::kInvalidArgument);
  o = SmallOptions("bad2");
  o.arch.fc[0] = 7;
  EXPECT_EQ(TrainLightDarkModels(o).status().code(), absl::StatusCode::kInvalidArgument);
  o = SmallOptions("bad3");
  o.proposal_negatives = 1.5;
  absl::Status st = TrainLightDarkModels(o).status();
  EXPECT_EQ(st.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(st.message().find("--proposal_negatives"), std::string::npos) << st;
  o = SmallOptions("bad4");
  o.uniform_negatives = -0.1;
  st = TrainLightDarkModels(o).status();
  EXPECT_NE(st.message().find("--uniform_negatives"), std::string::npos) << st;
  EXPECT_FALSE(fs::exists(fs::path(o.loop.out_dir) / "manifest.json"));
}

}  // namespace
}  // namespace vts::training
