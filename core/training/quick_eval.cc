#include "core/training/quick_eval.h"

#include <algorithm>
#include <chrono>
#include <mutex>
#include <thread>
#include <vector>

#include "core/agent/agent.h"
#include "core/domain/floor_positioning.h"

namespace vts::training {
namespace {

using Clock = std::chrono::steady_clock;

struct Episode {
  bool success = false;
  int steps = 0;
  double reward = 0;
  double distance_sum = 0;
  std::vector<double> decision_ms;
  absl::Status status;
};

Episode RunEpisode(const std::shared_ptr<const domain::Domain>& domain,
                   const std::shared_ptr<const models::ObservationModel>& model,
                   const QuickEvalOptions& o, int index) {
  Episode ep;
  // The paper's options: a Floor bundle carries no agent_defaults (core/agent/tuned_options.h).
  agent::AgentOptions options;
  options.filter.likelihood_rule = o.rule;
  options.planner.likelihood_rule = o.rule;
  options.planner.max_queries = o.max_queries;
  auto agent = agent::Agent::Create(domain, model, options);
  if (!agent.ok()) {
    ep.status = agent.status();
    return ep;
  }
  const uint64_t seed = o.seed * 1000003ull + static_cast<uint64_t>(index);
  Rng env_rng(seed ^ 0xe1e1e1ull);
  (*agent)->Reset(seed);
  StateMatrix start;
  domain->SampleInitialStates(env_rng, 1, start);
  Eigen::RowVectorXf state = start.row(0);
  planner::PlannerWorkspace ws;
  ep.status = (*agent)->Observe(std::nullopt, domain->Sense(state, env_rng));
  for (int t = 0; ep.status.ok() && t < domain->spec().max_steps; ++t) {
    const auto t0 = Clock::now();
    auto plan = (*agent)->Plan(StopCondition(), ws);
    if (!plan.ok()) {
      ep.status = plan.status();
      break;
    }
    const domain::EnvStep step = domain->Step(state, plan->action);
    ep.reward += step.reward;
    ep.steps = t + 1;
    if (step.reached_goal) {
      ep.success = true;
      ep.decision_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
      break;
    }
    ep.status = (*agent)->Observe(plan->action, domain->Sense(state, env_rng));
    ep.decision_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    ep.distance_sum += domain->BeliefError((*agent)->belief().particles.Mean(), state);
  }
  return ep;
}

}  // namespace

absl::StatusOr<QuickEvalResult> RunQuickEval(std::shared_ptr<const models::ObservationModel> model,
                                             const QuickEvalOptions& o) {
  auto domain = std::make_shared<const domain::FloorPositioning>();
  std::vector<Episode> episodes(o.episodes);
  std::vector<std::thread> workers;
  const int threads = std::max(1, std::min(o.threads, o.episodes));
  for (int w = 0; w < threads; ++w) {
    workers.emplace_back([&, w] {
      for (int e = w; e < o.episodes; e += threads) episodes[e] = RunEpisode(domain, model, o, e);
    });
  }
  for (std::thread& t : workers) t.join();
  QuickEvalResult r;
  r.episodes = o.episodes;
  std::vector<double> times;
  double steps_success = 0, distance = 0;
  int distance_steps = 0;
  for (const Episode& ep : episodes) {
    if (!ep.status.ok()) return ep.status;
    r.successes += ep.success ? 1 : 0;
    if (ep.success) steps_success += ep.steps;
    r.mean_reward += ep.reward;
    distance += ep.distance_sum;
    distance_steps += static_cast<int>(ep.decision_ms.size()) - (ep.success ? 1 : 0);
    times.insert(times.end(), ep.decision_ms.begin(), ep.decision_ms.end());
  }
  if (o.episodes > 0) {
    r.success_rate = static_cast<double>(r.successes) / o.episodes;
    r.mean_reward /= o.episodes;
  }
  if (r.successes > 0) r.mean_steps_success = steps_success / r.successes;
  if (distance_steps > 0) r.mean_particle_distance = distance / distance_steps;
  if (!times.empty()) {
    double sum = 0;
    for (double t : times) sum += t;
    r.mean_decision_ms = sum / static_cast<double>(times.size());
    std::nth_element(times.begin(), times.begin() + times.size() / 2, times.end());
    r.p50_decision_ms = times[times.size() / 2];
  }
  return r;
}

}  // namespace vts::training
