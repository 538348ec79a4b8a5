// File: quick_eval.h
// RunQuickEval: seeded Floor Positioning episodes with the real Agent (filter + PFT-DPW) on a given
// observation model, for judging a trained bundle from the trainer, the tests and benchmarks
// without the full evaluation tool (core/eval). Episode e uses seed (seed, e) for the environment
// and the agent, so results are reproducible and independent of the thread split. Torch-free.
#pragma once

#include <cstdint>
#include <memory>

#include "absl/status/statusor.h"
#include "core/belief/likelihood_rule.h"
#include "core/models/observation_model.h"

namespace vts::training {

struct QuickEvalOptions {
  int episodes = 50;
  uint64_t seed = 1;
  belief::LikelihoodRule rule = belief::LikelihoodRule::kDensityRatio;
  int max_queries = 100;
  int threads = 1;  // episodes run in parallel on this many threads (timings then overlap)
};

struct QuickEvalResult {
  int episodes = 0, successes = 0;
  double success_rate = 0;
  double mean_steps_success = 0;    // over successful episodes
  double mean_reward = 0;           // environment reward, over all episodes
  double mean_decision_ms = 0;      // Plan + Observe (filter) per step
  double p50_decision_ms = 0;
  double mean_particle_distance = 0;  // ‖mean belief − true state‖ per step
};

absl::StatusOr<QuickEvalResult> RunQuickEval(std::shared_ptr<const models::ObservationModel> model,
                                             const QuickEvalOptions& options);

}  // namespace vts::training
