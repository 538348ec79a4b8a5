// vts-eval: runs N evaluation episodes in-process (the paper's protocol, docs/method.md §8) and
// prints a paper-style table; --json writes the full report, --render writes pictures.
//
//   vts-eval --domain floor --model_dir oracle --planner vts --episodes 1000 --seed 1 --json o.json
#include <atomic>
#include <iostream>
#include <mutex>
#include <optional>
#include <thread>

#include "absl/flags/flag.h"
#include "absl/strings/str_cat.h"
#include "core/agent/tuned_options.h"
#include "core/domain/domain_factory.h"
#include "core/domain/light_dark.h"
#include "core/eval/local_controller.h"
#include "core/eval/render.h"
#include "core/eval/report.h"
#include "core/models/model_loader.h"
#include "core/models/world_analytic_model.h"
#include "core/util/command_line.h"
#include "core/util/progress_bar.h"
#include "core/util/status_macros.h"

ABSL_FLAG(std::string, domain, "floor",
          "built-in domain: floor, lightdark or lightdark-occlusion (a world bundle or --world "
          "brings its own)");
ABSL_FLAG(std::string, model_dir, "oracle",
          "a model bundle folder (models/<domain>/<version>; a world bundle plans in the world it "
          "carries), 'oracle' for a built-in domain's analytic model, or 'analytic' with --world");
ABSL_FLAG(std::string, world, "",
          "a vts.world/v1 file (docs/worlds.md) to plan in with --model_dir analytic");
ABSL_FLAG(std::string, planner, "vts", "vts (PFT-DPW) or greedy (certainty-equivalent baseline)");
ABSL_FLAG(int, episodes, 100, "number of episodes");
ABSL_FLAG(int, first_episode, 0,
          "index of the first episode (seeds derive from the index: --first_episode 35 --episodes 1 "
          "--render DIR replays episode 35 of a longer run)");
ABSL_FLAG(uint64_t, seed, 1, "evaluation seed; episode seeds derive from it");
// Unset, these take the model's tuned values (its bundle's agent_defaults,
// core/agent/tuned_options.h).
ABSL_FLAG(std::optional<int>, min_proposals, std::nullopt,
          "filter: particles drawn from P(o) at every resampling, at least "
          "(default: the bundle's agent_defaults, 3 for lightdark/v3, else 0)");
ABSL_FLAG(std::optional<double>, max_backup, std::nullopt,
          "planner: weight of the best action value in backups, 0 = the Monte Carlo mean "
          "(default: the bundle's agent_defaults, 0.75 for lightdark/v3, 1 for lightdark/v4, else 0)");
ABSL_FLAG(std::optional<bool>, reward_ordered_widening, std::nullopt,
          "planner: action widening tries the untried actions of best expected immediate reward "
          "first (default: the bundle's agent_defaults, true for lightdark/v4, else false)");
ABSL_FLAG(std::optional<int>, hold_goal_particles, std::nullopt,
          "filter: 1 holds particles whose move reaches the goal, 0 drops them (default: the "
          "bundle's agent_defaults, 1 for floor/v2 and v3, else 0)");
ABSL_FLAG(std::optional<bool>, mirrored_start, std::nullopt,
          "filter: half the start particles mirror the other half (default: the bundle's "
          "agent_defaults, true for floor/v3, else false)");
ABSL_FLAG(std::optional<double>, reseed_below, std::nullopt,
          "filter: re-seed the belief from P(o) when Z's best score among its particles is below "
          "this (default: the bundle's agent_defaults, -2.5 for floor/v3, else never)");
ABSL_FLAG(std::optional<double>, roughening, std::nullopt,
          "filter: std. dev. of the jitter on resampled particles, state units (default: the "
          "bundle's agent_defaults, 0.05 for lightdark/v4, else 0)");
ABSL_FLAG(std::optional<double>, exploration, std::nullopt,
          "planner: UCB exploration constant c (default: the bundle's agent_defaults, else 10)");
ABSL_FLAG(int, queries, 100, "PFT-DPW simulations per decision");
ABSL_FLAG(double, time_budget_ms, 0, "per-decision time budget in ms (0: queries only)");
ABSL_FLAG(std::string, likelihood, "ratio", "likelihood rule: ratio, reference or probability");
ABSL_FLAG(int, jobs, 1, "episodes run in parallel (plan times are per core only with 1)");
ABSL_FLAG(int, threads, 1,
          "search threads per decision (root-parallel trees, docs/parallel-search.md); decisions "
          "depend on it, and --jobs x --threads should not exceed the cores");
