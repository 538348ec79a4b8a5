// Benchmarks of the learned Floor model's inference on the default bundle (models/floor/v3, whose
// weights are v1's): Z (Density) for 100 particles, P (Propose) of 100 particles, G (Generate,
// one imagined observation encoded), Encode, and one full planning decision (Plan with 100
// queries from the first observation's belief).
#include <benchmark/benchmark.h>

#include <memory>

#include "core/agent/agent.h"
#include "core/agent/tuned_options.h"
#include "core/domain/floor_positioning.h"
#include "core/models/model_loader.h"

namespace vts::models {
namespace {

const absl::StatusOr<LoadedModel>& Bundle() {
  static const auto* loaded =
      new absl::StatusOr<LoadedModel>(LoadModel(std::string(VTS_SOURCE_DIR) + "/models/floor/v3"));
  return *loaded;
}

std::shared_ptr<const ObservationModel> Model() {
  return Bundle().ok() ? Bundle()->model : nullptr;
}

Observation SomeObservation() {
  Observation o;
  o.values = {0.42f, 0.05f, 1.58f, 0.45f};
  return o;
}

StateMatrix SomeStates(int n) {
  Rng rng(1);
  StateMatrix s;
  domain::FloorPositioning().SampleInitialStates(rng, n, s);
  return s;
}

void BM_Density100(benchmark::State& state) {
  auto model = Model();
  if (!model) return state.SkipWithError("models/floor/v3 missing");
  const Features f = *model->Encode(SomeObservation());
  const StateMatrix states = SomeStates(100);
  Eigen::VectorXf out(100);
  for (auto _ : state) {
    model->Density(f, states, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * 100);
}
BENCHMARK(BM_Density100);

void BM_Density100Resampled(benchmark::State& state) {
  // 100 particles with 25 distinct states, as after resampling a peaked belief.
  auto model = Model();
  if (!model) return state.SkipWithError("models/floor/v3 missing");
  const Features f = *model->Encode(SomeObservation());
  const StateMatrix distinct = SomeStates(25);
  StateMatrix states(100, 2);
  for (int i = 0; i < 100; ++i) states.row(i) = distinct.row(i % 25);
  Eigen::VectorXf out(100);
  for (auto _ : state) {
    model->Density(f, states, out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_Density100Resampled);

void BM_Propose100(benchmark::State& state) {
  auto model = Model();
  if (!model) return state.SkipWithError("models/floor/v3 missing");
  const Features f = *model->Encode(SomeObservation());
  Rng rng(2);
  StateMatrix out(100, 2);
  for (auto _ : state) {
    model->Propose(f, 100, rng, out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_Propose100);

void BM_Generate(benchmark::State& state) {
  auto model = Model();
  if (!model) return state.SkipWithError("models/floor/v3 missing");
  const StateMatrix states = SomeStates(1);
  Rng rng(3);
  Features out;
  for (auto _ : state) {
    model->Generate(states.row(0), rng, out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_Generate);

void BM_Generate100(benchmark::State& state) {
  // G for 100 particles, one at a time (as 100 tree expansions would call it).
  auto model = Model();
  if (!model) return state.SkipWithError("models/floor/v3 missing");
  const StateMatrix states = SomeStates(100);
  Rng rng(3);
  Features out;
  for (auto _ : state) {
    for (int i = 0; i < 100; ++i) model->Generate(states.row(i), rng, out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_Generate100);

void BM_Encode(benchmark::State& state) {
  auto model = Model();
  if (!model) return state.SkipWithError("models/floor/v3 missing");
  const Observation o = SomeObservation();
  for (auto _ : state) benchmark::DoNotOptimize(model->Encode(o));
}
BENCHMARK(BM_Encode);

// /0: the paper's options, so the start belief holds 100 states Z scores apart (the issue's
// "first decision"); /1: the bundle's agent_defaults, whose mirrored start pairs each state with
// its other-floor image, which the folded Z scores once.
void BM_PlanDecision(benchmark::State& state) {
  auto model = Model();
  if (!model) return state.SkipWithError("models/floor/v3 missing");
  auto options = state.range(0) == 0
                     ? absl::StatusOr<agent::AgentOptions>(agent::AgentOptions())
                     : agent::TunedAgentOptions(Bundle()->agent_defaults, "floor/v3");
  if (!options.ok()) return state.SkipWithError("agent_defaults");
  auto domain = std::make_shared<const domain::FloorPositioning>();
  auto agent = agent::Agent::Create(domain, model, *options);
  if (!agent.ok()) return state.SkipWithError("agent");
  (*agent)->Reset(5);
  Rng env(6);
  StateMatrix s;
  domain->SampleInitialStates(env, 1, s);
  (void)(*agent)->Observe(std::nullopt, domain->Sense(s.row(0), env));
  planner::PlannerWorkspace ws;
  for (auto _ : state) benchmark::DoNotOptimize((*agent)->Plan(StopCondition(), ws));
}
BENCHMARK(BM_PlanDecision)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace vts::models
