// File: planner_options.h
// PlannerOptions: the PFT-DPW parameters, with the paper's values as defaults
// (docs/method.md §7), and Validate() against the limits a service accepts.
#pragma once

#include <chrono>
#include <cstdint>

#include "absl/status/status.h"
#include "core/belief/likelihood_rule.h"

namespace vts::planner {

struct PlannerOptions {
  int max_queries = 100;                            // simulations per decision
  std::chrono::microseconds time_budget{0};         // 0: no time limit (queries only)
  double exploration = 10.0;                        // UCB constant c
  double action_widening_k = 3.0;                   // k_a
  double action_widening_alpha = 0.25;              // α_a
  double observation_widening_k = 4.0;              // k_o
  double observation_widening_alpha = 0.25;         // α_o
  int particles_per_node = 100;
  int max_depth = 10;
  // What a belief node passes up to its parent's Q: (1 − w)·the sampled return + w·its best
  // action value. 0 is the spec's Monte Carlo mean; next to a trap it lets random widening drag
  // the value of approaching below waiting, so lightdark/v3's manifest sets 0.75 and v4's 1
  // (TunedAgentOptions).
  double max_backup = 0.0;
  // Action widening draws among the untried actions with the best expected immediate reward
  // under the node's belief (ties uniform) instead of among all untried ones. Off is the spec's
  // uniform draw. Beside a trap the uniform draw tries the moves into it at a node's first visits,
  // and those returns stay in its parent's mean: the search then preferred waiting beside a trap
  // to walking past it (docs/lightdark-learned.md, lightdark/v4).
  bool reward_ordered_widening = false;
  belief::LikelihoodRule likelihood_rule = belief::LikelihoodRule::kDensityRatio;
  // Search threads for one decision (root-parallel trees, pft_dpw.h); the plan depends on it.
  int threads = 1;

  // Upper limits accepted from untrusted callers.
  static constexpr int kMaxQueries = 100000;
  static constexpr int kMaxParticles = 10000;
  static constexpr int kMaxDepth = 100;
  static constexpr int kMaxThreads = 8;
  static constexpr std::chrono::seconds kMaxTimeBudget{60};

  // INVALID_ARGUMENT naming the first field out of range.
  absl::Status Validate() const;
};

}  // namespace vts::planner
