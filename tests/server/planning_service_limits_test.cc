// File: planning_service_limits_test.cc
// The planning service under its limits and through its lifecycle: session cap and full queue
// (RESOURCE_EXHAUSTED), time budgets and client deadlines (truncated / DEADLINE_EXCEEDED with no
// change), health NOT_SERVING until warm, draining, idle expiry, and loading the shipped bundles.
// In-process server on 127.0.0.1; no timing asserts.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <limits>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <thread>

#include "server/auth.h"
#include "server/metrics_http.h"
#include "tests/server/rpc_helpers.h"
#include "tests/server/test_server.h"

namespace vts::server {
namespace {

using namespace testing;  // NOLINT: the test helpers

// Settings for a plan that runs until its time budget.
v1::PlannerSettings SlowPlan(int budget_ms) {
  v1::PlannerSettings slow;
  slow.set_queries(100000);
  slow.set_time_budget_ms(budget_ms);
  return slow;
}

// `n` new sessions, each with one observation, ready to plan.
std::vector<std::string> ObservedSessions(v1::PlannerService::Stub& stub, int n) {
  std::vector<std::string> ids;
  for (int i = 0; i < n; ++i) {
    ids.push_back(Reset(stub, i));
    EXPECT_TRUE(Observe(stub, ids.back(), std::nullopt, Vector(kObservation)).ok());
  }
  return ids;
}

// One thread per session, each making one `settings` plan into `results` (sized here); join them.
std::vector<std::thread> StartPlans(v1::PlannerService::Stub& stub,
                                    const std::vector<std::string>& ids,
                                    const v1::PlannerSettings& settings,
                                    std::vector<grpc::Status>& results) {
  results.resize(ids.size());
  std::vector<std::thread> threads;
  for (size_t i = 0; i < ids.size(); ++i) {
    threads.emplace_back([&stub, &settings, &results, id = ids[i], i] {
      v1::PlanResponse plan;
      results[i] = Plan(stub, id, &plan, settings);
    });
  }
  return threads;
}

TEST(PlanningServiceTest, SessionCapIsResourceExhausted) {
  auto options = InProcessServer::DefaultOptions();
  options.max_sessions = 2;
  InProcessServer server(options);
  auto& stub = server.stub();
  const std::string first = Reset(stub, 1);
  Reset(stub, 2);
  grpc::Status st;
  Reset(stub, 3, &st);
  ExpectCode(st, grpc::StatusCode::RESOURCE_EXHAUSTED, "session cap of 2");
  // Restarting an existing session is not a new one, and closing frees a slot.
  grpc::ClientContext ctx;
  v1::CloseSessionRequest close;
  close.set_session_id(first);
  v1::CloseSessionResponse closed;
  ASSERT_TRUE(stub.CloseSession(&ctx, close, &closed).ok());
  EXPECT_FALSE(Reset(stub, 4).empty());
}

// A Reset of a new floor/oracle session as the holder of `token`.
grpc::Status ResetAs(v1::PlannerService::Stub& stub, const std::string& token) {
  grpc::ClientContext ctx;
  ctx.AddMetadata("authorization", "Bearer " + token);
  v1::ResetRequest req;
  req.set_model("floor/oracle");
  v1::ResetResponse resp;
  return stub.Reset(&ctx, req, &resp);
}

TEST(PlanningServiceTest, EachTenantHasItsOwnSessionCapAndMetrics) {
  const std::string path = ::testing::TempDir() + "/tenant_tokens";
  std::ofstream(path) << "alpha-token-0123456789 alpha 1\nbeta-token-01234567890 beta\n";
  absl::StatusOr<std::unique_ptr<TokenTable>> tokens = TokenTable::Load(path);
  ASSERT_TRUE(tokens.ok()) << tokens.status();
  auto options = InProcessServer::DefaultOptions();
  options.tokens = tokens->get();
  options.max_sessions_per_tenant = 2;  // beta's; alpha's line gives 1
  InProcessServer server(options);
  auto& stub = server.stub();
  EXPECT_TRUE(ResetAs(stub, "alpha-token-0123456789").ok());
  ExpectCode(ResetAs(stub, "alpha-token-0123456789"), grpc::StatusCode::RESOURCE_EXHAUSTED,
             "tenant 'alpha' has its cap of 1 live sessions");
  // Alpha at its cap does not stop beta.
  EXPECT_TRUE(ResetAs(stub, "beta-token-01234567890").ok());
  EXPECT_TRUE(ResetAs(stub, "beta-token-01234567890").ok());
  const grpc::Status third = ResetAs(stub, "beta-token-01234567890");
  ExpectCode(third, grpc::StatusCode::RESOURCE_EXHAUSTED, "tenant 'beta' has its cap of 2");
  EXPECT_THAT(third.error_message(), ::testing::Not(HasSubstr("alpha")));
  EXPECT_EQ(server.service().sessions().Count().value_or(-1), 3);

  const HttpAnswer scrape =
      AnswerMetricsRequest("GET /metrics HTTP/1.1\r\n\r\n", *server.service().metrics().registry());
  ASSERT_EQ(scrape.code, 200);
  for (const char* series : {
           R"(vts_requests_total{code="OK",method="Reset",model="floor/oracle",tenant="alpha"} 1)",
           R"(vts_requests_total{code="RESOURCE_EXHAUSTED",method="Reset",model="floor/oracle",tenant="alpha"} 1)",
           R"(vts_requests_total{code="OK",method="Reset",model="floor/oracle",tenant="beta"} 2)",
           R"(vts_request_latency_seconds_count{method="Reset",model="floor/oracle",tenant="beta"} 3)",
           R"(vts_sessions_rejected_total{tenant="alpha"} 1)",
           R"(vts_sessions_rejected_total{tenant="beta"} 1)",
           R"(vts_sessions_active_by_model{model="floor/oracle"} 3)",
           "vts_sessions_active 3"}) {
    EXPECT_THAT(scrape.body, HasSubstr(series));
  }
}

TEST(PlanningServiceTest, SessionsByModelFollowResetsAndCloses) {
  InProcessServer server;
  auto& stub = server.stub();
  const std::string a = Reset(stub, 1);
  Reset(stub, 2);
  grpc::ClientContext ctx;
  v1::CloseSessionRequest close;
  close.set_session_id(a);
  v1::CloseSessionResponse closed;
  ASSERT_TRUE(stub.CloseSession(&ctx, close, &closed).ok());
  const HttpAnswer scrape =
      AnswerMetricsRequest("GET /metrics HTTP/1.1\r\n\r\n", *server.service().metrics().registry());
  // Without tokens every call is tenant "".
  EXPECT_THAT(scrape.body,
              HasSubstr(R"(vts_requests_total{code="OK",method="Reset",model="floor/oracle",tenant=""} 2)"));
  EXPECT_THAT(scrape.body, HasSubstr(R"(vts_sessions_active_by_model{model="floor/oracle"} 1)"));
  EXPECT_THAT(scrape.body, HasSubstr("vts_sessions_active 1"));
}

TEST(PlanningServiceTest, SessionCapIsCheckedBeforeQueueing) {
  // A Reset past the cap is refused for the cap, not queued behind planning work: with the only
  // worker busy and the queue full, it still gets "session cap", not "queue is full".
  auto options = InProcessServer::DefaultOptions();
  options.workers = 1;
  options.queue_capacity = 1;
  options.max_sessions = 2;
  InProcessServer server(options);
  auto& stub = server.stub();
  const v1::PlannerSettings slow = SlowPlan(500);
  const std::vector<std::string> ids = ObservedSessions(stub, 2);
  std::vector<grpc::Status> results;
  std::vector<std::thread> plans = StartPlans(stub, ids, slow, results);
  std::this_thread::sleep_for(std::chrono::milliseconds(150));  // one plan running, one queued
  grpc::Status st;
  Reset(stub, 3, &st);
  ExpectCode(st, grpc::StatusCode::RESOURCE_EXHAUSTED, "session cap of 2");
  for (auto& t : plans) t.join();
}

TEST(PlanningServiceTest, FullQueueIsResourceExhausted) {
  auto options = InProcessServer::DefaultOptions();
  options.workers = 1;
  options.queue_capacity = 1;
  InProcessServer server(options);
  auto& stub = server.stub();
  const v1::PlannerSettings slow = SlowPlan(400);
  const std::vector<std::string> ids = ObservedSessions(stub, 4);
  // One running + one queued at most: of four concurrent 400 ms plans at least two are refused.
  std::vector<grpc::Status> results;
  std::vector<std::thread> threads = StartPlans(stub, ids, slow, results);
  for (auto& t : threads) t.join();
  int ok = 0, exhausted = 0;
  for (const grpc::Status& st : results) {
    if (st.ok()) ++ok;
    if (st.error_code() == grpc::StatusCode::RESOURCE_EXHAUSTED) {
      ++exhausted;
      EXPECT_THAT(st.error_message(), HasSubstr("queue is full"));
    }
  }
  EXPECT_GE(ok, 1);
  EXPECT_GE(exhausted, 2);
  EXPECT_EQ(ok + exhausted, 4);
}

TEST(PlanningServiceTest, TimeBudgetTruncatesAndReportsIt) {
  InProcessServer server;
  auto& stub = server.stub();
  const std::string id = Reset(stub, 5);
  ASSERT_TRUE(Observe(stub, id, std::nullopt, Vector(kObservation)).ok());
  v1::PlannerSettings settings;
  settings.set_queries(100000);
  settings.set_particles_per_node(2000);
  settings.set_time_budget_ms(50);
  v1::PlanResponse plan;
  ASSERT_TRUE(Plan(stub, id, &plan, settings).ok());
  EXPECT_TRUE(plan.diagnostics().truncated());
  EXPECT_LT(plan.diagnostics().queries(), 100000);
}

TEST(PlanningServiceTest, ClientDeadlineIsHonoured) {
  auto options = InProcessServer::DefaultOptions();
  options.workers = 1;  // one FIFO worker: the belief read below runs after the refused call
  InProcessServer server(options);
  auto& stub = server.stub();
  const std::string id = Reset(stub, 5);
  ASSERT_TRUE(Observe(stub, id, std::nullopt, Vector(kObservation)).ok());
  const v1::GetBeliefResponse before = Belief(stub, id);
  {  // The deadline passes while the call waits for its session (held here, as a long call in
     // flight would hold it): the server refuses it when it gets the session, nothing changes.
     // (A deadline too short to reach the server cannot show this: the client gives up on its
     // own clock while the server, which sees the deadline rounded up, may still serve the call.)
    absl::StatusOr<SessionLease> busy = server.service().sessions().Acquire(id, "");
    ASSERT_TRUE(busy.ok()) << busy.status();
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::milliseconds(50));
    v1::ObserveAndPlanRequest req;
    req.set_session_id(id);
    req.set_executed_action(0);
    *req.mutable_observation() = Vector(kObservation);
    v1::ObserveAndPlanResponse resp;
    EXPECT_EQ(stub.ObserveAndPlan(&ctx, req, &resp).error_code(),
              grpc::StatusCode::DEADLINE_EXCEEDED);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // past the server's view too
  }
  ExpectSameBelief(before, Belief(stub, id));
  {  // A search far longer than the deadline is cut short and still answers in time.
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(2));
    v1::PlanRequest req;
    req.set_session_id(id);
    req.mutable_settings()->set_queries(100000);
    req.mutable_settings()->set_particles_per_node(5000);
    v1::PlanResponse resp;
    const grpc::Status st = stub.Plan(&ctx, req, &resp);
    // On a badly overloaded machine the reply itself may miss the deadline; never anything else.
    if (st.ok()) {
      EXPECT_TRUE(resp.diagnostics().truncated());
    } else {
      EXPECT_EQ(st.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED) << st.error_message();
    }
  }
}

