// File: planning_service_test.cc
// Every RPC of vts.v1.PlannerService against an in-process server on 127.0.0.1: the happy path and
// each bad input with its status code, a clear message and no change to the session (GetBelief
// before/after, and a twin session that must keep planning identically). Limits, deadlines and
// lifecycle: planning_service_limits_test.cc. No timing asserts.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "tests/server/rpc_helpers.h"
#include "tests/server/test_server.h"

namespace vts::server {
namespace {

using namespace testing;  // NOLINT: the test helpers

TEST(PlanningServiceTest, ListModelsServesTheOracle) {
  InProcessServer server;
  grpc::ClientContext ctx;
  v1::ListModelsResponse resp;
  ASSERT_TRUE(server.stub().ListModels(&ctx, {}, &resp).ok());
  ASSERT_EQ(resp.models_size(), 1);
  EXPECT_EQ(resp.models(0).name(), "floor/oracle");
  EXPECT_EQ(resp.models(0).num_actions(), 8);
  EXPECT_EQ(resp.models(0).observation_dim(), 4);
}

TEST(PlanningServiceTest, EveryRpcOnTheHappyPath) {
  InProcessServer server;
  auto& stub = server.stub();
  const std::string id = Reset(stub, 7);
  ASSERT_FALSE(id.empty());
  ASSERT_TRUE(Observe(stub, id, std::nullopt, Vector(kObservation)).ok());
  v1::PlanResponse plan;
  ASSERT_TRUE(Plan(stub, id, &plan).ok());
  EXPECT_GE(plan.action(), 0);
  EXPECT_LT(plan.action(), 8);
  EXPECT_EQ(plan.action_vector_size(), 2);
  EXPECT_EQ(plan.diagnostics().queries(), 100);
  EXPECT_GT(plan.diagnostics().belief_nodes(), 1);
  EXPECT_FALSE(plan.diagnostics().root_actions().empty());
  EXPECT_FALSE(plan.diagnostics().truncated());
  // The model's share of the search is timed apart (every simulation calls G and Z).
  EXPECT_GT(plan.diagnostics().inference_ms(), 0.0);
  EXPECT_LE(plan.diagnostics().inference_ms(), plan.diagnostics().elapsed_ms());

  grpc::ClientContext ctx;
  v1::ObserveAndPlanRequest req;
  req.set_session_id(id);
  req.set_executed_action(plan.action());
  *req.mutable_observation() = Vector(kObservation);
  v1::ObserveAndPlanResponse both;
  ASSERT_TRUE(stub.ObserveAndPlan(&ctx, req, &both).ok());
  EXPECT_EQ(both.observe().step(), 1);
  EXPECT_EQ(both.observe().belief_mean_size(), 2);
  EXPECT_GT(both.observe().inference_ms(), 0.0);
  EXPECT_LE(both.observe().inference_ms(), both.observe().update_ms());

  const v1::GetBeliefResponse belief = Belief(stub, id);
  EXPECT_EQ(belief.step(), 1);
  EXPECT_EQ(belief.num_particles(), 100);
  EXPECT_EQ(belief.states_size(), 200);
  double total = 0;
  for (float w : belief.weights()) total += w;
  EXPECT_NEAR(total, 1.0, 1e-4);

  // Restarting keeps the id and starts a fresh belief.
  grpc::ClientContext reset_ctx;
  v1::ResetRequest restart;
  restart.set_model("floor/oracle");
  restart.set_session_id(id);
  v1::ResetResponse restarted;
  ASSERT_TRUE(stub.Reset(&reset_ctx, restart, &restarted).ok());
  EXPECT_EQ(restarted.session_id(), id);
  EXPECT_EQ(Belief(stub, id).step(), 0);

  grpc::ClientContext close_ctx;
  v1::CloseSessionRequest close;
  close.set_session_id(id);
  v1::CloseSessionResponse closed;
  ASSERT_TRUE(stub.CloseSession(&close_ctx, close, &closed).ok());
  v1::PlanResponse gone;
  ExpectCode(Plan(stub, id, &gone), grpc::StatusCode::NOT_FOUND, "does not exist");
}

TEST(PlanningServiceTest, ResetReportsTheSessionsSettings) {
  InProcessServer server;
  v1::PlannerSettings asked;
  asked.set_queries(250);
  v1::FilterSettings asked_filter;
  asked_filter.set_num_particles(300);
  const v1::ResetResponse resp = NewSession(server.stub(), "floor/oracle", asked, asked_filter);
  const v1::PlannerSettings& s = resp.settings();
  EXPECT_EQ(s.queries(), 250);                       // asked for
  EXPECT_EQ(resp.filter().num_particles(), 300);     // asked for
  EXPECT_EQ(s.exploration(), 10.0);                  // the paper's c
  EXPECT_EQ(s.max_backup(), 0.0);                    // Floor Positioning's tuned backup: the mean
  EXPECT_EQ(s.particles_per_node(), 100);
  EXPECT_EQ(resp.filter().min_proposals(), 0);
  // What a client needs to build observations: Floor's state (x, y), no image, the 8 compass
  // moves of 0.05 per axis numbered counter-clockwise from east (E, NE, N, ...).
  EXPECT_EQ(resp.state_dim(), 2);
  EXPECT_EQ(resp.image_height(), 0);
  ASSERT_EQ(resp.action_vectors_size(), 8);
  EXPECT_FLOAT_EQ(resp.action_vectors(0).values(0), 0.05f);
  EXPECT_FLOAT_EQ(resp.action_vectors(0).values(1), 0.0f);
  EXPECT_FLOAT_EQ(resp.action_vectors(1).values(0), 0.05f);
  EXPECT_FLOAT_EQ(resp.action_vectors(1).values(1), 0.05f);
  EXPECT_FLOAT_EQ(resp.action_vectors(2).values(0), 0.0f);
  EXPECT_FLOAT_EQ(resp.action_vectors(2).values(1), 0.05f);
}

TEST(PlanningServiceTest, UnknownSessionIsNotFoundForEveryRpc) {
  InProcessServer server;
  auto& stub = server.stub();
  ExpectCode(Observe(stub, "nope", std::nullopt, Vector(kObservation)), grpc::StatusCode::NOT_FOUND,
             "'nope'");
  v1::PlanResponse plan;
  ExpectCode(Plan(stub, "nope", &plan), grpc::StatusCode::NOT_FOUND, "'nope'");
  {
    grpc::ClientContext ctx;
    v1::ObserveAndPlanRequest req;
    req.set_session_id("nope");
    *req.mutable_observation() = Vector(kObservation);
    v1::ObserveAndPlanResponse resp;
    ExpectCode(stub.ObserveAndPlan(&ctx, req, &resp), grpc::StatusCode::NOT_FOUND, "'nope'");
  }
  {
    grpc::ClientContext ctx;
    v1::GetBeliefRequest req;
    req.set_session_id("nope");
    v1::GetBeliefResponse resp;
    ExpectCode(stub.GetBelief(&ctx, req, &resp), grpc::StatusCode::NOT_FOUND, "'nope'");
  }
  {
    grpc::ClientContext ctx;
    v1::CloseSessionRequest req;
    req.set_session_id("nope");
    v1::CloseSessionResponse resp;
    ExpectCode(stub.CloseSession(&ctx, req, &resp), grpc::StatusCode::NOT_FOUND, "'nope'");
  }
  {
    grpc::ClientContext ctx;
    v1::ResetRequest req;
    req.set_model("floor/oracle");
    req.set_session_id("nope");
    v1::ResetResponse resp;
    ExpectCode(stub.Reset(&ctx, req, &resp), grpc::StatusCode::NOT_FOUND, "'nope'");
  }
}

TEST(PlanningServiceTest, BadInputsAreRejectedAndChangeNothing) {
  InProcessServer server;
  auto& stub = server.stub();
  // `twin` gets exactly the good requests of `id`; both must plan identically at the end, which
  // proves the rejected requests left belief and random state alone.
  const std::string id = Reset(stub, 11), twin = Reset(stub, 11);
  for (const std::string& s : {id, twin}) {
    ASSERT_TRUE(Observe(stub, s, std::nullopt, Vector(kObservation)).ok());
  }
  const v1::GetBeliefResponse before = Belief(stub, id);

  ExpectCode(Observe(stub, id, 0, Vector({1.0f, 0.25f, 1.0f})), grpc::StatusCode::INVALID_ARGUMENT,
             "3 values");
  ExpectCode(Observe(stub, id, 0, Vector({1.0f, NAN, 1.0f, 0.25f})),
             grpc::StatusCode::INVALID_ARGUMENT, "not finite");
  ExpectCode(Observe(stub, id, 8, Vector(kObservation)), grpc::StatusCode::INVALID_ARGUMENT,
             "action 8 is out of range");
  ExpectCode(Observe(stub, id, -1, Vector(kObservation)), grpc::StatusCode::INVALID_ARGUMENT,
             "out of range");
  ExpectCode(Observe(stub, id, 0, v1::Observation()), grpc::StatusCode::INVALID_ARGUMENT,
             "observation: is missing");
  v1::Observation garbage;
  garbage.mutable_image()->set_encoding(v1::Image::PNG);
  garbage.mutable_image()->set_data("definitely not a png");
  ExpectCode(Observe(stub, id, 0, garbage), grpc::StatusCode::INVALID_ARGUMENT,
             "observation.image: the model takes vector observations of 4 values");

  v1::PlanResponse plan;
  v1::PlannerSettings too_many;
  too_many.set_queries(1000000);
  ExpectCode(Plan(stub, id, &plan, too_many), grpc::StatusCode::INVALID_ARGUMENT, "max_queries");
  v1::PlannerSettings nan_budget;
  nan_budget.set_time_budget_ms(NAN);
  ExpectCode(Plan(stub, id, &plan, nan_budget), grpc::StatusCode::INVALID_ARGUMENT,
             "settings.time_budget_ms");
  v1::PlannerSettings threads;
  threads.set_threads(9);  // beyond PlannerOptions::kMaxThreads
  ExpectCode(Plan(stub, id, &plan, threads), grpc::StatusCode::INVALID_ARGUMENT,
             "settings.threads");
  threads.set_threads(2);  // beyond this server's --search_threads 1
  ExpectCode(Plan(stub, id, &plan, threads), grpc::StatusCode::INVALID_ARGUMENT,
             "settings.threads: is 2; this server plans with at most 1");
  {  // ObserveAndPlan with bad settings must not apply its (valid) observation either.
    grpc::ClientContext ctx;
    v1::ObserveAndPlanRequest req;
    req.set_session_id(id);
    req.set_executed_action(0);
    *req.mutable_observation() = Vector(kObservation);
    req.mutable_settings()->set_exploration(-1);
    v1::ObserveAndPlanResponse resp;
    ExpectCode(stub.ObserveAndPlan(&ctx, req, &resp), grpc::StatusCode::INVALID_ARGUMENT,
               "exploration");
  }
  ExpectSameBelief(before, Belief(stub, id));

  v1::PlanResponse a, b;
  ASSERT_TRUE(Plan(stub, id, &a).ok());
  ASSERT_TRUE(Plan(stub, twin, &b).ok());
  EXPECT_EQ(a.action(), b.action());
  EXPECT_EQ(a.diagnostics().root_actions(0).q(), b.diagnostics().root_actions(0).q());
}

TEST(PlanningServiceTest, ResetValidatesModelSettingsAndTask) {
  InProcessServer server;
  auto& stub = server.stub();
  grpc::Status st;
  v1::PlannerSettings settings;
  v1::FilterSettings filter;
  filter.set_num_particles(20000);
  Reset(stub, 1, &st, settings, filter);
  ExpectCode(st, grpc::StatusCode::INVALID_ARGUMENT, "filter.num_particles");
  settings.set_max_depth(1000);
  Reset(stub, 1, &st, settings);
  ExpectCode(st, grpc::StatusCode::INVALID_ARGUMENT, "max_depth");
  settings.Clear();
  settings.set_threads(2);  // beyond this server's --search_threads 1
  Reset(stub, 1, &st, settings);
  ExpectCode(st, grpc::StatusCode::INVALID_ARGUMENT, "settings.threads");
  {
    grpc::ClientContext ctx;
    v1::ResetRequest req;
    req.set_model("floor/missing");
    v1::ResetResponse resp;
    ExpectCode(stub.Reset(&ctx, req, &resp), grpc::StatusCode::INVALID_ARGUMENT, "floor/oracle");
  }
  {
    grpc::ClientContext ctx;
    v1::ResetRequest req;
    req.set_model("floor/oracle");
    req.mutable_task()->add_extra_traps()->set_x(1.0f);  // neither radius nor size
    v1::ResetResponse resp;
    ExpectCode(stub.Reset(&ctx, req, &resp), grpc::StatusCode::INVALID_ARGUMENT,
               "task.extra_traps[0]");
  }
  EXPECT_EQ(server.service().sessions().Count().value_or(-1), 0);
}

// --search_threads is the sessions' default and their cap. Two sessions of one seed on 2 threads
// plan alike, and a session may still ask for 1.
TEST(PlanningServiceTest, SearchThreadsDefaultToTheServersAndPlanDeterministically) {
  ServiceOptions options = InProcessServer::DefaultOptions();
  options.search_threads = 2;
  InProcessServer server(options);
  auto& stub = server.stub();
  EXPECT_EQ(NewSession(stub, "floor/oracle").settings().threads(), 2);
  v1::PlannerSettings one;
  one.set_threads(1);
  EXPECT_EQ(NewSession(stub, "floor/oracle", one).settings().threads(), 1);
  const std::string id = Reset(stub, 5), twin = Reset(stub, 5);
  v1::PlanResponse a, b;
  for (const std::string& s : {id, twin}) {
    ASSERT_TRUE(Observe(stub, s, std::nullopt, Vector(kObservation)).ok());
  }
  ASSERT_TRUE(Plan(stub, id, &a).ok());
  ASSERT_TRUE(Plan(stub, twin, &b).ok());
  EXPECT_EQ(a.action(), b.action());
  EXPECT_EQ(a.diagnostics().queries(), 100);
  ASSERT_EQ(a.diagnostics().root_actions_size(), b.diagnostics().root_actions_size());
  for (int i = 0; i < a.diagnostics().root_actions_size(); ++i) {
    EXPECT_EQ(a.diagnostics().root_actions(i).q(), b.diagnostics().root_actions(i).q());
    EXPECT_EQ(a.diagnostics().root_actions(i).visits(), b.diagnostics().root_actions(i).visits());
  }
  v1::PlannerSettings three;
  three.set_threads(3);
  ExpectCode(Plan(stub, id, &a, three), grpc::StatusCode::INVALID_ARGUMENT, "settings.threads");
}

TEST(PlanningServiceTest, LaterObservationsNameTheirMoveOrSayTheyReobserve) {
  InProcessServer server;
  auto& stub = server.stub();
  const std::string id = Reset(stub, 5);
  ASSERT_TRUE(Observe(stub, id, std::nullopt, Vector(kObservation)).ok());
  const v1::GetBeliefResponse before = Belief(stub, id);
  ExpectCode(Observe(stub, id, std::nullopt, Vector(kObservation)),
             grpc::StatusCode::INVALID_ARGUMENT, "executed_action: is required");
  {
    grpc::ClientContext ctx;
    v1::ObserveAndPlanRequest req;
    req.set_session_id(id);
    *req.mutable_observation() = Vector(kObservation);
    v1::ObserveAndPlanResponse resp;
    ExpectCode(stub.ObserveAndPlan(&ctx, req, &resp), grpc::StatusCode::INVALID_ARGUMENT,
               "executed_action: is required");
  }
  {
    grpc::ClientContext ctx;
    v1::ObserveRequest req;
    req.set_session_id(id);
    req.set_executed_action(1);
    req.set_reobserve(true);
    *req.mutable_observation() = Vector(kObservation);
    v1::ObserveResponse resp;
    ExpectCode(stub.Observe(&ctx, req, &resp), grpc::StatusCode::INVALID_ARGUMENT, "set one");
  }
  ExpectSameBelief(before, Belief(stub, id));
  grpc::ClientContext ctx;
  v1::ObserveRequest req;
  req.set_session_id(id);
  req.set_reobserve(true);
  *req.mutable_observation() = Vector(kObservation);
  v1::ObserveResponse resp;
  const grpc::Status st = stub.Observe(&ctx, req, &resp);
  ASSERT_TRUE(st.ok()) << st.error_message();
  EXPECT_EQ(resp.step(), before.step());  // weights only: no motion step
}

TEST(PlanningServiceTest, PlanBeforeObserveIsFailedPrecondition) {
  InProcessServer server;
  auto& stub = server.stub();
  const std::string id = Reset(stub, 3);
  const v1::GetBeliefResponse before = Belief(stub, id);
  v1::PlanResponse plan;
  ExpectCode(Plan(stub, id, &plan), grpc::StatusCode::FAILED_PRECONDITION, "first observation");
  ExpectCode(Observe(stub, id, 2, Vector(kObservation)), grpc::StatusCode::FAILED_PRECONDITION,
             "before the first observation");
  ExpectSameBelief(before, Belief(stub, id));
}

}  // namespace
}  // namespace vts::server
