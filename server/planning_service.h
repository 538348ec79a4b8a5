// File: planning_service.h
// PlanningService: the vts.v1.PlannerService on gRPC's callback API. Handlers only convert and
// validate and hand the work to the WorkerPool (or finish RESOURCE_EXHAUSTED when its queue is
// full); workers lease the session from the SessionStore, build a StopCondition from the client
// deadline, the time budget and cancellation, call the Agent, commit, convert and Finish. Nothing
// here plans or touches particles: that is core/agent. Status codes: docs/service.md.
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <string>

#include "absl/status/status.h"
#include "server/metrics.h"
#include "server/model_registry.h"
#include "server/session_snapshot.h"
#include "server/session_store.h"
#include "server/worker_pool.h"
#include "vts/v1/planner.grpc.pb.h"

namespace vts::server {

class TokenTable;

struct ServiceOptions {
  int max_sessions = 1000;
  // Each tenant's cap on its live sessions unless its line of the tokens file gives its own;
  // 0: tenants are bounded by max_sessions alone. Needs `tokens`.
  int max_sessions_per_tenant = 0;
  std::chrono::milliseconds idle_timeout{std::chrono::minutes(10)};
  int workers = 2;
  // Search threads per decision: what a session uses unless its settings say otherwise, and the
  // most they may ask for (docs/service.md, "Workers and search threads").
  int search_threads = 1;
  int queue_capacity = 64;
  bool log_requests = true;  // one structured line per request on stderr
  // Set: every RPC needs `authorization: Bearer <token>` (UNAUTHENTICATED otherwise); the caller
  // keeps the table alive (and reloads it). Health is gRPC's own service and stays open.
  const TokenTable* tokens = nullptr;
  // LoadModels fails unless at least one learned bundle loads and none fails (a bad mount of the
  // models directory must fail start-up, not serve the oracles alone).
  bool require_models = false;
};

class Call;

// Makes the session store once the service can build agents (the Redis store restores sessions
// with them); null: sessions in memory.
using StoreFactory = std::function<std::unique_ptr<SessionStore>(SessionAgentFactory)>;

class PlanningService final : public v1::PlannerService::CallbackService {
 public:
  explicit PlanningService(ServiceOptions options);
  PlanningService(ServiceOptions options, StoreFactory make_store);
  ~PlanningService() override;

  // Loads and warms every source, then accepts sessions. Until it returns OK every session RPC is
  // UNAVAILABLE. A source that fails is logged as an error and listed with it by ListModels
  // (fatal with require_models). Call once.
  absl::Status LoadModels(const std::vector<ModelSource>& sources);
  // A later look at the repository (hot reload): loads what is new, retires what is gone
  // (ModelRegistry::Load). Sessions go on being served meanwhile; failures are logged and listed.
  void ReloadModels(const std::vector<ModelSource>& sources);
  bool ready() const { return ready_.load(std::memory_order_acquire); }
  // New sessions are refused (UNAVAILABLE) from now on; existing ones keep being served.
  void StartDraining() { draining_ = true; }
  // Finishes queued work and stops the workers; call after grpc::Server::Shutdown.
  void Shutdown() { pool_.Shutdown(); }

  ServiceMetrics& metrics() { return metrics_; }
  SessionStore& sessions() { return *store_; }

