// vts-health: a grpc.health.v1 probe (grpc_health_probe is not packaged in Debian) for Docker
// HEALTHCHECK and scripts. Exit 0 when the server answers SERVING for --service, 1 otherwise;
// --wait_s keeps polling until SERVING or the time is up.
//
//   vts-health --server 127.0.0.1:50051 [--service vts.v1.PlannerService] [--wait_s 30]
#include <grpcpp/grpcpp.h>

#include <chrono>
#include <cstdio>
#include <thread>

#include "absl/flags/flag.h"
#include "client/channel_credentials.h"
#include "core/util/command_line.h"
#include "core/util/flag_ranges.h"
#include "grpc/health/v1/health.grpc.pb.h"

ABSL_FLAG(std::string, server, "127.0.0.1:50051", "server address");
ABSL_FLAG(std::string, service, "", "service name to check ('' = the whole server)");
ABSL_FLAG(double, timeout_s, 2, "deadline of one check");
ABSL_FLAG(double, wait_s, 0, "poll until SERVING for up to this long");

int main(int argc, char** argv) {
  vts::ParseCommandLine(argc, argv, "Checks a gRPC server's grpc.health.v1 status.");
  // The range of every numeric flag (core/util/flag_ranges.h).
  const vts::FlagRange ranges[] = {{FLAGS_timeout_s, 0.001, 3600.0, "s"},
                                   {FLAGS_wait_s, 0.0, 3600.0, "s"}};
  if (absl::Status st = vts::CheckFlagRanges(ranges); !st.ok()) {
    std::fprintf(stderr, "vts-health: %s\n", st.ToString().c_str());
    return 1;
  }
  absl::StatusOr<std::shared_ptr<grpc::ChannelCredentials>> credentials =
      vts::client::ChannelCredentialsFromFlags();
  if (!credentials.ok()) {
    std::fprintf(stderr, "vts-health: %s\n", credentials.status().ToString().c_str());
    return 1;
  }
  auto stub = grpc::health::v1::Health::NewStub(
      grpc::CreateChannel(absl::GetFlag(FLAGS_server), *credentials));
  const auto give_up =
      std::chrono::steady_clock::now() +
      std::chrono::milliseconds(static_cast<int64_t>(absl::GetFlag(FLAGS_wait_s) * 1000));
  std::string last = "no answer";
  do {
    grpc::ClientContext ctx;
    ctx.set_deadline(
        std::chrono::system_clock::now() +
        std::chrono::milliseconds(static_cast<int64_t>(absl::GetFlag(FLAGS_timeout_s) * 1000)));
    grpc::health::v1::HealthCheckRequest req;
    req.set_service(absl::GetFlag(FLAGS_service));
    grpc::health::v1::HealthCheckResponse resp;
    const grpc::Status status = stub->Check(&ctx, req, &resp);
    if (status.ok() && resp.status() == grpc::health::v1::HealthCheckResponse::SERVING) {
      std::printf("SERVING\n");
      return 0;
    }
    last = status.ok() ? grpc::health::v1::HealthCheckResponse::ServingStatus_Name(resp.status())
                       : status.error_message();
    if (std::chrono::steady_clock::now() >= give_up) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  } while (true);
  std::fprintf(stderr, "vts-health: %s\n", last.c_str());
  return 1;
}
