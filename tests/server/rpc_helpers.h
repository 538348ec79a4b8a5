// File: rpc_helpers.h
// Small synchronous wrappers around the vts.v1 stub for the service tests: reset a session, send an
// observation, plan, read the belief, and compare a status with a code and a message fragment.
#pragma once

#include <gmock/gmock.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

#include "vts/v1/planner.grpc.pb.h"

namespace vts::server::testing {

using ::testing::HasSubstr;

inline const std::vector<float> kObservation = {1.0f, 0.25f, 1.0f, 0.25f};  // from (1.0, 0.25)

inline v1::Observation Vector(const std::vector<float>& values) {
  v1::Observation o;
  o.mutable_vector()->mutable_values()->Assign(values.begin(), values.end());
  return o;
}

inline std::string Reset(v1::PlannerService::Stub& stub, uint64_t seed,
                         grpc::Status* status = nullptr, const v1::PlannerSettings& settings = {},
                         const v1::FilterSettings& filter = {}) {
  grpc::ClientContext ctx;
  v1::ResetRequest req;
  req.set_model("floor/oracle");
  req.set_seed(seed);
  *req.mutable_settings() = settings;
  *req.mutable_filter() = filter;
  v1::ResetResponse resp;
  grpc::Status st = stub.Reset(&ctx, req, &resp);
  if (status != nullptr)
    *status = st;
  else
    EXPECT_TRUE(st.ok()) << st.error_message();
  return resp.session_id();
}

// A new session on `model`: the whole response (its effective settings among them); expects OK.
inline v1::ResetResponse NewSession(v1::PlannerService::Stub& stub, const std::string& model,
                                    const v1::PlannerSettings& settings = {},
                                    const v1::FilterSettings& filter = {}) {
  grpc::ClientContext ctx;
  v1::ResetRequest req;
  req.set_model(model);
  *req.mutable_settings() = settings;
  *req.mutable_filter() = filter;
  v1::ResetResponse resp;
  const grpc::Status st = stub.Reset(&ctx, req, &resp);
  EXPECT_TRUE(st.ok()) << model << ": " << st.error_message();
  return resp;
}

inline grpc::Status Observe(v1::PlannerService::Stub& stub, const std::string& id,
                            std::optional<int> action, const v1::Observation& observation) {
  grpc::ClientContext ctx;
  v1::ObserveRequest req;
  req.set_session_id(id);
  if (action) req.set_executed_action(*action);
  *req.mutable_observation() = observation;
  v1::ObserveResponse resp;
  return stub.Observe(&ctx, req, &resp);
}

inline grpc::Status Plan(v1::PlannerService::Stub& stub, const std::string& id,
                         v1::PlanResponse* resp, const v1::PlannerSettings& settings = {}) {
  grpc::ClientContext ctx;
  v1::PlanRequest req;
  req.set_session_id(id);
  *req.mutable_settings() = settings;
  return stub.Plan(&ctx, req, resp);
}

inline v1::GetBeliefResponse Belief(v1::PlannerService::Stub& stub, const std::string& id) {
  grpc::ClientContext ctx;
  v1::GetBeliefRequest req;
  req.set_session_id(id);
  v1::GetBeliefResponse resp;
  EXPECT_TRUE(stub.GetBelief(&ctx, req, &resp).ok());
  return resp;
}

inline void ExpectSameBelief(const v1::GetBeliefResponse& a, const v1::GetBeliefResponse& b) {
  EXPECT_EQ(a.step(), b.step());
  EXPECT_EQ(a.SerializeAsString(), b.SerializeAsString());
}

inline void ExpectCode(const grpc::Status& st, grpc::StatusCode code, const std::string& message) {
  EXPECT_EQ(st.error_code(), code) << st.error_message();
  EXPECT_THAT(st.error_message(), HasSubstr(message));
}

}  // namespace vts::server::testing
