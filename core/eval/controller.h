// File: controller.h
// Controller: whatever decides an episode's actions — an in-process Agent (LocalController) or a
// remote planning session over gRPC (client/). The episode runner only talks to this interface, so
// vts-eval and vts-client share one evaluation loop and one report.
#pragma once

#include <optional>

#include "absl/status/statusor.h"
#include "core/planner/plan_result.h"
#include "core/types.h"

namespace vts::eval {

struct Decision {
  int action = 0;
  double plan_ms = 0.0;             // belief update + planning for this step, milliseconds
  Eigen::RowVectorXf belief_mean;   // after the measurement update of this step
  planner::PlanResult plan;
};

class Controller {
 public:
  virtual ~Controller() = default;
  // Starts a new episode whose agent randomness is seeded with `seed`.
  virtual absl::Status Reset(uint64_t seed) = 0;
  // Reports the executed action (none at the first step) and the observation that followed, and
  // returns the next decision.
  virtual absl::StatusOr<Decision> Decide(std::optional<int> executed_action,
                                          const Observation& observation) = 0;
  // The current belief, for pictures. May be slow (a remote call).
  virtual absl::StatusOr<ParticleSet> Belief() = 0;
};

}  // namespace vts::eval