TEST(PlanningServiceTest, HealthIsNotServingUntilModelsAreWarm) {
  InProcessServer server(InProcessServer::DefaultOptions(), /*load_models=*/false);
  const std::string planner = v1::PlannerService::service_full_name();
  EXPECT_EQ(server.Health(), grpc::health::v1::HealthCheckResponse::NOT_SERVING);
  EXPECT_EQ(server.Health(planner), grpc::health::v1::HealthCheckResponse::NOT_SERVING);
  grpc::Status st;
  Reset(server.stub(), 1, &st);
  ExpectCode(st, grpc::StatusCode::UNAVAILABLE, "warming");
  server.LoadModels();
  EXPECT_EQ(server.Health(), grpc::health::v1::HealthCheckResponse::SERVING);
  EXPECT_EQ(server.Health(planner), grpc::health::v1::HealthCheckResponse::SERVING);
  EXPECT_FALSE(Reset(server.stub(), 1).empty());
}

TEST(PlanningServiceTest, DrainingRefusesNewSessionsOnly) {
  InProcessServer server;
  auto& stub = server.stub();
  const std::string id = Reset(stub, 1);
  server.service().StartDraining();
  grpc::Status st;
  Reset(stub, 2, &st);
  ExpectCode(st, grpc::StatusCode::UNAVAILABLE, "draining");
  EXPECT_TRUE(Observe(stub, id, std::nullopt, Vector(kObservation)).ok());
}

