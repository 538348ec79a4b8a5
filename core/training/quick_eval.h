// File: quick_eval.h
// RunQuickEval: seeded Floor Positioning episodes (or a given domain's: a world file's) with the
// real Agent (filter + PFT-DPW) on a given observation model, for judging a trained bundle from
// the trainer, the tests and benchmarks. The
// episodes are core/eval's (RunEpisode with a LocalController, summarized by Summarize); only
// their seeds are the trainer's own: episode e uses (seed, e), so results are reproducible and
// independent of the thread split. Torch-free.
#pragma once

#include <cstdint>
#include <memory>

#include <nlohmann/json.hpp>

#include "absl/status/statusor.h"
#include "core/belief/likelihood_rule.h"
#include "core/domain/domain.h"
#include "core/eval/report.h"
#include "core/models/observation_model.h"

namespace vts::training {

struct QuickEvalOptions {
  int episodes = 50;
  uint64_t seed = 1;
  belief::LikelihoodRule rule = belief::LikelihoodRule::kDensityRatio;
  int max_queries = 100;
  int threads = 1;  // episodes run in parallel on this many threads (timings then overlap)
  // The domain the episodes are played in; null: Floor Positioning.
  std::shared_ptr<const domain::Domain> domain;
  // The model's bundle's agent_defaults (core/agent/tuned_options.h), under the rule and queries
  // above; null: the paper's options (what Floor's evaluations have always used).
  nlohmann::json agent_defaults;
};

absl::StatusOr<eval::Summary> RunQuickEval(std::shared_ptr<const models::ObservationModel> model,
                                           const QuickEvalOptions& options);

}  // namespace vts::training
