// File: grpc_server.cc
// The health service is gRPC's default one: it answers Check and Watch for the names it was told
// about ("" from the start; vts.v1.PlannerService once set here, so that SetServing(bool), which
// updates every known name, moves both) and turns NOT_SERVING by itself on Shutdown.
#include "server/grpc_server.h"

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>

#include "absl/strings/str_cat.h"
#include "vts/v1/planner.grpc.pb.h"

namespace vts::server {

absl::StatusOr<RunningServer> StartGrpcServer(const GrpcServerOptions& options,
                                              grpc::Service* service) {
  grpc::EnableDefaultHealthCheckService(true);
  if (options.reflection) grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  RunningServer running;
  builder.AddListeningPort(options.address, grpc::InsecureServerCredentials(), &running.port);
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
