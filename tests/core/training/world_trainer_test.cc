// Tests for TrainWorldModels: a tiny world trained in seconds writes a bundle that carries its
// world (files, digest, options), loads, and whose Z ranks the true state above far-off states
// (a check an untrained network fails); the data follows the documented distribution; the same
// seed gives the same weights and a resumed run the weights of a straight one; a checkpoint of
// another world file or other options, and options that do not fit the world, are refused.
#include "core/training/world_trainer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/domain/world_geometry.h"
#include "core/models/model_loader.h"
#include "core/models/world_bundle.h"
#include "core/training/world_data.h"
#include "tests/core/models/test_world_bundle.h"
#include "tests/core/training/train_test_files.h"
#include "tests/testing/status_matchers.h"
#include "tests/testing/test_worlds.h"

namespace vts::training {
namespace {

namespace fs = std::filesystem;
using ::vts::training::testing::LoggedSteps;
using ::vts::training::testing::ReadAll;
using ::testing::HasSubstr;
using ::vts::testing::IsOk;
using ::vts::testing::ParseOrDie;
using ::vts::testing::StatusIs;

WorldTrainOptions SmallRun(const std::string& name, const std::string& json, int steps,
                           int width = 32) {
  WorldTrainOptions o = DefaultWorldTrainOptions(ParseOrDie(json));
  o.loop.out_dir = (fs::path(::testing::TempDir()) / ("world_trainer_test_" + name)).string();
  fs::remove_all(o.loop.out_dir);
  o.zp_steps = o.g_steps = steps;
  o.arch = models::WorldArchitecture::ForWorld(*o.world, width);
  o.particles = 8;
  o.normalization_samples = 2000;
  o.loop.progress = false;
  o.loop.checkpoint_every = 0;
  return o;
}

// The share of `trials` pairs in which Z scores the state the observation was sensed at above a
// free state at least 0.5 m from it.
double TrueAboveFar(const models::ObservationModel& model, const domain::WorldSpec& world,
                    int trials) {
  const WorldSampler sampler(std::make_shared<const domain::WorldSpec>(world), 0.0);
  const domain::WorldSensor sensor(std::make_shared<const domain::WorldSpec>(world));
  Rng rng(11);
  int wins = 0;
  for (int t = 0; t < trials; ++t) {
    StateMatrix states(2, 2);
    const Eigen::Vector2f truth = sampler.SampleFree(rng);
    Eigen::Vector2f far;
    do {
      far = sampler.SampleFree(rng);
    } while ((far - truth).norm() < 0.5f);
    states.row(0) = truth.transpose();
    states.row(1) = far.transpose();
    auto f = model.Encode(sensor.Sense(truth[0], truth[1], rng));
    EXPECT_THAT(f, IsOk());
    Eigen::VectorXf scores;
    model.Density(*f, states, scores);
    wins += scores[0] > scores[1] ? 1 : 0;
  }
  return static_cast<double>(wins) / trials;
}

TEST(WorldTrainerTest, TinyWorldTrainsInSecondsAndItsZRanksTheTruth) {
  const WorldTrainOptions o = SmallRun("short", vts::testing::TwoRoomsJson(), 300);
  auto r = TrainWorldModels(o);
  ASSERT_THAT(r, IsOk());
  EXPECT_EQ(r->steps, 300);
  EXPECT_LT(r->Last("g_loss"), r->First("g_loss") - 1.0);
  const fs::path out(o.loop.out_dir);
  for (const char* file : {"manifest.json", "weights.bin", "world.json", "train_log.csv"}) {
    EXPECT_TRUE(fs::exists(out / file)) << file;
  }
  EXPECT_EQ(ReadAll(out / "world.json"), o.world->source);
  std::ifstream in(out / "manifest.json");
  const nlohmann::json manifest = nlohmann::json::parse(in);
  EXPECT_EQ(manifest["domain"], "two_rooms");
  EXPECT_EQ(manifest["name"], "two_rooms/world_trainer_test_short");
  EXPECT_EQ(manifest[models::kWorldDigestKey], domain::WorldDigest(*o.world));
  EXPECT_EQ(manifest["training"]["world_digest"], domain::WorldDigest(*o.world));
  EXPECT_EQ(manifest["training"]["zp_steps"], 300);
  EXPECT_EQ(manifest["training"]["region_share"], 0.25);
  EXPECT_GT(manifest["training"]["wall_seconds"].get<double>(), 0.0);
  EXPECT_EQ(manifest["architecture"]["type"], models::kWorldArchitectureType);

  auto loaded = models::LoadModel(o.loop.out_dir, "two_rooms");
  ASSERT_THAT(loaded, IsOk());
  ASSERT_NE(loaded->world, nullptr);
  EXPECT_EQ(loaded->world->name, "two_rooms");
  const double trained = TrueAboveFar(*loaded->model, *o.world, 200);
  EXPECT_GT(trained, 0.7);
  RecordProperty("true_above_far_trained", std::to_string(trained));

  // The same check fails for an untrained network of the same shape, so it measures training.
  const std::string untrained_dir = o.loop.out_dir + "_untrained";
  ASSERT_THAT(models::testing::WriteTestWorldBundle(untrained_dir, *o.world, 32), IsOk());
  auto untrained = models::LoadObservationModel(untrained_dir, "two_rooms");
  ASSERT_THAT(untrained, IsOk());
  const double random = TrueAboveFar(**untrained, *o.world, 200);
  EXPECT_LT(random, 0.7);
  RecordProperty("true_above_far_untrained", std::to_string(random));
}

TEST(WorldTrainerTest, ImageWorldWritesItsMapAndLoads) {
  const WorldTrainOptions o = SmallRun("image", vts::testing::ImageWorldJson(), 20, 16);
  ASSERT_THAT(TrainWorldModels(o), IsOk());
  EXPECT_EQ(ReadAll(fs::path(o.loop.out_dir) / "map.png"), vts::testing::MapPng());
  auto model = models::LoadObservationModel(o.loop.out_dir, "painted");
  ASSERT_THAT(model, IsOk());
  EXPECT_EQ((*model)->specs().domain, "painted");
  // Per-channel normalization: this map's red channel is 255 on its left half and 0 elsewhere.
  std::ifstream in(fs::path(o.loop.out_dir) / "manifest.json");
  const nlohmann::json norm = nlohmann::json::parse(in)["normalization"];
  ASSERT_EQ(norm["obs_mean"].size(), 3u);
  EXPECT_GT(norm["obs_mean"][0].get<double>(), 60.0);
  EXPECT_GT(norm["obs_scale"][0].get<double>(), 60.0);
}

TEST(WorldDataTest, StatesAreFreeAndNoiseRegionsGetTheirShare) {
  const auto world = ParseOrDie(vts::testing::TwoRoomsJson());  // lit strip x ∈ [0.4, 0.6]
  const WorldSampler sampler(world, 0.25);
  Rng rng(3);
  int in_strip = 0;
  constexpr int kDraws = 20000;
  for (int i = 0; i < kDraws; ++i) {
    const Eigen::Vector2f s = sampler.SampleState(rng);
    ASSERT_TRUE(domain::IsFreePoint(*world, s[0], s[1])) << s.transpose();
    in_strip += s[0] >= 0.4f && s[0] <= 0.6f;
  }
  // 0.25 from the strip, plus the strip's share (0.2 of 1.92 free m²) of the rest.
  const double expected = 0.25 + 0.75 * 0.2 / 1.92;
  EXPECT_NEAR(static_cast<double>(in_strip) / kDraws, expected, 0.015);
  // Perturbation at the sensor's resolution: its noise out of the strip; in it, the strip's 0.002
  // is below the floor of 1e-3 × the bounds' diagonal.
  EXPECT_DOUBLE_EQ(sampler.PerturbSigma({0.2f, 0.5f}), 0.02);
  EXPECT_DOUBLE_EQ(sampler.PerturbSigma({0.5f, 0.5f}), 1e-3 * std::sqrt(5.0));
  const WorldSampler image(ParseOrDie(vts::testing::ImageWorldJson()), 0.25);
  EXPECT_DOUBLE_EQ(image.PerturbSigma({0.2f, 0.5f}), 0.4 / 8);
}

TEST(WorldTrainerTest, DeterministicAndResumable) {
  const std::string json = vts::testing::TwoRoomsJson();
  WorldTrainOptions a = SmallRun("full", json, 40, 16);
  auto straight = TrainWorldModels(a);
  ASSERT_THAT(straight, IsOk());
  WorldTrainOptions b = SmallRun("again", json, 40, 16);
  ASSERT_THAT(TrainWorldModels(b), IsOk());
  EXPECT_EQ(ReadAll(fs::path(a.loop.out_dir) / "weights.bin"),
            ReadAll(fs::path(b.loop.out_dir) / "weights.bin"));

  WorldTrainOptions c = SmallRun("resumed", json, 40, 16);
  c.loop.stop_after = 20;
  c.loop.checkpoint_every = 15;
  ASSERT_THAT(TrainWorldModels(c), IsOk());
  // The snapshot is a loadable bundle with its world.
  EXPECT_THAT(models::LoadModel((fs::path(c.loop.out_dir) / "checkpoint" / "bundle_15").string(),
                                "two_rooms"),
              IsOk());
  c.loop.stop_after = 0;
  c.loop.resume = true;
  auto resumed = TrainWorldModels(c);
  ASSERT_THAT(resumed, IsOk());
  EXPECT_EQ(ReadAll(fs::path(a.loop.out_dir) / "weights.bin"),
            ReadAll(fs::path(c.loop.out_dir) / "weights.bin"));
  for (const char* loss : {"p_loss", "z_loss", "g_loss", "g_nll", "g_kl"}) {
    EXPECT_EQ(resumed->Last(loss), straight->Last(loss)) << loss;
  }
  EXPECT_EQ(LoggedSteps(c.loop.out_dir), LoggedSteps(a.loop.out_dir));
}

TEST(WorldTrainerTest, ResumeRefusesAnotherWorldFileOrOtherOptions) {
  const std::string json = vts::testing::TwoRoomsJson();
  WorldTrainOptions o = SmallRun("resume_other", json, 20, 16);
  o.loop.stop_after = 10;
  ASSERT_THAT(TrainWorldModels(o), IsOk());
  o.loop.stop_after = 0;
  o.loop.resume = true;
  // The same world with a wall moved: same name and sizes, another digest.
  std::string edited = json;
  edited.replace(edited.find("0.95, 0.0"), 9, "0.90, 0.0");
  WorldTrainOptions other = o;
  other.world = ParseOrDie(edited);
  EXPECT_THAT(TrainWorldModels(other).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("world_digest")));
  other = o;
  other.region_share = 0.5;
  EXPECT_THAT(TrainWorldModels(other).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("region_share")));
  auto r = TrainWorldModels(o);
  ASSERT_THAT(r, IsOk());
  EXPECT_EQ(r->steps, 20);
}

