// File: world_fetch.h
// FetchWorld: the world a served world model plans in (GetWorld), parsed with the same rules as
// the server's and checked against the server's digest, so that a client simulates the very
// world the session plans in.
#pragma once

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "core/domain/world_spec.h"
#include "vts/v1/planner.grpc.pb.h"

namespace vts::client {

// UNAVAILABLE and the server's codes as they come; INVALID_ARGUMENT when what arrived does not
// parse or does not match its digest.
absl::StatusOr<std::shared_ptr<const domain::WorldSpec>> FetchWorld(
    v1::PlannerService::StubInterface& stub, const std::string& model);

// Whether `model` ("<domain>/<version>") names a built-in domain's model rather than a world's.
bool IsBuiltInModel(const std::string& model);

}  // namespace vts::client
