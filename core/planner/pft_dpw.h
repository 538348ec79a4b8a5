// File: pft_dpw.h
// PftDpwPlanner: particle filter tree search with double progressive widening (Sunberg &
// Kochenderfer's PFT-DPW as VTS uses it, docs/method.md §7). Belief nodes hold particle sets;
// a new belief node moves its parent's particles with the domain's transition, imagines one
// observation with G from one particle, reweights every particle with Z under the same likelihood
// rule as the filter, and resamples to uniform. The root action is the child with the highest Q.
//
// With options().threads = T > 1 the search is root-parallel (docs/parallel-search.md): T
// independent trees, tree 0 on the caller's Rng and tree i on a stream forked from it before the
// search, each with its share of the query cap and the whole deadline; their root statistics are
// merged (visits summed, Q visit-weighted) and the highest merged Q is chosen. T = 1 is the serial
// search, bit for bit.
//
// The planner is immutable and shareable; all mutable search state lives in a PlannerWorkspace
// that the caller owns (one per worker thread) and that is reused across decisions without
// reallocating. Same root belief, options (threads included) and Rng state ⇒ same plan, unless a
// deadline cuts the search.
#pragma once

#include <chrono>
#include <memory>
#include <vector>

#include "absl/status/statusor.h"
#include "core/domain/domain.h"
#include "core/models/observation_model.h"
#include "core/planner/plan_result.h"
#include "core/planner/planner_options.h"
#include "core/planner/search_tree.h"
#include "core/util/rng.h"
#include "core/util/stop_condition.h"
#include "core/util/thread_team.h"

namespace vts::planner {

// Scratch memory of one tree, used by one search thread at a time.
struct TreeWorkspace {
  SearchTree tree;
  Eigen::VectorXf root_weights;
  StateMatrix moved;
  domain::TransitionOutcome outcome;
  Eigen::VectorXf weights, scores;
  Features imagined;
  ParticleSet node_view;  // weighted copy handed to the rollout
  Rng rng;                // trees 1..T−1: their stream for this decision
  int64_t queries = 0;
  std::chrono::nanoseconds inference{0};  // models::InferenceClock time on a helper thread
};

// Scratch memory of one decision: a tree workspace per search thread, and the helper threads
// (started by the first decision that asks for more than one, kept for later ones). One per
// calling thread (a server worker, an evaluation job); not thread safe.
struct PlannerWorkspace {
  std::vector<TreeWorkspace> trees;
  std::unique_ptr<ThreadTeam> team;
};

class PftDpwPlanner {
 public:
  PftDpwPlanner(const domain::Domain& domain, const models::ObservationModel& model,
                PlannerOptions options);

  const PlannerOptions& options() const { return options_; }

  // Searches from `root` (weights normalized) until `stop` says so or options().max_queries is
  // reached, whichever is first; options().time_budget, when set, tightens `stop`'s deadline.
  // INVALID_ARGUMENT when the root is empty or its state size does not match the domain.
  absl::StatusOr<PlanResult> Plan(const ParticleSet& root, Rng& rng, StopCondition stop,
                                  PlannerWorkspace& workspace) const;

 private:
  // Builds one tree from `root` in ws.tree; returns the simulations run (at most `max_queries`).
  int64_t Grow(const ParticleSet& root, Rng& rng, const StopCondition& stop, int64_t max_queries,
               TreeWorkspace& ws) const;
  double Simulate(int32_t belief, int depth, Rng& rng, TreeWorkspace& ws) const;
  // Creates the belief child of `action_node` under `parent`; returns its id.
  int32_t ExpandBelief(int32_t parent, int32_t action_node, Rng& rng, TreeWorkspace& ws) const;
  int32_t SelectAction(int32_t belief, Rng& rng, TreeWorkspace& ws) const;
  // The subset of `actions` (a bit mask) whose expected immediate reward under belief node `b` is
  // the best (PlannerOptions::reward_ordered_widening).
  uint32_t BestRewardActions(int32_t b, uint32_t actions, Rng& rng, TreeWorkspace& ws) const;

  const domain::Domain& domain_;
  const models::ObservationModel& model_;
  PlannerOptions options_;
};

}  // namespace vts::planner
