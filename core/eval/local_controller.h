// File: local_controller.h
// LocalController: a Controller backed by an in-process Agent and its own planner workspace.
#pragma once

#include <memory>

#include "core/agent/agent.h"
#include "core/eval/controller.h"

namespace vts::eval {

class LocalController final : public Controller {
 public:
  explicit LocalController(std::unique_ptr<agent::Agent> agent) : agent_(std::move(agent)) {}

  absl::Status Reset(uint64_t seed) override;
  absl::StatusOr<Decision> Decide(std::optional<int> executed_action,
                                  const Observation& observation) override;
  absl::StatusOr<ParticleSet> Belief() override { return agent_->belief().particles; }

  agent::Agent& agent() { return *agent_; }

 private:
  std::unique_ptr<agent::Agent> agent_;
  planner::PlannerWorkspace workspace_;
};

}  // namespace vts::eval
