// Benchmarks of the core engine with the oracle Floor Positioning model: one planning decision
// (100 queries × 100 particles), raw simulation throughput, and one real-step filter update.
//   build/bin/vts-bench-core --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "core/belief/particle_filter.h"
#include "core/domain/floor_positioning.h"
#include "core/domain/world.h"
#include "core/domain/world_spec.h"
#include "core/models/floor_oracle_model.h"
#include "core/planner/pft_dpw.h"

namespace vts {
namespace {

struct Fixture {
  domain::FloorPositioning floor;
  models::FloorOracleModel oracle;
  ParticleSet root;
  Features observation;

  Fixture() {
    Rng rng(1);
    floor.SampleInitialStates(rng, 100, root.states);
    root.weights.setConstant(100, 0.01f);
    const Observation o = floor.Sense(Eigen::RowVector2f(1.0f, 0.3f), rng);
    observation = Eigen::Map<const Eigen::VectorXf>(o.values.data(), 4);
  }
};

void BM_PlanDecision(benchmark::State& state) {
  Fixture f;
  planner::PlannerOptions options;
  options.max_queries = static_cast<int>(state.range(0));
  planner::PftDpwPlanner planner(f.floor, f.oracle, options);
  planner::PlannerWorkspace ws;
  Rng rng(2);
  int64_t nodes = 0;
  for (auto _ : state) {
    auto result = planner.Plan(f.root, rng, StopCondition(), ws);
    benchmark::DoNotOptimize(result->action);
    nodes += result->belief_nodes;
  }
  state.counters["belief_nodes"] = benchmark::Counter(static_cast<double>(nodes),
                                                      benchmark::Counter::kAvgIterations);
  // One query is one simulation from the root.
  state.counters["simulations_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations() * state.range(0)), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PlanDecision)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);

void BM_FilterUpdate(benchmark::State& state) {
  Fixture f;
  belief::ParticleFilter filter(f.floor, f.oracle, belief::FilterOptions{});
  Rng rng(3);
  const belief::ParticleBelief start = filter.Initialize(rng);
  const bool resample = state.range(0) != 0;
  for (auto _ : state) {
    belief::ParticleBelief b = start;
    b.step = resample ? 0 : 1;
    filter.ResampleIfDue(f.observation, rng, b);
    filter.Predict(0, rng, b);
    filter.Reweight(f.observation, b);
    benchmark::DoNotOptimize(b.particles.weights.data());
  }
}
// Arg 1: a resampling step (with 30 oracle proposals); arg 0: move and reweight only.
BENCHMARK(BM_FilterUpdate)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// Transition of 100 particles by one action, per particle: Floor's closed-form walls beside a
// world file's (worlds/two_rooms.json: two walls, motion noise, the solid's union test).
void TransitionPerParticle(benchmark::State& state, const domain::Domain& domain) {
  Rng rng(4);
  StateMatrix in, out;
  domain.SampleInitialStates(rng, 100, in);
  domain::TransitionOutcome outcome;
  int action = 0;
  for (auto _ : state) {
    domain.Transition(in, action, rng, out, outcome);
    benchmark::DoNotOptimize(out.data());
    action = (action + 1) % domain.spec().num_actions;
  }
  state.SetItemsProcessed(state.iterations() * 100);
}

void BM_TransitionFloor(benchmark::State& state) {
  TransitionPerParticle(state, domain::FloorPositioning());
}
BENCHMARK(BM_TransitionFloor);

void BM_TransitionWorldTwoRooms(benchmark::State& state) {
  absl::StatusOr<domain::WorldSpec> spec = domain::LoadWorldFile(VTS_SOURCE_DIR "/worlds/two_rooms.json");
  if (!spec.ok()) {
    state.SkipWithError(std::string(spec.status().message()).c_str());
    return;
  }
  auto world = domain::World::Create(std::make_shared<const domain::WorldSpec>(*std::move(spec)));
  if (!world.ok()) {
    state.SkipWithError(std::string(world.status().message()).c_str());
    return;
  }
  TransitionPerParticle(state, **world);
}
BENCHMARK(BM_TransitionWorldTwoRooms);

void BM_OracleDensity100(benchmark::State& state) {
  Fixture f;
  Eigen::VectorXf out;
  for (auto _ : state) {
    f.oracle.Density(f.observation, f.root.states, out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_OracleDensity100);

}  // namespace
}  // namespace vts
