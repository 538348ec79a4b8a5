// File: status_convert_test.cc
// The code table: every absl code survives the trip to gRPC and back (only kUnknown, which the
// server never sends, becomes INTERNAL), and the names in metric labels and load reports are the
// canonical upper-case ones.
#include "wire/status_convert.h"

#include <gtest/gtest.h>

namespace vts::wire {
namespace {

TEST(StatusConvertTest, EveryCodeRoundTrips) {
  for (int c = 1; c <= 16; ++c) {
    const auto code = static_cast<absl::StatusCode>(c);
    if (code == absl::StatusCode::kUnknown) continue;
    const absl::Status back = ToAbslStatus(ToGrpcStatus(absl::Status(code, "m")));
    EXPECT_EQ(back.code(), code) << absl::StatusCodeToString(code);
    EXPECT_EQ(back.message(), "m");
  }
  EXPECT_EQ(ToGrpcCode(absl::StatusCode::kUnknown), grpc::StatusCode::INTERNAL);
  EXPECT_TRUE(ToAbslStatus(ToGrpcStatus(absl::OkStatus())).ok());
}

TEST(StatusConvertTest, NamesAreTheCanonicalOnes) {
  EXPECT_EQ(StatusCodeName(grpc::StatusCode::OK), "OK");
  EXPECT_EQ(StatusCodeName(grpc::StatusCode::UNKNOWN), "UNKNOWN");
  EXPECT_EQ(StatusCodeName(grpc::StatusCode::INVALID_ARGUMENT), "INVALID_ARGUMENT");
  EXPECT_EQ(StatusCodeName(grpc::StatusCode::RESOURCE_EXHAUSTED), "RESOURCE_EXHAUSTED");
  EXPECT_EQ(StatusCodeName(grpc::StatusCode::FAILED_PRECONDITION), "FAILED_PRECONDITION");
  EXPECT_EQ(StatusCodeName(grpc::StatusCode::UNAUTHENTICATED), "UNAUTHENTICATED");
}

}  // namespace
}  // namespace vts::wire
