#include "core/eval/episode_runner.h"

#include "core/eval/environment.h"
#include "core/util/status_macros.h"

namespace vts::eval {
namespace {

uint64_t Mix(uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace

EpisodeSeeds SeedsForEpisode(uint64_t seed, int episode) {
  const uint64_t base = Mix(Mix(seed) + static_cast<uint64_t>(episode));
  return {Mix(base ^ 0x656e76ull), Mix(base ^ 0x6167656e74ull)};
}

absl::StatusOr<EpisodeResult> RunEpisode(const domain::Domain& domain, Controller& controller,
                                         uint64_t seed, int episode, EpisodeTrace* trace) {
  return RunEpisode(domain, controller, SeedsForEpisode(seed, episode), episode, trace);
}

absl::StatusOr<EpisodeResult> RunEpisode(const domain::Domain& domain, Controller& controller,
                                         EpisodeSeeds seeds, int episode, EpisodeTrace* trace) {
  Environment env(domain);
  Observation observation = env.Reset(seeds.environment);
  VTS_RETURN_IF_ERROR(controller.Reset(seeds.agent));

  EpisodeResult result;
  result.episode = episode;
  double distance_sum = 0.0;
  std::optional<int> executed;
  while (true) {
    VTS_ASSIGN_OR_RETURN(Decision decision, controller.Decide(executed, observation));
    result.plan_ms.push_back(decision.plan_ms);
    distance_sum += domain.BeliefError(decision.belief_mean, env.state());
    if (trace != nullptr) {
      trace->true_states.push_back(env.state());
      VTS_ASSIGN_OR_RETURN(ParticleSet belief, controller.Belief());
      trace->beliefs.push_back(std::move(belief));
      trace->observations.push_back(observation);
      trace->plans.push_back(decision.plan);
    }
    EnvironmentStep step = env.Step(decision.action);
    if (trace != nullptr) trace->rewards.push_back(step.reward);
    result.actions.push_back(decision.action);
    result.reward += step.reward;
    result.trap_entries += step.trap_entries;
    if (step.done) {
      result.success = step.reached_goal;
      if (trace != nullptr) {
        trace->true_states.push_back(env.state());
        trace->reached_goal = step.reached_goal;
      }
      break;
    }
    executed = decision.action;
    observation = std::move(step.observation);
  }
  result.steps = env.steps();
  result.particle_dist_mean = distance_sum / static_cast<double>(result.plan_ms.size());
  return result;
}

}  // namespace vts::eval
