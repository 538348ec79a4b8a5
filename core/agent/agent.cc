#include "core/agent/agent.h"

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
  options.planner.discount = domain->spec().discount;
  VTS_RETURN_IF_ERROR(options.Validate());
  return std::unique_ptr<Agent>(new Agent(std::move(domain), std::move(model), options));
}

Agent::Agent(std::shared_ptr<const domain::Domain> domain,
             std::shared_ptr<const models::ObservationModel> model, AgentOptions options)
    : domain_(std::move(domain)),
      model_(std::move(model)),
      options_(options),
      filter_(*domain_, *model_, options.filter),
      planner_(std::make_unique<planner::PftDpwPlanner>(*domain_, *model_, options.planner)) {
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
  bool plausible = true;
  if (executed_action.has_value()) {
    filter_.ResampleIfDue(*last_features_, rng_, belief_);
    plausible = filter_.Predict(*executed_action, belief_);
  }
  if (plausible) plausible = filter_.Reweight(features, belief_);
  // No particle explains the history any more: start over from what this observation suggests.
  depleted_ = !plausible;
  if (depleted_) filter_.Reseed(features, rng_, belief_);
  last_features_ = std::move(features);
  return absl::OkStatus();
}

absl::StatusOr<planner::PlanResult> Agent::Plan(StopCondition stop, planner::PlannerWorkspace& ws) {
  if (!last_features_.has_value()) {
    return absl::FailedPreconditionError("Plan called before the first observation");
  }
  if (options_.planner_kind == PlannerKind::kGreedy) {
    planner::PlanResult result;
    result.action = domain_->GreedyAction(belief_.particles);
    return result;
  }
  return planner_->Plan(belief_.particles, rng_, stop, ws);
}

absl::Status Agent::SetPlannerOptions(const planner::PlannerOptions& planner_options) {
  AgentOptions next = options_;
  next.planner = planner_options;
  next.planner.discount = domain_->spec().discount;
  VTS_RETURN_IF_ERROR(next.Validate());
  options_ = next;
  planner_ = std::make_unique<planner::PftDpwPlanner>(*domain_, *model_, options_.planner);
  return absl::OkStatus();
}

}  // namespace vts::agent
