// File: session_snapshot.h
// A Session and its stored form (vts.internal.v1.SessionSnapshot, format 1). Writing is exact:
// floats, weights and the random state are copied bit for bit, so a session restored anywhere
// makes the same later decisions as one that never moved. Reading trusts nothing: every size and
// value is checked, and any problem is DATA_LOSS for that session (never a crash or a wrong belief).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include "absl/strings/string_view.h"

#include "absl/status/statusor.h"
#include "server/session.h"
#include "vts/internal/v1/session_snapshot.pb.h"

namespace vts::server {

inline constexpr uint32_t kSnapshotFormat = 1;

// Builds the Agent of a stored session: the model by name, the settings overlaid on that model's
// defaults exactly as Reset does it. Errors other than INVALID_ARGUMENT pass through unchanged
// (a replica that does not host the model says so).
using SessionAgentFactory = std::function<absl::StatusOr<std::unique_ptr<agent::Agent>>(
    const std::string& model, const v1::PlannerSettings& settings, const v1::FilterSettings& filter,
    const domain::TaskOverrides& task)>;

void SessionToSnapshot(const Session& session, internal::v1::SessionSnapshot* snapshot);
std::string SerializeSession(const Session& session);

// `id` is the store's key (snapshots do not repeat it).
absl::StatusOr<Session> SessionFromSnapshot(const std::string& id,
                                            const internal::v1::SessionSnapshot& snapshot,
                                            const SessionAgentFactory& make_agent);
absl::StatusOr<Session> ParseSession(const std::string& id, absl::string_view bytes,
                                     const SessionAgentFactory& make_agent);

}  // namespace vts::server
