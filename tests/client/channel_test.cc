// File: channel_test.cc
// How client binaries reach servers: the --server forms, which failures are retried, and balanced
// channels leaving a replica whose health turns NOT_SERVING while it still answers calls.
#include "client/channel.h"

#include <gtest/gtest.h>

#include <fstream>
#include <thread>

#include "client/retry.h"
#include "server/auth.h"
#include "tests/server/test_server.h"

namespace vts::client {
namespace {

using server::testing::InProcessServer;

TEST(ChannelTargetTest, OneAddressIsUsedAsGiven) {
  EXPECT_EQ(*ChannelTarget("127.0.0.1:5"), "127.0.0.1:5");
  EXPECT_EQ(*ChannelTarget("dns:///vts.example:50051"), "dns:///vts.example:50051");
}

TEST(ChannelTargetTest, AListBecomesOneIpv4Target) {
  EXPECT_EQ(*ChannelTarget("127.0.0.1:5, 10.0.0.2:6"), "ipv4:127.0.0.1:5,10.0.0.2:6");
}

TEST(ChannelTargetTest, BadListsSayWhichEntry) {
  EXPECT_EQ(ChannelTarget("").status().code(), absl::StatusCode::kInvalidArgument);
  const absl::Status empty = ChannelTarget("127.0.0.1:5,,127.0.0.1:6").status();
  EXPECT_EQ(empty.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(empty.message().find("empty address"), absl::string_view::npos) << empty;
  const absl::Status name = ChannelTarget("127.0.0.1:5,replica2:6").status();
  EXPECT_EQ(name.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(name.message().find("'replica2:6'"), absl::string_view::npos) << name;
}

TEST(ChannelTest, ABearerTokenGoesWithEveryCall) {
  const std::string path = ::testing::TempDir() + "/channel_tokens";
  std::ofstream(path) << "client-token-0123456789 robots\n";
  absl::StatusOr<std::unique_ptr<server::TokenTable>> tokens = server::TokenTable::Load(path);
  ASSERT_TRUE(tokens.ok()) << tokens.status();
  auto options = InProcessServer::DefaultOptions();
  options.tokens = tokens->get();
  InProcessServer server(options);
  for (const auto& [token, code] : {std::pair<std::string, grpc::StatusCode>{"", grpc::UNAUTHENTICATED},
                                    {"wrong-token-0123456789", grpc::UNAUTHENTICATED},
                                    {"client-token-0123456789", grpc::OK}}) {
    absl::StatusOr<std::shared_ptr<grpc::Channel>> channel =
        MakeChannel(server.address(), nullptr, 0, token);
    ASSERT_TRUE(channel.ok());
    auto stub = v1::PlannerService::NewStub(*channel);
    for (int call = 0; call < 2; ++call) {  // every call, not only the first
      grpc::ClientContext ctx;
      v1::ListModelsResponse resp;
      EXPECT_EQ(stub->ListModels(&ctx, v1::ListModelsRequest(), &resp).error_code(), code)
          << "token '" << token << "', call " << call;
    }
  }
}

TEST(RetryTest, OnlyFailuresOfCallsThatDidNotRunAreRetried) {
  EXPECT_TRUE(IsRetryable(grpc::StatusCode::UNAVAILABLE));
  EXPECT_TRUE(IsRetryable(grpc::StatusCode::ABORTED));
  // A server that stops cancels the calls it had queued; ours never cancel their own.
  EXPECT_TRUE(IsRetryable(grpc::StatusCode::CANCELLED));
  for (grpc::StatusCode code :
       {grpc::StatusCode::INVALID_ARGUMENT, grpc::StatusCode::NOT_FOUND,
        grpc::StatusCode::FAILED_PRECONDITION, grpc::StatusCode::DEADLINE_EXCEEDED,
        grpc::StatusCode::UNKNOWN, grpc::StatusCode::RESOURCE_EXHAUSTED}) {
    EXPECT_FALSE(IsRetryable(code)) << code;
  }
}

TEST(RetryTest, RetriesUntilSuccessAndCountsThem) {
  const RetryPolicy policy{.max_retries = 5, .initial = std::chrono::milliseconds(1),
                           .max = std::chrono::milliseconds(2)};
  int attempts = 0, retries = 0;
  const grpc::Status status = WithRetries(
      policy,
      [&] {
        return ++attempts < 3 ? grpc::Status(grpc::StatusCode::CANCELLED, "server stopping")
                              : grpc::Status::OK;
      },
      &retries);
  EXPECT_TRUE(status.ok());
  EXPECT_EQ(attempts, 3);
  EXPECT_EQ(retries, 2);
}

TEST(RetryTest, GivesUpAfterMaxRetriesWithTheLastStatus) {
  const RetryPolicy policy{.max_retries = 2, .initial = std::chrono::milliseconds(1),
                           .max = std::chrono::milliseconds(1)};
  int attempts = 0;
  const grpc::Status status = WithRetries(policy, [&] {
    ++attempts;
    return grpc::Status(grpc::StatusCode::UNAVAILABLE, "down");
  });
  EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_EQ(attempts, 3);
}

TEST(RetryTest, APermanentErrorIsReturnedAtOnce) {
  int attempts = 0;
  const grpc::Status status = WithRetries(RetryPolicy{}, [&] {
    ++attempts;
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "bad");
  });
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(attempts, 1);
}

int Sessions(InProcessServer& server) { return *server.service().sessions().Count(); }

// Each Reset creates a session on the replica that answered it, so session counts show where the
// balanced channel sent its calls.
TEST(BalancedChannelTest, LeavesAReplicaThatReportsNotServing) {
  server::ServiceOptions options = InProcessServer::DefaultOptions();
  options.max_sessions = 1000;
  InProcessServer serving(options), lame_duck(options);
  auto channel = MakeChannel(serving.address() + "," + lame_duck.address());
  ASSERT_TRUE(channel.ok()) << channel.status();
  auto stub = v1::PlannerService::NewStub(*channel);
  const auto reset = [&] {
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
    v1::ResetRequest req;
    req.set_model("floor/oracle");
    v1::ResetResponse resp;
    const grpc::Status st = stub->Reset(&ctx, req, &resp);
    ASSERT_TRUE(st.ok()) << st.error_message();
  };
  // Both replicas get calls once both connections are up (bounded: round robin over two).
  for (int i = 0; i < 400 && (Sessions(serving) == 0 || Sessions(lame_duck) == 0); ++i) reset();
  ASSERT_GT(Sessions(lame_duck), 0) << "the channel never reached the second replica";

  lame_duck.SetServing(false);
  // The health watch brings NOT_SERVING to the channel shortly after; from then on no call may
  // reach that replica, although it would still answer. Poll in batches until a whole batch
  // stayed away from it.
  bool left = false;
  for (int batch = 0; batch < 200 && !left; ++batch) {
    const int before = Sessions(lame_duck);
    for (int i = 0; i < 10; ++i) reset();
    left = Sessions(lame_duck) == before;
    if (!left) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_TRUE(left) << "calls kept reaching the NOT_SERVING replica";
  const int parked = Sessions(lame_duck);
  for (int i = 0; i < 40; ++i) reset();
  EXPECT_EQ(Sessions(lame_duck), parked);

  lame_duck.SetServing(true);  // and it comes back into the rotation by itself
  for (int i = 0; i < 400 && Sessions(lame_duck) == parked; ++i) reset();
  EXPECT_GT(Sessions(lame_duck), parked);
}

}  // namespace
}  // namespace vts::client
