// File: grpc_server.h
// StartGrpcServer: builds and starts a grpc::Server for the planning service with the default
// grpc.health.v1 service (set NOT_SERVING at once; the caller flips it after warm-up), optional
// reflection, a message size limit and optional TLS or mTLS. Shared by vts-server and the
// in-process tests, so both run the same server configuration.
#pragma once

#include <grpcpp/grpcpp.h>

#include <memory>
#include <string>

#include "absl/status/statusor.h"

namespace vts::server {

// PEM files; all empty: plaintext. cert + key: TLS. client_ca as well: mTLS (a client must present
// a certificate that chains to it, or the handshake fails).
struct ServerTlsFiles {
  std::string cert, key, client_ca;
};

struct GrpcServerOptions {
  std::string address = "127.0.0.1:0";  // host:port; port 0 picks a free one
  bool reflection = false;
  int max_message_bytes = 4 << 20;
  ServerTlsFiles tls;
};

// INVALID_ARGUMENT / NOT_FOUND naming the flag (--tls_cert_file, ...) for an incomplete set or an
// unreadable file.
absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> ServerCredentials(
    const ServerTlsFiles& tls);

struct RunningServer {
  std::unique_ptr<grpc::Server> server;
  int port = 0;
  void SetServing(bool serving) { server->GetHealthCheckService()->SetServingStatus(serving); }
};

absl::StatusOr<RunningServer> StartGrpcServer(const GrpcServerOptions& options,
                                              grpc::Service* service);

}  // namespace vts::server