TEST(PlanningServiceTest, IdleSessionsExpire) {
  auto options = InProcessServer::DefaultOptions();
  options.idle_timeout = std::chrono::milliseconds(1);
  InProcessServer server(options);
  const std::string id = Reset(server.stub(), 1);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  server.service().sessions().ExpireIdle();  // the background sweep may have been first
  EXPECT_EQ(server.service().sessions().Count().value_or(-1), 0);
  v1::PlanResponse plan;
  ExpectCode(Plan(server.stub(), id, &plan), grpc::StatusCode::NOT_FOUND, "expired");
}

TEST(PlanningServiceTest, SessionsGetTheirDomainsTunedSettings) {
  InProcessServer server(InProcessServer::DefaultOptions(), /*load_models=*/false);
  server.LoadModels(VTS_SOURCE_DIR "/models");
  const auto reset = [&](const std::string& model, const v1::PlannerSettings& settings) {
    return NewSession(server.stub(), model, settings);
  };
  EXPECT_EQ(reset("floor/oracle", {}).settings().max_backup(), 0.0);   // the spec's mean
  EXPECT_EQ(reset("floor/oracle", {}).filter().min_proposals(), 0);   // the spec's schedule
  EXPECT_EQ(reset("lightdark/v3", {}).settings().max_backup(), 0.75);  // tuned (docs/lightdark-learned.md)
  EXPECT_EQ(reset("lightdark/v3", {}).filter().min_proposals(), 3);
  v1::PlannerSettings mean;
  mean.set_max_backup(0.0);
  EXPECT_EQ(reset("lightdark/v3", mean).settings().max_backup(), 0.0);  // a request overrides it
  EXPECT_EQ(reset("lightdark/v3", mean).settings().queries(), 100);
  // The filter settings a bundle brings are shown, and a request may change them.
  const v1::ResetResponse v3 = reset("floor/v3", {});
  EXPECT_EQ(v3.filter().hold_goal_particles(), 1);
  EXPECT_TRUE(v3.filter().mirrored_start());
  EXPECT_EQ(v3.filter().reseed_below(), -2.5);
  EXPECT_EQ(reset("floor/v1", {}).filter().reseed_below(), -std::numeric_limits<double>::infinity());
  EXPECT_TRUE(reset("lightdark/v4", {}).settings().reward_ordered_widening());
  EXPECT_EQ(reset("lightdark/v4", {}).filter().roughening(), 0.05);
  v1::FilterSettings spec_start;
  spec_start.set_mirrored_start(false);
  EXPECT_FALSE(NewSession(server.stub(), "floor/v3", {}, spec_start).filter().mirrored_start());
}

