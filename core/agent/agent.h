// File: agent.h
// Agent: everything one episode's decision-maker needs — domain, observation model, particle filter,
// planner, belief and random state — behind Reset / Observe / Plan. It is a planning session minus
// the networking: the gRPC service holds one Agent per session, vts-eval holds one per episode.
//
// Step protocol (t = belief().step):
//   Reset(seed)                      fresh belief from the start distribution, t = 0;
//   Observe(nullopt, o_0)            measurement update with the first observation;
//   Plan(...)                        → a_t from the current weighted belief;
//   Observe(a_t, o_{t+1})            resample/inject if t is a resampling step, move the particles by
//                                    a_t, t += 1, measurement update with o_{t+1}; and so on.
// Every fallible call validates first and changes nothing when it fails. Not thread safe: callers
// serialize calls on one Agent (the service does so per session).
#pragma once

#include <memory>
#include <optional>

#include "absl/status/statusor.h"
#include "core/belief/particle_filter.h"
#include "core/domain/domain.h"
#include "core/models/observation_model.h"
#include "core/planner/pft_dpw.h"

namespace vts::agent {

enum class PlannerKind { kVts, kGreedy };

// The mutable part of an Agent (see Agent::state()).
struct AgentState {
  belief::ParticleBelief belief;
  std::optional<Features> last_features;  // unset before the first observation
  Rng::State rng;
  bool depleted = false;
};

struct AgentOptions {
  belief::FilterOptions filter;
  planner::PlannerOptions planner;
  PlannerKind planner_kind = PlannerKind::kVts;

  // Checks both option sets and that the filter and tree share one likelihood rule.
  absl::Status Validate() const;
};

class Agent {
 public:
  // INVALID_ARGUMENT for bad options or a model built for another domain.
  static absl::StatusOr<std::unique_ptr<Agent>> Create(
      std::shared_ptr<const domain::Domain> domain,
      std::shared_ptr<const models::ObservationModel> model, AgentOptions options);

  void Reset(uint64_t seed);

  // INVALID_ARGUMENT for an action out of range, a malformed observation, or one that the model
  // turns into non-finite particles or weights; FAILED_PRECONDITION for an action before the
  // first observation. On error the agent is unchanged.
  absl::Status Observe(std::optional<int> executed_action, const Observation& observation);

  // FAILED_PRECONDITION before the first observation. `stop` adds a deadline or cancel flag to the
  // options' query cap and time budget. The session's planner options, or `decision_options` for
  // this decision only (INVALID_ARGUMENT when they are invalid or change the likelihood rule).
  absl::StatusOr<planner::PlanResult> Plan(
      StopCondition stop, planner::PlannerWorkspace& ws,
      const planner::PlannerOptions* decision_options = nullptr);

  // Everything that changes while an episode runs, so that a session can be saved and continued
  // in another process with bit-identical later decisions.
  AgentState state() const;
  // INVALID_ARGUMENT (naming the field) when `state` does not fit this agent's domain, model or
  // filter options; the agent is unchanged then.
  absl::Status Restore(AgentState state);

  const belief::ParticleBelief& belief() const { return belief_; }
  bool has_observation() const { return last_features_.has_value(); }
  const domain::Domain& domain() const { return *domain_; }
  const models::ObservationModel& model() const { return *model_; }
  const AgentOptions& options() const { return options_; }
  // The last update found no plausible particle, and the belief was re-seeded from P(o).
  bool depleted() const { return depleted_; }

 private:
  Agent(std::shared_ptr<const domain::Domain> domain,
        std::shared_ptr<const models::ObservationModel> model, AgentOptions options);

  std::shared_ptr<const domain::Domain> domain_;
  std::shared_ptr<const models::ObservationModel> model_;
  AgentOptions options_;
  belief::ParticleFilter filter_;
  belief::ParticleBelief belief_;
  std::optional<Features> last_features_;
  Rng rng_;
  bool depleted_ = false;
};

}  // namespace vts::agent
