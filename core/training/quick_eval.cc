#include "core/training/quick_eval.h"

#include <algorithm>
#include <thread>
#include <vector>

#include "core/agent/agent.h"
#include "core/agent/tuned_options.h"
#include "core/domain/floor_positioning.h"
#include "core/eval/episode_runner.h"
#include "core/eval/local_controller.h"
#include "core/util/status_macros.h"

namespace vts::training {
namespace {

absl::StatusOr<eval::EpisodeResult> RunOne(
    const std::shared_ptr<const domain::Domain>& domain,
    const std::shared_ptr<const models::ObservationModel>& model, const QuickEvalOptions& o,
    int index) {
  VTS_ASSIGN_OR_RETURN(agent::AgentOptions options,
                       agent::TunedAgentOptions(o.agent_defaults, "the model's agent_defaults"));
  options.filter.likelihood_rule = o.rule;
  options.planner.likelihood_rule = o.rule;
  options.planner.max_queries = o.max_queries;
  VTS_ASSIGN_OR_RETURN(std::unique_ptr<agent::Agent> agent,
                       agent::Agent::Create(domain, model, options));
  eval::LocalController controller(std::move(agent));
  // The trainer's episode seeds (older than core/eval's SeedsForEpisode; kept so that a bundle's
  // evaluation reads as it always did).
  const uint64_t seed = o.seed * 1000003ull + static_cast<uint64_t>(index);
  return eval::RunEpisode(*domain, controller, eval::EpisodeSeeds{seed ^ 0xe1e1e1ull, seed}, index);
}

}  // namespace

absl::StatusOr<eval::Summary> RunQuickEval(std::shared_ptr<const models::ObservationModel> model,
                                           const QuickEvalOptions& o) {
  const std::shared_ptr<const domain::Domain> domain =
      o.domain != nullptr ? o.domain : std::make_shared<const domain::FloorPositioning>();
  std::vector<absl::StatusOr<eval::EpisodeResult>> episodes(o.episodes);
  std::vector<std::thread> workers;
  const int threads = std::max(1, std::min(o.threads, o.episodes));
  for (int w = 0; w < threads; ++w) {
    workers.emplace_back([&, w] {
      for (int e = w; e < o.episodes; e += threads) episodes[e] = RunOne(domain, model, o, e);
    });
  }
  for (std::thread& t : workers) t.join();
  std::vector<eval::EpisodeResult> results;
  for (absl::StatusOr<eval::EpisodeResult>& episode : episodes) {
    if (!episode.ok()) return episode.status();
    results.push_back(std::move(*episode));
  }
  return eval::Summarize(results);
}

}  // namespace vts::training