ABSL_FLAG(std::string, json, "", "write the JSON report here");
ABSL_FLAG(std::string, render, "", "write PNG pictures of the first --render_episodes episodes here");
ABSL_FLAG(int, render_episodes, 1, "episodes to render with --render");
ABSL_FLAG(bool, spurious_traps, false,
          "Light-Dark: two extra 0.5x0.5 traps per episode, told to the planner "
          "(docs/method.md §3)");

namespace {

// A tuned option the command line overrides only when its flag is given.
template <typename T>
void OverrideIfSet(const absl::Flag<std::optional<T>>& flag, T& option) {
  if (const std::optional<T> value = absl::GetFlag(flag)) option = *value;
}

absl::Status Run() {
  using namespace vts;
  std::string domain_name = absl::GetFlag(FLAGS_domain);
  const std::string model_flag = absl::GetFlag(FLAGS_model_dir);
  const std::string world_flag = absl::GetFlag(FLAGS_world);
  models::LoadedModel loaded;
  if (!world_flag.empty()) {
    if (model_flag != "analytic") {
      return absl::InvalidArgumentError(
          "--world goes with --model_dir analytic (a trained world bundle carries its world)");
    }
    VTS_ASSIGN_OR_RETURN(domain::WorldSpec spec, domain::LoadWorldFile(world_flag));
    auto world = std::make_shared<const domain::WorldSpec>(std::move(spec));
    loaded.world = world;
    loaded.model = std::make_shared<models::WorldAnalyticModel>(world, world->name + "/analytic");
    domain_name = world->name;
  } else if (model_flag == "analytic") {
    return absl::InvalidArgumentError("--model_dir analytic needs --world FILE");
  } else if (model_flag != "oracle") {
    VTS_ASSIGN_OR_RETURN(const std::string bundle_domain, models::BundleDomain(model_flag));
    if (!domain::IsReservedWorldName(bundle_domain)) {  // a world bundle: its world's domain
      domain_name = bundle_domain;
      VTS_ASSIGN_OR_RETURN(loaded, models::LoadModel(model_flag, domain_name));
    }
  }
  VTS_ASSIGN_OR_RETURN(std::shared_ptr<const domain::Domain> domain,
                       domain::MakeDomain(domain_name, {}, loaded.world));
  if (loaded.model == nullptr) {
    // A built-in domain's model is checked against its spec's name ("lightdark" for both
    // Light-Dark variants).
    VTS_ASSIGN_OR_RETURN(loaded, models::LoadModel(model_flag, domain->spec().name));
  }
  std::shared_ptr<const models::ObservationModel> model = loaded.model;

  VTS_ASSIGN_OR_RETURN(agent::AgentOptions options,
                       agent::TunedAgentOptions(loaded.agent_defaults, model_flag));
  const std::string planner_name = absl::GetFlag(FLAGS_planner);
  if (planner_name == "greedy") {
    options.planner_kind = agent::PlannerKind::kGreedy;
  } else if (planner_name != "vts") {
    return absl::InvalidArgumentError(absl::StrCat("--planner must be vts or greedy, not '",
                                                   planner_name, "'"));
  }
  auto rule = belief::ParseLikelihoodRule(absl::GetFlag(FLAGS_likelihood));
  if (!rule.ok()) return rule.status();
  options.filter.likelihood_rule = options.planner.likelihood_rule = *rule;
  options.planner.max_queries = absl::GetFlag(FLAGS_queries);
  OverrideIfSet(FLAGS_min_proposals, options.filter.min_proposals);
  OverrideIfSet(FLAGS_max_backup, options.planner.max_backup);
  OverrideIfSet(FLAGS_exploration, options.planner.exploration);
  OverrideIfSet(FLAGS_reward_ordered_widening, options.planner.reward_ordered_widening);
  OverrideIfSet(FLAGS_roughening, options.filter.roughening);
  OverrideIfSet(FLAGS_hold_goal_particles, options.filter.hold_goal_particles);
  OverrideIfSet(FLAGS_mirrored_start, options.filter.mirrored_start);
  OverrideIfSet(FLAGS_reseed_below, options.filter.reseed_below);
  options.planner.time_budget =
      std::chrono::microseconds(static_cast<int64_t>(absl::GetFlag(FLAGS_time_budget_ms) * 1000));
  options.planner.threads = absl::GetFlag(FLAGS_threads);

  const int episodes = absl::GetFlag(FLAGS_episodes);
  const uint64_t seed = absl::GetFlag(FLAGS_seed);
  const int jobs = std::max(1, std::min(absl::GetFlag(FLAGS_jobs), episodes));
  const std::string render_dir = absl::GetFlag(FLAGS_render);
  const int render_episodes = render_dir.empty() ? 0 : absl::GetFlag(FLAGS_render_episodes);
  if (episodes < 1) return absl::InvalidArgumentError("--episodes must be at least 1");
  const int first = absl::GetFlag(FLAGS_first_episode);
  if (first < 0) return absl::InvalidArgumentError("--first_episode must be at least 0");

  std::vector<eval::EpisodeResult> results(episodes);
  std::atomic<int> next{0}, done{0};
  std::mutex mutex;
  absl::Status first_error;
  ProgressBar progress("eval", episodes);
  const bool spurious_traps = absl::GetFlag(FLAGS_spurious_traps);
  if (spurious_traps && domain->spec().name != "lightdark") {
    return absl::InvalidArgumentError("--spurious_traps applies to the Light-Dark domains only");
  }
  // The domain an episode is played in: with spurious traps, redrawn from the episode's seed.
  auto episode_domain = [&](int e) -> absl::StatusOr<std::shared_ptr<const domain::Domain>> {
    if (!spurious_traps) return domain;
    Rng rng(eval::SeedsForEpisode(seed, e).environment ^ 0x7472617073ull);
    domain::TaskOverrides overrides;
    for (const domain::Rect& r : domain::LightDarkTask::SampleSpuriousTraps(rng)) {
      overrides.extra_traps.push_back(
          domain::Region{r.x, r.y, 0.0f, r.width, r.height});
    }
    VTS_ASSIGN_OR_RETURN(auto made, domain::MakeDomain(domain_name, overrides, loaded.world));
    return std::shared_ptr<const domain::Domain>(std::move(made));
  };
  auto run_episode = [&](int slot) -> absl::Status {
    const int e = first + slot;
    VTS_ASSIGN_OR_RETURN(std::shared_ptr<const domain::Domain> world, episode_domain(e));
    VTS_ASSIGN_OR_RETURN(std::unique_ptr<agent::Agent> agent,
                         agent::Agent::Create(world, model, options));
    eval::LocalController controller(std::move(agent));
    eval::EpisodeTrace trace;
    const bool render = slot < render_episodes;
    VTS_ASSIGN_OR_RETURN(results[slot],
                         eval::RunEpisode(*world, controller, seed, e, render ? &trace : nullptr));
    return render ? eval::RenderEpisode(*world, trace, e, render_dir) : absl::OkStatus();
  };
  auto worker = [&] {
    for (int e = next++; e < episodes; e = next++) {
      const absl::Status status = run_episode(e);
      std::lock_guard<std::mutex> lock(mutex);
      first_error.Update(status);
      progress.Update(++done);
    }
  };
  std::vector<std::thread> threads;
  for (int j = 0; j < jobs; ++j) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  progress.Finish();
  if (!first_error.ok()) return first_error;

  const eval::Summary summary = eval::Summarize(results);
  const std::string label = absl::StrCat(domain_name, " ", planner_name, "/", model->specs().name);
  std::cout << eval::FormatTable(label, summary);
  const std::string json_path = absl::GetFlag(FLAGS_json);
  if (!json_path.empty()) {
    nlohmann::json config = {{"domain", domain_name},
                             {"model", absl::GetFlag(FLAGS_model_dir)},
                             {"world", world_flag},
                             {"planner", planner_name},
                             {"seed", seed},
                             {"first_episode", first},
                             {"queries", options.planner.max_queries},
                             {"time_budget_ms", absl::GetFlag(FLAGS_time_budget_ms)},
                             {"likelihood", absl::GetFlag(FLAGS_likelihood)},
                             {"max_backup", options.planner.max_backup},
                             {"exploration", options.planner.exploration},
                             {"min_proposals", options.filter.min_proposals},
                             {"reward_ordered_widening", options.planner.reward_ordered_widening},
                             {"roughening", options.filter.roughening},
                             {"hold_goal_particles", options.filter.hold_goal_particles},
                             {"mirrored_start", options.filter.mirrored_start},
                             {"reseed_below", options.filter.reseed_below},
                             {"jobs", jobs},
                             {"threads", options.planner.threads},
                             {"runner", "vts-eval"}};
    return eval::WriteJson(json_path, eval::ToJson(summary, results, config));
  }
  return absl::OkStatus();
}

}  // namespace

int main(int argc, char** argv) {
  return vts::RunMain("vts-eval", argc, argv,
                      "Evaluates a VTS planner in-process over N episodes.", Run);
}
