// Tests for TrainFloorModels: a short run lowers the Z/P and G losses and writes a loadable
// bundle, the CSV log and a checkpoint; the same seed gives the same weights; --resume continues
// from the checkpoint to the same result as an uninterrupted run.
#include "core/training/floor_trainer.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "core/domain/floor_positioning.h"
#include "core/models/model_loader.h"
#include "core/training/floor_data.h"
#include "tests/testing/status_matchers.h"

namespace vts::training {
namespace {

namespace fs = std::filesystem;
using ::vts::testing::IsOk;

FloorTrainOptions SmallRun(const std::string& name, int steps) {
  FloorTrainOptions o;
  o.out_dir = (fs::path(::testing::TempDir()) / ("trainer_test_" + name)).string();
  fs::remove_all(o.out_dir);
  o.zp_steps = o.g_steps = steps;
  o.arch = models::FloorArchitecture::WithHiddenWidth(64);
  o.particles = 8;
  o.progress = false;
  o.checkpoint_every = 0;
  return o;
}

std::string ReadAll(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(FloorTrainerTest, ShortRunLowersLossesAndWritesBundle) {
  const FloorTrainOptions o = SmallRun("short", 400);
  auto r = TrainFloorModels(o);
  ASSERT_THAT(r, IsOk());
  EXPECT_EQ(r->steps, 400);
  // Z and P play an adversarial game, so their losses need not fall; G's must, far.
  EXPECT_LT(r->g_loss, r->first_g_loss - 1.0);
  EXPECT_TRUE(fs::exists(fs::path(o.out_dir) / "train_log.csv"));
  EXPECT_TRUE(fs::exists(fs::path(o.out_dir) / "checkpoint" / "state.json"));
  auto model = models::LoadObservationModel(o.out_dir, "floor");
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
  ASSERT_THAT(TrainFloorModels(a), IsOk());
  FloorTrainOptions b = SmallRun("again", 40);
  ASSERT_THAT(TrainFloorModels(b), IsOk());
  EXPECT_EQ(ReadAll(fs::path(a.out_dir) / "weights.bin"), ReadAll(fs::path(b.out_dir) / "weights.bin"));

  FloorTrainOptions c = SmallRun("resumed", 40);
  c.stop_after = 20;
  ASSERT_THAT(TrainFloorModels(c), IsOk());
  c.stop_after = 0;
  c.resume = true;
  ASSERT_THAT(TrainFloorModels(c), IsOk());
  EXPECT_EQ(ReadAll(fs::path(a.out_dir) / "weights.bin"), ReadAll(fs::path(c.out_dir) / "weights.bin"));
}

TEST(FloorTrainerTest, RejectsBadOptions) {
  FloorTrainOptions o = SmallRun("bad", 10);
  o.out_dir.clear();
  EXPECT_FALSE(TrainFloorModels(o).ok());
  o = SmallRun("bad", 10);
  o.zp_lr = -1;
  EXPECT_FALSE(TrainFloorModels(o).ok());
}

}  // namespace
}  // namespace vts::training
