// File: channel_credentials.h
// The transport security of every C++ client (vts-client, vts-loadgen, vts-health), from one set
// of flags: --tls_ca_file turns TLS on (the server's certificate must chain to that CA and name the
// host dialled); --tls_cert_file/--tls_key_file add a client certificate for a server that
// requires one (mTLS). Without them the channel is plaintext, as a loopback server expects.
// --token_file names a file holding the bearer token for a server with --auth_tokens_file.
#pragma once

#include <grpcpp/security/credentials.h>

#include <memory>
#include <string>

#include "absl/status/statusor.h"

namespace vts::client {

// INVALID_ARGUMENT / NOT_FOUND naming the flag when a file is unreadable or only one of
// cert/key is given.
absl::StatusOr<std::shared_ptr<grpc::ChannelCredentials>> ChannelCredentialsFromFlags();
// The token of --token_file (surrounding whitespace stripped); "" without the flag.
absl::StatusOr<std::string> BearerTokenFromFlags();

}  // namespace vts::client
