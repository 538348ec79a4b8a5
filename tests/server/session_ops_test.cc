// File: session_ops_test.cc
// The service's deadline policy, without a network in between (over gRPC the client's own timer
// and the millisecond rounding of the propagated deadline blur it): a call nobody waits for is
// refused, and a plan gets the remaining time minus a reserve of a fifth, at most 5 ms, or is
// refused when under 1 ms would be left (UsablePlanTime, pure, so the arithmetic is exact).
#include "server/session_ops.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <memory>

namespace vts::server {
namespace {

using ::testing::HasSubstr;
using std::chrono::milliseconds;
using std::chrono::steady_clock;
using std::chrono::system_clock;

// A real session on the Floor Positioning oracle, as Reset makes it.
std::unique_ptr<Session> OracleSession() {
  for (const ModelSource& source : ListModelSources("")) {
    if (source.name != "floor/oracle") continue;
    absl::StatusOr<ModelEntry> entry = LoadAndWarm(source);
    EXPECT_TRUE(entry.ok()) << entry.status();
    auto session = std::make_unique<Session>();
    absl::StatusOr<std::unique_ptr<agent::Agent>> agent =
        MakeSessionAgent(*entry, {}, agent::AgentOptions{}, 1);
    EXPECT_TRUE(agent.ok()) << agent.status();
    session->agent = std::move(*agent);
    return session;
  }
  ADD_FAILURE() << "no floor/oracle model source";
  return nullptr;
}

TEST(CheckStillWantedTest, RefusesAPassedDeadlineAndACancelledCall) {
  EXPECT_TRUE(CheckStillWanted(system_clock::time_point::max(), nullptr).ok());
  EXPECT_TRUE(CheckStillWanted(system_clock::now() + std::chrono::seconds(10), nullptr).ok());

  const absl::Status late = CheckStillWanted(system_clock::now() - milliseconds(1), nullptr);
  EXPECT_EQ(late.code(), absl::StatusCode::kDeadlineExceeded);
  EXPECT_THAT(late.message(), HasSubstr("deadline passed"));

  std::atomic<bool> cancelled{true};
  const absl::Status gone = CheckStillWanted(system_clock::time_point::max(), &cancelled);
  EXPECT_EQ(gone.code(), absl::StatusCode::kCancelled);
  cancelled = false;
  EXPECT_TRUE(CheckStillWanted(system_clock::time_point::max(), &cancelled).ok());
}

TEST(PreparePlanTest, NoDeadlineMeansNoStopTime) {
  std::unique_ptr<Session> session = OracleSession();
  ASSERT_NE(session, nullptr);
  absl::StatusOr<PlanSetup> setup =
      PreparePlan(*session, {}, system_clock::time_point::max(), nullptr);
  ASSERT_TRUE(setup.ok()) << setup.status();
  EXPECT_FALSE(setup->stop.has_deadline());
  EXPECT_FALSE(setup->override_options.has_value());
}

TEST(UsablePlanTimeTest, KeepsAFifthForTheReplyAtMostFiveMilliseconds) {
  using std::chrono::microseconds;
  EXPECT_EQ(*UsablePlanTime(microseconds(10000)), microseconds(8000));    // reserve 2 ms
  EXPECT_EQ(*UsablePlanTime(microseconds(25000)), microseconds(20000));   // reserve 5 ms
  EXPECT_EQ(*UsablePlanTime(microseconds(100000)), microseconds(95000));  // capped at 5 ms
  EXPECT_EQ(*UsablePlanTime(microseconds(1249)), microseconds(1000));     // just enough
  const absl::StatusOr<microseconds> too_short = UsablePlanTime(microseconds(1248));
  EXPECT_EQ(too_short.status().code(), absl::StatusCode::kDeadlineExceeded);
  EXPECT_THAT(too_short.status().message(),
              HasSubstr("leaves 1248 us; planning needs at least 1000 us"));
  EXPECT_EQ(UsablePlanTime(microseconds(-3)).status().code(), absl::StatusCode::kDeadlineExceeded);
}

TEST(PreparePlanTest, StopsTheSearchBeforeTheDeadline) {
  std::unique_ptr<Session> session = OracleSession();
  ASSERT_NE(session, nullptr);
  const steady_clock::time_point before = steady_clock::now();
  absl::StatusOr<PlanSetup> setup =
      PreparePlan(*session, {}, system_clock::now() + std::chrono::seconds(10), nullptr);
  const steady_clock::time_point after = steady_clock::now();
  ASSERT_TRUE(setup.ok()) << setup.status();
  ASSERT_TRUE(setup->stop.has_deadline());
  // 10 s left: the search stops 5 ms before the client's deadline, which lies 10 s after a
  // moment between `before` and the call (the lower bound allows 5 ms for clock-rate noise).
  EXPECT_LE(setup->stop.deadline(), after + std::chrono::milliseconds(9995));
  EXPECT_GE(setup->stop.deadline(), before + std::chrono::milliseconds(9990));
}

TEST(PreparePlanTest, RefusesADeadlineThatLeavesUnderAMillisecondToPlan) {
  std::unique_ptr<Session> session = OracleSession();
  ASSERT_NE(session, nullptr);
  // At most 1.2 ms left: after the reserve (a fifth) under 1 ms would be left to search.
  const absl::StatusOr<PlanSetup> setup =
      PreparePlan(*session, {}, system_clock::now() + std::chrono::microseconds(1200), nullptr);
  EXPECT_EQ(setup.status().code(), absl::StatusCode::kDeadlineExceeded);
  EXPECT_THAT(setup.status().message(), HasSubstr("planning needs at least 1000 us"));
}

TEST(PreparePlanTest, RejectsSettingsBeyondLimitsBeforeLookingAtTheClock) {
  std::unique_ptr<Session> session = OracleSession();
  ASSERT_NE(session, nullptr);
  v1::PlannerSettings settings;
  settings.set_queries(-5);
  const absl::StatusOr<PlanSetup> setup =
      PreparePlan(*session, settings, system_clock::time_point::max(), nullptr);
  EXPECT_EQ(setup.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(setup.status().message(), HasSubstr("settings"));
}

}  // namespace
}  // namespace vts::server
