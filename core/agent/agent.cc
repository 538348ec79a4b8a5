#include "core/agent/agent.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "core/util/status_macros.h"

namespace vts::agent {

absl::Status AgentOptions::Validate() const {
  VTS_RETURN_IF_ERROR(filter.Validate());
  VTS_RETURN_IF_ERROR(planner.Validate());
  if (filter.likelihood_rule != planner.likelihood_rule) {
    return absl::InvalidArgumentError(absl::StrCat(
        "filter likelihood rule '", belief::LikelihoodRuleName(filter.likelihood_rule),
        "' differs from the planner's '", belief::LikelihoodRuleName(planner.likelihood_rule),
        "'; the tree must update beliefs as the filter does"));
  }
  return absl::OkStatus();
}

absl::StatusOr<std::unique_ptr<Agent>> Agent::Create(
    std::shared_ptr<const domain::Domain> domain,
    std::shared_ptr<const models::ObservationModel> model, AgentOptions options) {
  if (domain == nullptr || model == nullptr) {
    return absl::InvalidArgumentError("agent needs a domain and an observation model");
  }
  if (model->specs().domain != domain->spec().name) {
    return absl::InvalidArgumentError(absl::StrCat("model '", model->specs().name, "' is for domain '",
                                                   model->specs().domain, "', not '",
                                                   domain->spec().name, "'"));
  }
  VTS_RETURN_IF_ERROR(options.Validate());
  if (StateMatrix none(0, domain->spec().state_dim);
      options.filter.mirrored_start && !domain->Mirror(none)) {
    return absl::InvalidArgumentError(absl::StrCat("filter mirrored_start: domain '",
                                                   domain->spec().name, "' has no mirror symmetry"));
  }
  return std::unique_ptr<Agent>(new Agent(std::move(domain), std::move(model), options));
}

Agent::Agent(std::shared_ptr<const domain::Domain> domain,
             std::shared_ptr<const models::ObservationModel> model, AgentOptions options)
    : domain_(std::move(domain)),
      model_(std::move(model)),
      options_(options),
      filter_(*domain_, *model_, options.filter) {
  Reset(0);
}

void Agent::Reset(uint64_t seed) {
  rng_.Seed(seed);
  belief_ = filter_.Initialize(rng_);
  last_features_.reset();
  depleted_ = false;
}

absl::Status Agent::Observe(std::optional<int> executed_action, const Observation& observation) {
  if (executed_action.has_value()) {
    const int a = *executed_action;
    if (a < 0 || a >= domain_->spec().num_actions) {
      return absl::InvalidArgumentError(absl::StrCat("action ", a, " is out of range [0, ",
                                                     domain_->spec().num_actions, ")"));
    }
    if (!last_features_.has_value()) {
      return absl::FailedPreconditionError(
          "an executed action was given before the first observation; send the first "
          "observation without an action");
    }
  }
  VTS_ASSIGN_OR_RETURN(Features features, model_->Encode(observation));
  // Finite values far outside the domain's range can overflow a learned encoder; such features
  // would poison every weight and could not be stored (Restore refuses them).
  if (!features.allFinite()) {
    return absl::InvalidArgumentError(
        "observation: its values encode to non-finite features (far outside the domain's range)");
  }
  // The update runs on copies: finite features can still overflow a learned model further on
  // (floor/v1's proposer turned features near 1e38 into NaN states), and an update that leaves a
  // non-finite belief is refused with the agent unchanged.
  belief::ParticleBelief next = belief_;
  Rng rng = rng_;
  bool plausible = true;
  if (executed_action.has_value()) {
    filter_.ResampleIfDue(*last_features_, rng, next);
    plausible = filter_.Predict(*executed_action, rng, next);
  }
  if (plausible) plausible = filter_.Reweight(features, next);
  // No particle explains the history any more: start over from what this observation suggests.
  if (!plausible) filter_.Reseed(features, rng, next);
  if (!next.particles.states.allFinite() || !next.particles.weights.allFinite()) {
    return absl::InvalidArgumentError(absl::StrCat(
        "observation: model '", model_->specs().name,
        "' turned it into a non-finite belief (values far outside the domain's range)"));
  }
  belief_ = std::move(next);
  rng_ = rng;
  depleted_ = !plausible;
  last_features_ = std::move(features);
  return absl::OkStatus();
}

absl::StatusOr<planner::PlanResult> Agent::Plan(StopCondition stop, planner::PlannerWorkspace& ws,
                                                const planner::PlannerOptions* decision_options) {
  if (!last_features_.has_value()) {
    return absl::FailedPreconditionError("Plan called before the first observation");
  }
  if (decision_options != nullptr) {
    AgentOptions checked = options_;
    checked.planner = *decision_options;
    VTS_RETURN_IF_ERROR(checked.Validate());
  }
  if (options_.planner_kind == PlannerKind::kGreedy) {
    planner::PlanResult result;
    result.action = domain_->GreedyAction(belief_.particles);
    return result;
  }
  // The planner only binds references and options, so one per decision costs nothing.
  const planner::PftDpwPlanner planner(
      *domain_, *model_, decision_options != nullptr ? *decision_options : options_.planner);
  return planner.Plan(belief_.particles, rng_, stop, ws);
}

AgentState Agent::state() const {
  return AgentState{belief_, last_features_, rng_.state(), depleted_};
}

absl::Status Agent::Restore(AgentState state) {
  const int n = options_.filter.num_particles;
  const int dim = domain_->spec().state_dim;
  const ParticleSet& p = state.belief.particles;
  if (p.size() != n || p.dim() != dim || p.weights.size() != n) {
    return absl::InvalidArgumentError(absl::StrCat(
        "belief: ", p.size(), "x", p.dim(), " states and ", p.weights.size(), " weights; this session has ",
        n, " particles of size ", dim));
  }
  if (!p.states.allFinite() || !p.weights.allFinite() || (p.weights.array() < 0).any()) {
    return absl::InvalidArgumentError("belief: states and weights must be finite, weights >= 0");
  }
  // A far-off state overflowed the leaf values' arithmetic (a forged snapshot), so particles must
  // lie within one box width of the domain's box. Not inside the box itself: a session's own
  // belief can stray slightly past it (a floor/v1 session's particle did, and its restore on
  // another replica failed DATA_LOSS), and the domain's rules handle that.
  const domain::DomainSpec& spec = domain_->spec();
  const Eigen::ArrayXf margin = (spec.state_upper - spec.state_lower).array();
  const Eigen::ArrayXf lowest = spec.state_lower.array() - margin;
  const Eigen::ArrayXf highest = spec.state_upper.array() + margin;
  for (int i = 0; i < p.size(); ++i) {
    if ((p.states.row(i).transpose().array() < lowest).any() ||
        (p.states.row(i).transpose().array() > highest).any()) {
      return absl::InvalidArgumentError(
          absl::StrCat("belief: particle ", i, " lies outside the domain's state bounds by more than the box's size"));
    }
  }
  // The filter keeps weights normalized; float rounding over 10^4 particles stays far inside this.
  if (const double sum = p.weights.cast<double>().sum(); std::abs(sum - 1.0) > 1e-3) {
    return absl::InvalidArgumentError(absl::StrCat("belief: weights sum to ", sum, ", not 1"));
  }
  // No upper bound: Observe does not stop at the domain's max_steps, and a session a client keeps
  // going past it must restore too.
  if (state.belief.step < 0) {
    return absl::InvalidArgumentError(absl::StrCat("belief: step ", state.belief.step, " is negative"));
  }
  if (state.last_features.has_value() &&
      (state.last_features->size() != model_->specs().feature_dim ||
       !state.last_features->allFinite())) {
    return absl::InvalidArgumentError(absl::StrCat(
        "features: ", state.last_features->size(), " values; model '", model_->specs().name,
        "' encodes observations into ", model_->specs().feature_dim, " finite values"));
  }
  if (!state.last_features.has_value() && state.belief.step != 0) {
    return absl::InvalidArgumentError("features: missing although actions were executed");
  }
  Rng rng;
  if (!rng.set_state(state.rng)) return absl::InvalidArgumentError("rng: all-zero state");
  belief_ = std::move(state.belief);
  last_features_ = std::move(state.last_features);
  rng_ = rng;
  depleted_ = state.depleted;
  return absl::OkStatus();
}

}  // namespace vts::agent
