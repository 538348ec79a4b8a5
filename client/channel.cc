// File: channel.cc
#include "client/channel.h"

#include <arpa/inet.h>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"

namespace vts::client {
namespace {

constexpr char kBalancedServiceConfig[] =
    R"({"loadBalancingConfig": [{"round_robin": {}}], "healthCheckConfig": {"serviceName": ""}})";

bool IsBalanced(const std::string& server) {
  return absl::StrContains(server, ',') || absl::StrContains(server, ":///") ||
         absl::StartsWith(server, "dns:") || absl::StartsWith(server, "ipv4:") ||
         absl::StartsWith(server, "ipv6:");
}

}  // namespace

absl::StatusOr<std::string> ChannelTarget(const std::string& server) {
  if (server.empty()) return absl::InvalidArgumentError("--server is empty");
  if (!absl::StrContains(server, ',')) return server;
  std::vector<std::string> addresses;
  for (absl::string_view part : absl::StrSplit(server, ',')) {
    part = absl::StripAsciiWhitespace(part);
    if (part.empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat("--server '", server, "' has an empty address in its list"));
    }
    // gRPC's static list target (ipv4:a:1,b:2) takes addresses only; names resolve through dns:.
    const size_t colon = part.rfind(':');
    in_addr ignored;
    if (colon == absl::string_view::npos ||
        inet_pton(AF_INET, std::string(part.substr(0, colon)).c_str(), &ignored) != 1) {
      return absl::InvalidArgumentError(absl::StrCat(
          "--server list entry '", part,
          "' is not IPv4:PORT; for host names use one dns:///NAME:PORT target that resolves to "
          "every replica"));
    }
    addresses.emplace_back(part);
  }
  return absl::StrCat("ipv4:", absl::StrJoin(addresses, ","));
}

absl::StatusOr<std::shared_ptr<grpc::Channel>> MakeChannel(
    const std::string& server, std::shared_ptr<grpc::ChannelCredentials> credentials,
    int channel_id) {
  absl::StatusOr<std::string> target = ChannelTarget(server);
  if (!target.ok()) return target.status();
  grpc::ChannelArguments args;
  if (!IsBalanced(server)) {
    args.SetLoadBalancingPolicyName("round_robin");
  } else {
    // Balanced over several replicas: each connection also watches the replica's health
    // (grpc.health.v1 Watch on the whole server), so a replica that turns NOT_SERVING (draining,
    // its session store away) leaves the rotation at once instead of when its listener closes.
    args.SetServiceConfigJSON(kBalancedServiceConfig);
  }
  args.SetInt("grpc.channel_id", channel_id);
  if (credentials == nullptr) credentials = grpc::InsecureChannelCredentials();
  return grpc::CreateCustomChannel(*target, credentials, args);
}

}  // namespace vts::client