// A filter setting the model's domain cannot honour is refused at Reset, and no session starts.
TEST(PlanningServiceTest, ResetRefusesAMirroredStartWithoutAMirror) {
  InProcessServer server(InProcessServer::DefaultOptions(), /*load_models=*/false);
  server.LoadModels(VTS_SOURCE_DIR "/models");
  const int64_t before = server.service().sessions().Count().value_or(-1);
  grpc::ClientContext ctx;
  v1::ResetRequest req;
  req.set_model("lightdark/v4");
  req.mutable_filter()->set_mirrored_start(true);
  v1::ResetResponse resp;
  ExpectCode(server.stub().Reset(&ctx, req, &resp), grpc::StatusCode::INVALID_ARGUMENT,
             "mirrored_start: domain 'lightdark' has no mirror symmetry");
  EXPECT_TRUE(resp.session_id().empty());
  EXPECT_EQ(server.service().sessions().Count().value_or(-1), before);
}

// The image must have the session's model's shape before it is decoded: a few hundred bytes that
// declare 30000x30000 pixels (8 GB decoded) are refused at once and the session keeps working.
TEST(PlanningServiceTest, ImageSessionsRefuseAHugeDeclaredImageBeforeDecoding) {
  InProcessServer server(InProcessServer::DefaultOptions(), /*load_models=*/false);
  server.LoadModels(VTS_SOURCE_DIR "/models");
  auto& stub = server.stub();
  const std::string id = NewSession(stub, "lightdark/v3").session_id();
  ASSERT_FALSE(id.empty());
  std::vector<uchar> bytes;
  ASSERT_TRUE(cv::imencode(".png", cv::Mat(32, 32, CV_8UC3, cv::Scalar(40, 80, 120)), bytes));
  const std::string png(bytes.begin(), bytes.end());
  std::string bomb = png;
  const char huge[4] = {0, 0, 0x75, 0x30};
  bomb.replace(16, 4, huge, 4);
  bomb.replace(20, 4, huge, 4);
  v1::Observation observation;
  observation.mutable_image()->set_encoding(v1::Image::PNG);
  observation.mutable_image()->set_data(bomb);
  ExpectCode(Observe(stub, id, std::nullopt, observation), grpc::StatusCode::INVALID_ARGUMENT,
             "header declares 30000x30000x3 with 8-bit samples; the model takes 32x32x3");
  observation.mutable_image()->set_data(png);
  const grpc::Status st = Observe(stub, id, std::nullopt, observation);
  EXPECT_TRUE(st.ok()) << st.error_message();
}

TEST(PlanningServiceTest, ServesTheShippedBundles) {
  const std::vector<ModelSource> sources = ListModelSources(VTS_SOURCE_DIR "/models");
  ASSERT_FALSE(sources.empty());
  EXPECT_EQ(sources.front().name, "floor/oracle");
  if (sources.size() == 1) GTEST_SKIP() << "no bundles under models/";
  for (const ModelSource& source : sources) {
    absl::StatusOr<ModelEntry> entry = LoadAndWarm(source);
    EXPECT_TRUE(entry.ok()) << source.name << ": " << entry.status();
  }
}

}  // namespace
}  // namespace vts::server
