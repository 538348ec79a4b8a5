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

namespace vts::wire {

// Vector or image (raw RGB8, or PNG/JPEG decoded with OpenCV to RGB8). An image must have
// `model`'s exact shape (an encoded one's header is checked before decoding); a vector's length is
// only capped here (the domain judges it).
absl::StatusOr<Observation> ObservationFromProto(const v1::Observation& proto,
                                                 const domain::DomainSpec& model,
                                                 const std::string& field = "observation");
void ObservationToProto(const Observation& observation, v1::Observation* proto);

// Overlay the set fields of the message on `base` and validate the result against the options'
// limits; INVALID_ARGUMENT names the field under `field`. Planner settings may come with any
// decision; filter settings only with Reset.
absl::StatusOr<planner::PlannerOptions> ApplyPlannerSettings(const v1::PlannerSettings& settings,
                                                             planner::PlannerOptions base,
                                                             const std::string& field = "settings");
absl::StatusOr<belief::FilterOptions> ApplyFilterSettings(const v1::FilterSettings& settings,
                                                          belief::FilterOptions base,
                                                          const std::string& field = "filter");
// Both, for Reset ("settings", "filter"), plus the check that they fit together.
absl::StatusOr<agent::AgentOptions> ApplySettings(const v1::PlannerSettings& settings,
                                                  const v1::FilterSettings& filter,
                                                  agent::AgentOptions base);
bool HasSettings(const v1::PlannerSettings& settings);
// Every field from the options (what the Apply functions read back unchanged).
void SettingsToProto(const planner::PlannerOptions& options, v1::PlannerSettings* settings);
void FilterSettingsToProto(const belief::FilterOptions& options, v1::FilterSettings* settings);

absl::StatusOr<domain::TaskOverrides> TaskFromProto(const v1::TaskOverrides& proto,
                                                    const std::string& field = "task");
void TaskToProto(const domain::TaskOverrides& task, v1::TaskOverrides* proto);

// queue_ms is the caller's; elapsed and everything else come from `plan`.
void PlanToProto(const planner::PlanResult& plan, const Eigen::VectorXf& action_vector,
                 v1::PlanResponse* proto);
planner::PlanResult PlanFromProto(const v1::PlanResponse& proto);

void BeliefToProto(const belief::ParticleBelief& belief, v1::GetBeliefResponse* proto);
absl::StatusOr<ParticleSet> BeliefFromProto(const v1::GetBeliefResponse& proto);

}  // namespace vts::wire
