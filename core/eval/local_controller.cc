#include "core/eval/local_controller.h"

#include <chrono>

#include "core/util/status_macros.h"

namespace vts::eval {

absl::Status LocalController::Reset(uint64_t seed) {
  agent_->Reset(seed);
  return absl::OkStatus();
}

absl::StatusOr<Decision> LocalController::Decide(std::optional<int> executed_action,
                                                 const Observation& observation) {
  const auto start = std::chrono::steady_clock::now();
  VTS_RETURN_IF_ERROR(agent_->Observe(executed_action, observation));
  Decision decision;
  decision.belief_mean = agent_->belief().particles.Mean();
  VTS_ASSIGN_OR_RETURN(decision.plan, agent_->Plan(StopCondition(), workspace_));
  decision.action = decision.plan.action;
  decision.plan_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return decision;
}

}  // namespace vts::eval
