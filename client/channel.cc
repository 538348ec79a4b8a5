// File: channel.cc
#include "client/channel.h"

#include <arpa/inet.h>
#include <grpcpp/support/client_interceptor.h>

#include <vector>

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

namespace {

// Adds the token to each call's metadata. An interceptor rather than call credentials, which gRPC
// sends only over TLS, while a loopback server may take tokens in plaintext.
class BearerTokenInterceptor final : public grpc::experimental::Interceptor {
 public:
  explicit BearerTokenInterceptor(const std::string& header) : header_(header) {}
  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    if (methods->QueryInterceptionHookPoint(
            grpc::experimental::InterceptionHookPoints::PRE_SEND_INITIAL_METADATA)) {
      methods->GetSendInitialMetadata()->insert({"authorization", header_});
    }
    methods->Proceed();
  }

 private:
  const std::string& header_;  // owned by the factory, which the channel keeps
};

class BearerTokenFactory final : public grpc::experimental::ClientInterceptorFactoryInterface {
 public:
  explicit BearerTokenFactory(const std::string& token) : header_("Bearer " + token) {}
  grpc::experimental::Interceptor* CreateClientInterceptor(
      grpc::experimental::ClientRpcInfo*) override {
    return new BearerTokenInterceptor(header_);
  }

 private:
  const std::string header_;
};

}  // namespace

absl::StatusOr<std::shared_ptr<grpc::Channel>> MakeChannel(
    const std::string& server, std::shared_ptr<grpc::ChannelCredentials> credentials,
    int channel_id, const std::string& bearer_token) {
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
  if (bearer_token.empty()) return grpc::CreateCustomChannel(*target, credentials, args);
  std::vector<std::unique_ptr<grpc::experimental::ClientInterceptorFactoryInterface>> interceptors;
  interceptors.push_back(std::make_unique<BearerTokenFactory>(bearer_token));
  return grpc::experimental::CreateCustomChannelWithInterceptors(*target, credentials, args,
                                                                 std::move(interceptors));
}

}  // namespace vts::client
