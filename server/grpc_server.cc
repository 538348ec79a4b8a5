// File: grpc_server.cc
// The health service is gRPC's default one: it answers Check and Watch for the names it was told
// about ("" from the start; vts.v1.PlannerService once set here, so that SetServing(bool), which
// updates every known name, moves both) and turns NOT_SERVING by itself on Shutdown.
#include "server/grpc_server.h"

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>
#include <grpcpp/security/server_credentials.h>


#include "absl/strings/str_cat.h"
#include "core/util/read_file.h"
#include "vts/v1/planner.grpc.pb.h"

namespace vts::server {
absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> ServerCredentials(
    const ServerTlsFiles& tls) {
  if (tls.cert.empty() && tls.key.empty() && tls.client_ca.empty()) {
    return grpc::InsecureServerCredentials();
  }
  if (tls.cert.empty() || tls.key.empty()) {
    return absl::InvalidArgumentError(
        "--tls_cert_file and --tls_key_file go together (and --tls_client_ca_file needs both)");
  }
  grpc::SslServerCredentialsOptions options;
  absl::StatusOr<std::string> cert = ReadFileNamedByFlag("tls_cert_file", tls.cert);
  if (!cert.ok()) return cert.status();
  absl::StatusOr<std::string> key = ReadFileNamedByFlag("tls_key_file", tls.key);
  if (!key.ok()) return key.status();
  options.pem_key_cert_pairs.push_back({*key, *cert});
  if (!tls.client_ca.empty()) {
    absl::StatusOr<std::string> ca = ReadFileNamedByFlag("tls_client_ca_file", tls.client_ca);
    if (!ca.ok()) return ca.status();
    options.pem_root_certs = *ca;
    options.client_certificate_request = GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY;
  }
  return grpc::SslServerCredentials(options);
}

absl::StatusOr<RunningServer> StartGrpcServer(const GrpcServerOptions& options,
                                              grpc::Service* service) {
  absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> credentials =
      ServerCredentials(options.tls);
  if (!credentials.ok()) return credentials.status();
  grpc::EnableDefaultHealthCheckService(true);
  if (options.reflection) grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  RunningServer running;
  builder.AddListeningPort(options.address, *credentials, &running.port);
  builder.SetMaxReceiveMessageSize(options.max_message_bytes);
  builder.SetMaxSendMessageSize(options.max_message_bytes);
  builder.RegisterService(service);
  running.server = builder.BuildAndStart();
  if (running.server == nullptr || running.port == 0) {
    return absl::UnavailableError(absl::StrCat("cannot listen on '", options.address, "'"));
  }
  running.server->GetHealthCheckService()->SetServingStatus(v1::PlannerService::service_full_name(),
                                                            false);
  running.SetServing(false);
  return running;
}

}  // namespace vts::server