  grpc::ServerUnaryReactor* Reset(grpc::CallbackServerContext* ctx, const v1::ResetRequest* req,
                                  v1::ResetResponse* resp) override;
  grpc::ServerUnaryReactor* Observe(grpc::CallbackServerContext* ctx, const v1::ObserveRequest* req,
                                    v1::ObserveResponse* resp) override;
  grpc::ServerUnaryReactor* Plan(grpc::CallbackServerContext* ctx, const v1::PlanRequest* req,
                                 v1::PlanResponse* resp) override;
  grpc::ServerUnaryReactor* ObserveAndPlan(grpc::CallbackServerContext* ctx,
                                           const v1::ObserveAndPlanRequest* req,
                                           v1::ObserveAndPlanResponse* resp) override;
  grpc::ServerUnaryReactor* CloseSession(grpc::CallbackServerContext* ctx,
                                         const v1::CloseSessionRequest* req,
                                         v1::CloseSessionResponse* resp) override;
  grpc::ServerUnaryReactor* GetBelief(grpc::CallbackServerContext* ctx,
                                      const v1::GetBeliefRequest* req,
                                      v1::GetBeliefResponse* resp) override;
  grpc::ServerUnaryReactor* ListModels(grpc::CallbackServerContext* ctx,
                                       const v1::ListModelsRequest* req,
                                       v1::ListModelsResponse* resp) override;
  grpc::ServerUnaryReactor* GetWorld(grpc::CallbackServerContext* ctx,
                                     const v1::GetWorldRequest* req,
                                     v1::GetWorldResponse* resp) override;

 private:
  friend class Call;

// Makes the session store once the service can build agents (the Redis store restores sessions
// with them); null: sessions in memory.
using StoreFactory = std::function<std::unique_ptr<SessionStore>(SessionAgentFactory)>;
  absl::Status CheckReady() const;
  // Sets the session gauges from the store's counts; serialized, so the last writer read last.
  void RefreshSessionGauges();
  // False (and the call finished UNAUTHENTICATED) when tokens are required and missing or wrong.
  bool Admit(const grpc::CallbackServerContext& ctx, Call* call);
  // Admit plus the gRPC thread's checks of a call on a session (ready, a well-formed session id).
  // False when the call was finished here with the reason.
  bool AdmitSessionCall(const grpc::CallbackServerContext& ctx, Call* call,
                        const std::string& session_id);
  // A fresh agent on `entry`, as Reset makes it (and as a stored session is rebuilt before its
  // state is restored).
  absl::StatusOr<std::unique_ptr<agent::Agent>> MakeAgent(const ModelEntry& entry,
                                                          const v1::PlannerSettings& settings,
                                                          const v1::FilterSettings& filter,
                                                          const domain::TaskOverrides& task,
                                                          uint64_t seed) const;
  // The options a session starts from: the model's defaults, with the server's search threads.
  agent::AgentOptions BaseOptions(const ModelEntry& entry) const;
  // INVALID_ARGUMENT naming settings.threads when `options` ask for more than search_threads.
  absl::Status CheckSearchThreads(const planner::PlannerOptions& options) const;
  // Where Observe and ObserveAndPlan write; functions because parsing a replayed response
  // replaces the sub-messages.
  struct ResponseParts {
    std::function<v1::ObserveResponse*()> observe;
    std::function<v1::PlanResponse*()> plan;  // null for Observe
  };
  // Observe and ObserveAndPlan (Request is either's message: the same observe fields), which
  // differ only in `settings` (null: no plan) and where they write. ObserveWork runs on a worker.
  template <typename Request>
  grpc::ServerUnaryReactor* ObserveCall(const char* rpc, grpc::CallbackServerContext* ctx,
                                        const Request* req, google::protobuf::Message* whole_resp,
                                        const v1::PlannerSettings* settings, ResponseParts parts);
  template <typename Request>
  absl::Status ObserveWork(grpc::CallbackServerContext* ctx, Call* call, const Request& req,
                           const v1::PlannerSettings* settings, planner::PlannerWorkspace& ws,
                           std::chrono::microseconds waited, google::protobuf::Message* whole_resp,
                           const ResponseParts& parts);
  // Queues `work` (run on a worker, returning the call's final status) or finishes the call with
  // RESOURCE_EXHAUSTED at once.
  void Submit(
      Call* call,
      std::function<absl::Status(planner::PlannerWorkspace&, std::chrono::microseconds)> work);

  ServiceOptions options_;
  ServiceMetrics metrics_;
  std::mutex gauges_mutex_;  // outlives store_, whose expiry thread refreshes the gauges
  ModelRegistry registry_;
  std::unique_ptr<SessionStore> store_;
  WorkerPool pool_;
  std::atomic<bool> ready_{false};
  std::atomic<bool> draining_{false};
};

}  // namespace vts::server
