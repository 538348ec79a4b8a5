// File: test_server.h
// InProcessServer: a PlanningService behind a real gRPC server on 127.0.0.1 (port 0), with stubs
// for the planner and health services, for tests. Models are loaded (and health turned SERVING)
// by Start() unless `load_models` is false, so a test can observe the warm-up state.
#pragma once

#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <memory>

#include "grpc/health/v1/health.grpc.pb.h"
#include "server/grpc_server.h"
#include "server/planning_service.h"

namespace vts::server::testing {

class InProcessServer {
 public:
  explicit InProcessServer(ServiceOptions options = DefaultOptions(), bool load_models = true,
                           StoreFactory make_store = nullptr) {
    service_ = std::make_unique<PlanningService>(options, std::move(make_store));
    auto running = StartGrpcServer({}, service_.get());
    EXPECT_TRUE(running.ok()) << running.status();
    running_ = std::move(*running);
    channel_ = grpc::CreateChannel("127.0.0.1:" + std::to_string(running_.port),
                                   grpc::InsecureChannelCredentials());
    stub_ = v1::PlannerService::NewStub(channel_);
    health_ = grpc::health::v1::Health::NewStub(channel_);
    if (load_models) LoadModels();
  }
  ~InProcessServer() {
    running_.server->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(5));
    service_->Shutdown();
  }

  // The oracles, plus the bundles under `models_dir` if given.
  void LoadModels(const std::string& models_dir = "") {
    ASSERT_TRUE(service_->LoadModels(ListModelSources(models_dir)).ok());
    running_.SetServing(true);
  }

  static ServiceOptions DefaultOptions() {
    ServiceOptions o;
    o.max_sessions = 16;
    o.workers = 2;
    o.queue_capacity = 16;
    o.log_requests = false;
    return o;
  }

  // For the whole server ("") or one service by its full name.
  grpc::health::v1::HealthCheckResponse::ServingStatus Health(const std::string& service = "") {
    grpc::ClientContext ctx;
    grpc::health::v1::HealthCheckRequest req;
    req.set_service(service);
    grpc::health::v1::HealthCheckResponse resp;
    const grpc::Status st = health_->Check(&ctx, req, &resp);
    EXPECT_TRUE(st.ok()) << "health of '" << service << "': " << st.error_message();
    return resp.status();
  }

  // Health only: the server keeps answering every call, as in a lame duck.
  void SetServing(bool serving) { running_.SetServing(serving); }
  std::string address() const { return "127.0.0.1:" + std::to_string(running_.port); }

  PlanningService& service() { return *service_; }
  v1::PlannerService::Stub& stub() { return *stub_; }
  std::shared_ptr<v1::PlannerService::Stub> shared_stub() {
    return v1::PlannerService::NewStub(channel_);
  }

 private:
  std::unique_ptr<PlanningService> service_;
  RunningServer running_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::PlannerService::Stub> stub_;
  std::unique_ptr<grpc::health::v1::Health::Stub> health_;
};

}  // namespace vts::server::testing
