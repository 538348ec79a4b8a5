// File: episode_runner.h
// RunEpisode: one evaluation episode — an Environment emits observations and rewards, a Controller
// decides — with the paper's measurements (success, environment reward, steps, planning time,
// particle distance). Episode seeds derive from (seed, episode index) alone, so vts-eval and the
// remote vts-client play identical worlds for the same --seed.
#pragma once

#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "core/domain/domain.h"
#include "core/eval/controller.h"

namespace vts::eval {

struct EpisodeSeeds {
  uint64_t environment = 0;
  uint64_t agent = 0;
};
EpisodeSeeds SeedsForEpisode(uint64_t seed, int episode);

// What a picture of the episode needs: per decision t the true state, the belief, the observation,
// the plan (the action and the root actions' values) and the environment's reward for the move.
struct EpisodeTrace {
  std::vector<Eigen::RowVectorXf> true_states;  // one per decision, plus the state at the end
  std::vector<ParticleSet> beliefs;             // after the measurement update of step t
  std::vector<Observation> observations;
  std::vector<planner::PlanResult> plans;
  std::vector<double> rewards;                  // environment reward of step t's move
  bool reached_goal = false;
};

struct EpisodeResult {
  int episode = 0;
  bool success = false;
  double reward = 0.0;
  int steps = 0;
  int trap_entries = 0;
  std::vector<double> plan_ms;    // one per decision
  double particle_dist_mean = 0.0;
  std::vector<int> actions;
};

// `trace` may be null; when set, beliefs are fetched from the controller every step.
absl::StatusOr<EpisodeResult> RunEpisode(const domain::Domain& domain, Controller& controller,
                                         uint64_t seed, int episode, EpisodeTrace* trace = nullptr);
// The same with the seeds given (the trainer's quick evaluation derives its own).
absl::StatusOr<EpisodeResult> RunEpisode(const domain::Domain& domain, Controller& controller,
                                         EpisodeSeeds seeds, int episode,
                                         EpisodeTrace* trace = nullptr);

}  // namespace vts::eval
