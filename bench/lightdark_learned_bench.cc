// File: lightdark_learned_bench.cc
// Inference cost of the learned Light-Dark model (the shipped bundle, or $VTS_LD_MODEL): Encode of
// one 32×32 image (conv encoder + Z's observation branch), Density for 100 particles, Generate (G
// imagines a feature, then Z's branch), Propose of 30 particles, and one whole planning decision
// (PFT-DPW, 100 queries, 100 particles) from a belief after one real observation, on 1 and 2
// search threads.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <memory>

#include "core/agent/agent.h"
#include "core/agent/tuned_options.h"
#include "core/domain/light_dark.h"
#include "core/models/model_loader.h"

namespace vts::models {
namespace {

// The bundle ($VTS_LD_MODEL or the shipped v3) and the agent options it carries.
const LoadedModel& Loaded() {
  static const LoadedModel loaded = [] {
    const char* env = std::getenv("VTS_LD_MODEL");
    const std::string dir = env ? env : std::string(VTS_SOURCE_DIR) + "/models/lightdark/v3";
    auto m = LoadModel(dir, "lightdark");
    if (!m.ok()) {
      std::fprintf(stderr, "cannot load %s: %s\n", dir.c_str(), m.status().ToString().c_str());
      std::abort();
    }
    return *m;
  }();
  return loaded;
}

std::shared_ptr<const ObservationModel> Model() { return Loaded().model; }

Observation DarkImage(Rng& rng) {
  const domain::LightDark domain;
  return domain.Sense(Eigen::RowVector3f(3.0f, 0.5f, 0.0f), rng);
}

void BM_Encode(benchmark::State& state) {
  Rng rng(1);
  const Observation o = DarkImage(rng);
  for (auto _ : state) benchmark::DoNotOptimize(Model()->Encode(o));
}
BENCHMARK(BM_Encode)->Unit(benchmark::kMicrosecond);

void BM_Density100(benchmark::State& state) {
  Rng rng(1);
  const domain::LightDark domain;
  const Features f = *Model()->Encode(DarkImage(rng));
  StateMatrix s;
  domain.SampleFreeStates(rng, 100, s);
  Eigen::VectorXf out;
  for (auto _ : state) {
    Model()->Density(f, s, out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_Density100)->Unit(benchmark::kMicrosecond);

void BM_Generate(benchmark::State& state) {
  Rng rng(1);
  Features out;
  const Eigen::RowVector3f s(3.0f, 0.5f, 0.0f);
  for (auto _ : state) {
    Model()->Generate(s, rng, out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_Generate)->Unit(benchmark::kMicrosecond);

void BM_Propose30(benchmark::State& state) {
  Rng rng(1);
  const Features f = *Model()->Encode(DarkImage(rng));
  StateMatrix out;
  for (auto _ : state) {
    Model()->Propose(f, 30, rng, out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_Propose30)->Unit(benchmark::kMicrosecond);

void BM_PlanningDecision(benchmark::State& state) {
  auto domain = std::make_shared<const domain::LightDark>();
  auto options = agent::TunedAgentOptions(Loaded().agent_defaults, "lightdark bench");
  if (!options.ok()) std::abort();
  options->planner.threads = static_cast<int>(state.range(0));
  auto agent = agent::Agent::Create(domain, Model(), *options);
  if (!agent.ok()) std::abort();
  Rng rng(1);
  (*agent)->Reset(1);
  if (!(*agent)->Observe(std::nullopt, DarkImage(rng)).ok()) std::abort();
  planner::PlannerWorkspace ws;
  for (auto _ : state) {
    auto r = (*agent)->Plan(StopCondition::Queries(100), ws);
    benchmark::DoNotOptimize(r);
  }
}
// Arg: search threads. Wall time, since a second thread shortens the decision, not its CPU time.
BENCHMARK(BM_PlanningDecision)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace vts::models
