// File: session_ops.h
// The work a worker does on one locked session: belief update, plan (with a per-decision settings
// override and a StopCondition from the client's deadline), reset. Every function validates before
// it mutates, so a rejected request leaves the session exactly as it was.
#pragma once

#include <atomic>
#include <chrono>
#include <optional>

#include "absl/status/statusor.h"
#include "core/domain/domain_factory.h"
#include "server/metrics.h"
#include "server/model_registry.h"
#include "server/session.h"
#include "vts/v1/planner.pb.h"

namespace google::protobuf {
class Message;
}

namespace vts::server {

// A fresh agent for `entry`'s model on its domain with `task` applied, reset with `seed`.
absl::StatusOr<std::unique_ptr<agent::Agent>> MakeSessionAgent(const ModelEntry& entry,
                                                               const domain::TaskOverrides& task,
                                                               const agent::AgentOptions& options,
                                                               uint64_t seed);

// What a plan needs, checked before anything changes.
struct PlanSetup {
  std::optional<planner::PlannerOptions> override_options;  // this decision only
  StopCondition stop;
};

// DEADLINE_EXCEEDED or CANCELLED when nobody waits for the answer any more: checked before a
// request mutates the session. (gRPC propagates deadlines rounded up to whole milliseconds, so a
// call the client already gave up on can still arrive with a little time left.)
absl::Status CheckStillWanted(std::chrono::system_clock::time_point deadline,
                              const std::atomic<bool>* cancelled);

// The search time a client deadline `remaining` away allows: all but a reserve for the reply (a
// fifth, at most 5 ms); DEADLINE_EXCEEDED when under 1 ms would be left.
absl::StatusOr<std::chrono::microseconds> UsablePlanTime(std::chrono::microseconds remaining);

// Merges the override, and turns the client deadline into a stop time with a small reserve for the
// reply. DEADLINE_EXCEEDED when the deadline leaves no time to plan; INVALID_ARGUMENT for settings.
absl::StatusOr<PlanSetup> PreparePlan(const Session& session, const v1::PlannerSettings& settings,
                                      std::chrono::system_clock::time_point deadline,
                                      const std::atomic<bool>* cancelled);

// The move an observation follows: `executed_action`, or none for the episode's first observation
// or a deliberate re-observation (`reobserve`). After the first observation a missing action is
// INVALID_ARGUMENT naming executed_action, rather than being taken silently as "did not move".
absl::StatusOr<std::optional<int>> ExecutedMove(bool has_first_observation,
                                                std::optional<int> executed_action, bool reobserve);
template <typename ObserveRequest>  // v1::ObserveRequest or v1::ObserveAndPlanRequest
absl::StatusOr<std::optional<int>> ExecutedMove(const Session& session,
                                                const ObserveRequest& request) {
  return ExecutedMove(
      session.agent->has_observation(),
      request.has_executed_action() ? std::optional<int>(request.executed_action()) : std::nullopt,
      request.reobserve());
}

// Session mutex held by the caller.
// Safe retries. A stable 64-bit digest of `request` (serialized deterministically with its
// session_id cleared; digest.h, so every replica computes the same value).
uint64_t RequestFingerprint(const google::protobuf::Message& request);
// With expected_step set: the stored response when `session` already applied this very call,
// FAILED_PRECONDITION when the session is at another step, nullopt when the call is to be applied.
absl::StatusOr<std::optional<std::string>> CheckExpectedStep(const Session& session,
                                                            int expected_step,
                                                            uint64_t fingerprint);

// The caller holds the session's lease.
absl::Status ObserveLocked(Session& session, std::optional<int> executed_action,
                           const Observation& observation, ServiceMetrics& metrics,
                           v1::ObserveResponse* response);
absl::Status PlanLocked(Session& session, PlanSetup setup, planner::PlannerWorkspace& workspace,
                        ServiceMetrics& metrics, v1::PlanResponse* response);

}  // namespace vts::server
