// File: proto_convert.h
// Conversions between vts.v1 messages and core types, shared by the server and the clients.
// FromProto functions validate untrusted input and return INVALID_ARGUMENT naming the field path
// ("observation.image.data: ..."); they keep no state. Domain-specific checks (observation size,
// finite values) stay in core (Domain::ValidateObservation, run by the Agent).
#pragma once

#include <string>

#include "absl/status/statusor.h"
#include "core/agent/agent.h"
#include "core/domain/domain_factory.h"
#include "core/types.h"
#include "vts/v1/planner.pb.h"

namespace vts::server {

// Vector or image (raw RGB8, or PNG/JPEG decoded with OpenCV to RGB8). An image must have
// `model`'s exact shape (an encoded one's header is checked before decoding); a vector's length is
// only capped here (the domain judges it).
absl::StatusOr<Observation> ObservationFromProto(const v1::Observation& proto,
                                                 const domain::DomainSpec& model,
                                                 const std::string& field = "observation");
void ObservationToProto(const Observation& observation, v1::Observation* proto);

// Overlays the set fields of `settings` on `base` and validates the result (PlannerOptions
// limits). `allow_filter` is false for a per-decision override (the filter's num_particles and
// min_proposals are Reset only).
absl::StatusOr<agent::AgentOptions> ApplySettings(const v1::PlannerSettings& settings,
                                                  agent::AgentOptions base, bool allow_filter,
                                                  const std::string& field = "settings");
bool HasSettings(const v1::PlannerSettings& settings);
// Every field of `settings` from `options` (what ApplySettings reads back unchanged).
void SettingsToProto(const agent::AgentOptions& options, v1::PlannerSettings* settings);

absl::StatusOr<domain::TaskOverrides> TaskFromProto(const v1::TaskOverrides& proto,
                                                    const std::string& field = "task");
void TaskToProto(const domain::TaskOverrides& task, v1::TaskOverrides* proto);

// queue_ms is the caller's; elapsed and everything else come from `plan`.
void PlanToProto(const planner::PlanResult& plan, const Eigen::VectorXf& action_vector,
                 v1::PlanResponse* proto);
planner::PlanResult PlanFromProto(const v1::PlanResponse& proto);

void BeliefToProto(const belief::ParticleBelief& belief, v1::GetBeliefResponse* proto);
absl::StatusOr<ParticleSet> BeliefFromProto(const v1::GetBeliefResponse& proto);

}  // namespace vts::server
