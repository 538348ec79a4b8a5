// File: channel.h
// The one way client binaries reach a server. `--server` is a gRPC target: one host:port, a
// comma-separated list of them (balanced per call with gRPC's round_robin policy, so any replica
// serves any session), or any gRPC target such as dns:///vts.example:50051 (also round_robin, so a
// Kubernetes headless service spreads calls over every pod). Balanced channels also follow each
// replica's gRPC health: a replica reporting NOT_SERVING gets no calls until it serves again.
// A bearer token, when given, goes with every call as `authorization: Bearer <token>` (a server
// with --auth_tokens_file requires it).
#pragma once

#include <grpcpp/grpcpp.h>

#include <memory>
#include <string>

#include "absl/status/statusor.h"

namespace vts::client {

// INVALID_ARGUMENT for an empty address or an empty entry in a list. `channel_id` gives distinct
// connections to otherwise identical channels.
absl::StatusOr<std::string> ChannelTarget(const std::string& server);
absl::StatusOr<std::shared_ptr<grpc::Channel>> MakeChannel(
    const std::string& server, std::shared_ptr<grpc::ChannelCredentials> credentials = nullptr,
    int channel_id = 0, const std::string& bearer_token = "");

}  // namespace vts::client
