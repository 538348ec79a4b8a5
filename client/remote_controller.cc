// File: remote_controller.cc
// Errors come back as absl::Status through the shared code table, so a remote failure reads like
// the same failure in-process (INVALID_ARGUMENT stays INVALID_ARGUMENT).
#include "client/remote_controller.h"

#include <grpcpp/grpcpp.h>

#include "client/session_calls.h"
#include "wire/proto_convert.h"
#include "wire/status_convert.h"

namespace vts::client {

RemoteController::RemoteController(std::shared_ptr<v1::PlannerService::StubInterface> stub,
                                   RemoteOptions options)
    : stub_(std::move(stub)), options_(std::move(options)) {}

RemoteController::~RemoteController() {
  if (session_id_.empty()) return;
  CloseSession(*stub_, session_id_, std::chrono::system_clock::now() + std::chrono::seconds(5));
}

absl::Status RemoteController::Reset(uint64_t seed) {
  v1::ResetRequest req;
  req.set_model(options_.model);
  req.set_seed(seed);
  *req.mutable_settings() = options_.settings;
  *req.mutable_task() = options_.task;
  req.set_session_id(session_id_);
  v1::ResetResponse resp;
  // A restart is safe to repeat; a lost reply to a create leaves an orphan session that expires.
  const grpc::Status status = WithRetries(
      options_.retry,
      [&] {
        grpc::ClientContext ctx;
        return stub_->Reset(&ctx, req, &resp);
      },
      &retries_);
  if (!status.ok()) return wire::ToAbslStatus(status);
  session_id_ = resp.session_id();
  step_ = 0;
  return absl::OkStatus();
}

absl::StatusOr<eval::Decision> RemoteController::Decide(std::optional<int> executed_action,
                                                        const Observation& observation) {
  const v1::ObserveAndPlanRequest req =
      DecisionRequest(session_id_, executed_action, step_, observation);
  v1::ObserveAndPlanResponse resp;
  const auto start = std::chrono::steady_clock::now();
  const grpc::Status status = WithRetries(
      options_.retry,
      [&] {
        grpc::ClientContext ctx;
        if (options_.deadline.count() > 0) {
          ctx.set_deadline(std::chrono::system_clock::now() + options_.deadline);
        }
        return stub_->ObserveAndPlan(&ctx, req, &resp);
      },
      &retries_);
  round_trip_ms_.push_back(
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  if (!status.ok()) return wire::ToAbslStatus(status);
  step_ = resp.observe().step();
  eval::Decision decision;
  decision.plan = wire::PlanFromProto(resp.plan());
  decision.action = resp.plan().action();
  decision.plan_ms = resp.observe().update_ms() + resp.plan().diagnostics().elapsed_ms();
  const auto& mean = resp.observe().belief_mean();
  decision.belief_mean = Eigen::Map<const Eigen::RowVectorXf>(mean.data(), mean.size());
  return decision;
}

absl::StatusOr<ParticleSet> RemoteController::Belief() {
  v1::GetBeliefRequest req;
  req.set_session_id(session_id_);
  v1::GetBeliefResponse resp;
  const grpc::Status status = WithRetries(options_.retry, [&] {
    grpc::ClientContext ctx;
    return stub_->GetBelief(&ctx, req, &resp);
  });
  if (!status.ok()) return wire::ToAbslStatus(status);
  return wire::BeliefFromProto(resp);
}

}  // namespace vts::client
