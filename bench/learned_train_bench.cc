// Benchmark of one Floor training step (P step + Z step + G step, the spec's sizes, batch 64,
// K = 16), measured through TrainFloorModels on a short run so that it times exactly the trainer's
// loop, batch sampling included. Reported per step.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "core/training/floor_trainer.h"

namespace vts::training {
namespace {

void BM_TrainStep(benchmark::State& state) {
  FloorTrainOptions o;
  o.loop.out_dir = (std::filesystem::temp_directory_path() / "vts_train_bench").string();
  o.zp_steps = o.g_steps = 20;
  o.loop.progress = false;
  o.loop.checkpoint_every = 0;
  o.loop.threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    auto r = TrainFloorModels(o);
    if (!r.ok()) return state.SkipWithError(std::string(r.status().message()).c_str());
    state.SetIterationTime(r->wall_seconds / o.zp_steps);
  }
  std::filesystem::remove_all(o.loop.out_dir);
}
BENCHMARK(BM_TrainStep)->Arg(1)->Arg(2)->UseManualTime()->Iterations(2)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace vts::training
