// File: pft_dpw.h
// PftDpwPlanner: particle filter tree search with double progressive widening (Sunberg &
// Kochenderfer's PFT-DPW as VTS uses it, docs/method.md §7). Belief nodes hold particle sets;
// a new belief node moves its parent's particles with the domain's transition, imagines one
// observation with G from one particle, reweights every particle with Z under the same likelihood
// rule as the filter, and resamples to uniform. The root action is the child with the highest Q.
//
// The planner is immutable and shareable; all mutable search state lives in a PlannerWorkspace
// that the caller owns (one per worker thread) and that is reused across decisions without
// reallocating. Same root belief, options and Rng state ⇒ same plan.
#pragma once

#include "absl/status/statusor.h"
#include "core/domain/domain.h"
#include "core/models/observation_model.h"
#include "core/planner/plan_result.h"
#include "core/planner/planner_options.h"
#include "core/planner/search_tree.h"
#include "core/util/rng.h"
#include "core/util/stop_condition.h"

namespace vts::planner {

// Scratch memory of one search. Not thread safe: one per thread.
struct PlannerWorkspace {
  SearchTree tree;
  Eigen::VectorXf root_weights;
  StateMatrix moved;
  domain::TransitionOutcome outcome;
  Eigen::VectorXf weights, scores;
  Features imagined;
  ParticleSet node_view;  // weighted copy handed to the rollout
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
  double Simulate(int32_t belief, int depth, Rng& rng, PlannerWorkspace& ws) const;
  // Creates the belief child of `action_node` under `parent`; returns its id.
  int32_t ExpandBelief(int32_t parent, int32_t action_node, Rng& rng, PlannerWorkspace& ws) const;
  int32_t SelectAction(int32_t belief, Rng& rng, PlannerWorkspace& ws) const;

  const domain::Domain& domain_;
  const models::ObservationModel& model_;
  PlannerOptions options_;
};

}  // namespace vts::planner
