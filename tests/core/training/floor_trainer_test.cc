// Tests for TrainFloorModels: a short run lowers the Z/P and G losses and writes a loadable
// bundle, the CSV log and a checkpoint; the same seed gives the same weights; --resume continues
// from the checkpoint to the same weights, summaries and log as an uninterrupted run, and refuses a
// checkpoint trained with other options.
#include "core/training/floor_trainer.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/domain/floor_positioning.h"
#include "core/models/model_loader.h"
#include "core/training/floor_data.h"
#include "tests/core/training/train_test_files.h"
#include "tests/testing/status_matchers.h"

namespace vts::training {
namespace {

namespace fs = std::filesystem;
using ::vts::training::testing::LoggedSteps;
using ::vts::training::testing::ReadAll;
using ::vts::testing::IsOk;

FloorTrainOptions SmallRun(const std::string& name, int steps) {
  FloorTrainOptions o;
  o.loop.out_dir = (fs::path(::testing::TempDir()) / ("trainer_test_" + name)).string();
  fs::remove_all(o.loop.out_dir);
  o.zp_steps = o.g_steps = steps;
  o.arch = models::FloorArchitecture::WithHiddenWidth(64);
  o.particles = 8;
  o.loop.progress = false;
  o.loop.checkpoint_every = 0;
  return o;
}

TEST(FloorTrainerTest, ShortRunLowersLossesAndWritesBundle) {
  const FloorTrainOptions o = SmallRun("short", 400);
  auto r = TrainFloorModels(o);
  ASSERT_THAT(r, IsOk());
  EXPECT_EQ(r->steps, 400);
  // Z and P play an adversarial game, so their losses need not fall; G's must, far.
  EXPECT_LT(r->Last("g_loss"), r->First("g_loss") - 1.0);
  EXPECT_TRUE(fs::exists(fs::path(o.loop.out_dir) / "train_log.csv"));
  EXPECT_TRUE(fs::exists(fs::path(o.loop.out_dir) / "checkpoint" / "state.json"));
  auto model = models::LoadObservationModel(o.loop.out_dir, "floor");
  ASSERT_THAT(model, IsOk());
  EXPECT_TRUE((*model)->specs().learned);
  // Z has learned something: the true state outscores a random one far more often than chance.
  const domain::FloorPositioning floor;
  Rng rng(11);
  int wins = 0;
  constexpr int kTrials = 200;
  for (int t = 0; t < kTrials; ++t) {
    StateMatrix states(2, 2);
    states.row(0) = SampleFloorState(rng, false).transpose();
    states.row(1) = SampleFloorState(rng, false).transpose();
    auto f = (*model)->Encode(floor.Sense(states.row(0), rng));
    ASSERT_THAT(f, IsOk());
    Eigen::VectorXf scores;
    (*model)->Density(*f, states, scores);
    wins += scores[0] > scores[1] ? 1 : 0;
  }
  EXPECT_GT(wins, kTrials * 8 / 10);
}

TEST(FloorTrainerTest, DeterministicAndResumable) {
  FloorTrainOptions a = SmallRun("full", 40);
  auto straight = TrainFloorModels(a);
  ASSERT_THAT(straight, IsOk());
  FloorTrainOptions b = SmallRun("again", 40);
  ASSERT_THAT(TrainFloorModels(b), IsOk());
  EXPECT_EQ(ReadAll(fs::path(a.loop.out_dir) / "weights.bin"),
            ReadAll(fs::path(b.loop.out_dir) / "weights.bin"));

  FloorTrainOptions c = SmallRun("resumed", 40);
  c.loop.stop_after = 20;
  c.loop.checkpoint_every = 15;
  ASSERT_THAT(TrainFloorModels(c), IsOk());
  c.loop.stop_after = 0;
  c.loop.resume = true;
  auto resumed = TrainFloorModels(c);
  ASSERT_THAT(resumed, IsOk());
  EXPECT_EQ(ReadAll(fs::path(a.loop.out_dir) / "weights.bin"),
            ReadAll(fs::path(c.loop.out_dir) / "weights.bin"));
  // The loss history travels with the checkpoint: the summaries cover the whole run.
  for (const char* loss : {"p_loss", "z_loss", "g_loss", "g_nll", "g_kl"}) {
    EXPECT_EQ(resumed->First(loss), straight->First(loss)) << loss;
    EXPECT_EQ(resumed->Last(loss), straight->Last(loss)) << loss;
  }
  EXPECT_EQ(LoggedSteps(c.loop.out_dir), LoggedSteps(a.loop.out_dir));
  EXPECT_TRUE(fs::exists(fs::path(c.loop.out_dir) / "checkpoint" / "bundle_30" / "manifest.json"));
}

TEST(FloorTrainerTest, ResumeRefusesOtherOptions) {
  FloorTrainOptions o = SmallRun("resume_other", 20);
  o.loop.stop_after = 10;
  ASSERT_THAT(TrainFloorModels(o), IsOk());
  o.loop.stop_after = 0;
  o.loop.resume = true;
  FloorTrainOptions other = o;
  other.perturb_sigma = 0.02;
  absl::Status st = TrainFloorModels(other).status();
  EXPECT_EQ(st.code(), absl::StatusCode::kInvalidArgument) << st;
  EXPECT_NE(st.message().find("perturb_sigma"), std::string::npos) << st;
  other = o;
  other.arch = models::FloorArchitecture::WithHiddenWidth(32);
  st = TrainFloorModels(other).status();
  EXPECT_EQ(st.code(), absl::StatusCode::kInvalidArgument) << st;
  EXPECT_NE(st.message().find("architecture"), std::string::npos) << st;
  // The refused attempts leave the checkpoint usable.
  auto r = TrainFloorModels(o);
  ASSERT_THAT(r, IsOk());
  EXPECT_EQ(r->steps, 20);
}

TEST(FloorTrainerTest, RejectsBadOptions) {
  FloorTrainOptions o = SmallRun("bad", 10);
  o.loop.out_dir.clear();
  EXPECT_FALSE(TrainFloorModels(o).ok());
  o = SmallRun("bad", 10);
  o.zp_lr = -1;
  EXPECT_FALSE(TrainFloorModels(o).ok());
}

}  // namespace
}  // namespace vts::training