TEST(WorldTrainerTest, RejectsOptionsThatDoNotFitTheWorld) {
  WorldTrainOptions o = SmallRun("bad", vts::testing::TwoRoomsJson(), 10, 16);
  o.arch = models::WorldArchitecture::ForObservationDim(16, 16);  // 16 beams, the world has 8
  EXPECT_THAT(TrainWorldModels(o).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("observes 8")));
  o = SmallRun("bad", vts::testing::TwoRoomsJson(), 10, 16);
  o.region_share = 1.5;
  EXPECT_THAT(TrainWorldModels(o).status(), StatusIs(absl::StatusCode::kInvalidArgument));
  o = SmallRun("bad", vts::testing::TwoRoomsJson(), 10, 16);
  o.world = nullptr;
  EXPECT_THAT(TrainWorldModels(o).status(), StatusIs(absl::StatusCode::kInvalidArgument));
  EXPECT_FALSE(fs::exists(fs::path(o.loop.out_dir) / "manifest.json"));
}

TEST(WorldTrainerTest, DefaultsFollowTheSensor) {
  const WorldTrainOptions range = DefaultWorldTrainOptions(ParseOrDie(vts::testing::TwoRoomsJson()));
  EXPECT_EQ(range.zp_steps, kRangeSteps);
  EXPECT_EQ(range.arch.obs_dim, 8);
  const WorldTrainOptions image =
      DefaultWorldTrainOptions(ParseOrDie(vts::testing::ImageWorldJson()));
  EXPECT_EQ(image.zp_steps, kImageSteps);
  EXPECT_EQ(image.arch.obs_dim, 192);
}

}  // namespace
}  // namespace vts::training
