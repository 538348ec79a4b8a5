// File: lightdark_bench.cc
// How long one Light-Dark observation takes: the renderer alone (default 96² supersampled → 32²,
// and the cheaper 64² → 32²), and the full sensor with salt-and-pepper noise. Training draws images
// on the fly, so this is on its critical path. Poses sweep the hallway so caches do not flatter it.
#include <benchmark/benchmark.h>

#include <vector>

#include "core/domain/hallway_renderer.h"
#include "core/domain/light_dark.h"

namespace vts::domain {
namespace {

void BM_RenderHallway(benchmark::State& state) {
  HallwayRendererOptions options;
  options.supersample = static_cast<int>(state.range(0));
  const HallwayRenderer renderer(options);
  std::vector<uint8_t> image(32 * 32 * 3);
  int k = 0;
  for (auto _ : state) {
    const float x = 0.1f + 0.0083f * (k % 1000), y = 0.3f + 0.0011f * (k % 1000);
    renderer.Render(x, y, 0.7853982f * (k % 8), image.data());
    benchmark::DoNotOptimize(image.data());
    ++k;
  }
}
BENCHMARK(BM_RenderHallway)->Arg(3)->Arg(2)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_SenseDark(benchmark::State& state) {
  const LightDark domain;
  Rng rng(1);
  int k = 0;
  for (auto _ : state) {
    const Eigen::RowVector3f s(0.1f + 0.0083f * (k % 1000), 0.5f, 0.7853982f * (k % 8));
    Observation o = domain.Sense(s, rng);
    benchmark::DoNotOptimize(o.pixels.data());
    ++k;
  }
}
BENCHMARK(BM_SenseDark)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace vts::domain
