// File: planning_service.cc
// Handlers of vts.v1.PlannerService. Each one validates what it can on the gRPC thread (cheap,
// never blocking), looks up the session, and queues the rest on the worker pool; the worker takes
// the session mutex (calls on one session wait for each other, see session_store.h), converts an
// observation against the session's model (an image must have its shape before it is decoded),
// calls the Agent through session_ops and finishes the call. A call that fails validation changes
// nothing.
#include "server/planning_service.h"

#include "absl/strings/str_cat.h"
#include "core/agent/tuned_options.h"
#include "server/auth.h"
#include "server/call.h"
#include "server/log.h"
#include "server/proto_convert.h"
#include "server/session_ops.h"
#include "wire/client_text.h"

namespace vts::server {

PlanningService::PlanningService(ServiceOptions options)
    : options_(options),
      store_(options.max_sessions, options.idle_timeout),
      pool_(options.workers, options.queue_capacity) {
  store_.on_size_changed = [this](int n) { metrics_.SetActiveSessions(n); };
  store_.on_expired = [this](int n) { metrics_.AddExpiredSessions(n); };
  store_.on_rejected = [this] { metrics_.AddRejectedSession(); };
  store_.StartExpiry();
}

PlanningService::~PlanningService() { pool_.Shutdown(); }

absl::Status PlanningService::LoadModels(const std::vector<ModelSource>& sources) {
  int learned = 0;
  for (const ModelSource& source : sources) {
    absl::StatusOr<ModelEntry> entry = LoadAndWarm(source);
    if (!entry.ok()) {
      absl::Status error(entry.status().code(),
                         absl::StrCat("model '", source.name, "': ", entry.status().message()));
      LogLine(LogLevel::kError,
              {{"event", "model_failed"}, {"model", source.name}, {"detail", error.ToString()}});
      if (options_.require_models) return error;
      registry_.AddFailed({source.name, source.domain, std::move(error)});
      continue;
    }
    LogLine(LogLevel::kInfo, {{"event", "model_loaded"}, {"model", source.name},
                              {"domain", source.domain}});
    learned += entry->model->specs().learned;
    registry_.Add(std::move(*entry));
  }
  if (options_.require_models && learned == 0) {
    return absl::FailedPreconditionError(
        "--require_models: no learned model bundle loaded, only the analytic oracles");
  }
  ready_.store(true, std::memory_order_release);
  return absl::OkStatus();
}

bool PlanningService::Admit(const grpc::CallbackServerContext& ctx, Call* call) {
  if (options_.tokens == nullptr) return true;
  absl::StatusOr<std::string> tenant = options_.tokens->Authenticate(ctx);
  if (!tenant.ok()) {
    call->Done(tenant.status());
    return false;
  }
  // TODO(lead's store): sessions are not yet owned by a tenant; until then a token admits to
  // every session, and per-tenant caps do not exist.
  call->set_tenant(std::move(*tenant));
  return true;
}

absl::Status PlanningService::CheckReady() const {
  if (!ready()) return absl::UnavailableError("the server is still loading and warming its models");
  return absl::OkStatus();
}

absl::StatusOr<std::shared_ptr<Session>> PlanningService::Lookup(const std::string& id) {
  if (absl::Status st = CheckReady(); !st.ok()) return st;
  if (id.empty()) return absl::InvalidArgumentError("session_id: is empty");
  if (absl::Status st = wire::CheckNameLength("session_id", id); !st.ok()) return st;
  return store_.Get(id);
}

void PlanningService::Submit(
    Call* call,
    std::function<absl::Status(planner::PlannerWorkspace&, std::chrono::microseconds)> work) {
  const bool queued =
      pool_.TrySubmit([this, call, work = std::move(work)](planner::PlannerWorkspace& ws,
                                                           std::chrono::microseconds waited) {
        metrics_.ObserveQueueWait(std::chrono::duration<double>(waited).count());
        metrics_.SetQueueDepth(pool_.queued());
        call->Done(work(ws, waited));
      });
  metrics_.SetQueueDepth(pool_.queued());
  if (!queued) {
    call->Done(absl::ResourceExhaustedError(
        "the planning queue is full; retry with backoff or add workers (--queue_capacity)"));
  }
}

grpc::ServerUnaryReactor* PlanningService::Reset(grpc::CallbackServerContext* ctx,
                                                 const v1::ResetRequest* req,
                                                 v1::ResetResponse* resp) {
  Call* call = new Call("Reset", req->session_id(), metrics_, options_.log_requests);
  if (!Admit(*ctx, call)) return call;
  absl::Status st = CheckReady();
  if (st.ok()) st = wire::CheckNameLength("model", req->model());
  if (st.ok()) st = wire::CheckNameLength("session_id", req->session_id());
  absl::StatusOr<const ModelEntry*> entry = absl::UnknownError("");
  absl::StatusOr<agent::AgentOptions> options = absl::UnknownError("");
  absl::StatusOr<domain::TaskOverrides> task = absl::UnknownError("");
  if (st.ok()) st = (entry = registry_.Find(req->model())).status();
  if (st.ok()) call->set_model(req->model());
  if (st.ok()) {
    options = ApplySettings(req->settings(), agent::TunedAgentOptions((*entry)->domain_name),
                            /*allow_filter=*/true, "settings");
    st = options.status();
  }
  if (st.ok()) st = (task = TaskFromProto(req->task(), "task")).status();
  std::shared_ptr<Session> existing;
  if (st.ok() && !req->session_id().empty()) {
    absl::StatusOr<std::shared_ptr<Session>> found = store_.Get(req->session_id());
    st = found.status();
    if (found.ok()) existing = *found;
  } else if (st.ok() && draining_) {
    st = absl::UnavailableError("the server is draining and accepts no new sessions");
  } else if (st.ok()) {
    st = store_.CheckRoom();
  }
  if (!st.ok()) {
    call->Done(st);
    return call;
  }
  Submit(call,
         [this, call, req, resp, entry = *entry, options = *options, task = *task, existing](
             planner::PlannerWorkspace&, std::chrono::microseconds) -> absl::Status {
           absl::StatusOr<std::unique_ptr<agent::Agent>> agent =
               MakeSessionAgent(*entry, task, options, req->seed());
           if (!agent.ok()) return agent.status();
           const domain::DomainSpec& spec = (*agent)->domain().spec();
           std::string id;
           if (existing != nullptr) {
             std::lock_guard<std::mutex> lock(existing->mutex);
             existing->agent = std::move(*agent);
             existing->model = entry->name;
             id = existing->id;
           } else {
             absl::StatusOr<std::shared_ptr<Session>> created =
                 store_.Create(entry->name, std::move(*agent));
             if (!created.ok()) return created.status();
             id = (*created)->id;
             call->set_session(id);
           }
           resp->set_session_id(id);
           resp->set_model(entry->name);
           resp->set_domain(spec.name);
           resp->set_num_actions(spec.num_actions);
           resp->set_observation_dim(spec.observation_dim);
           SettingsToProto(options, resp->mutable_settings());
           return absl::OkStatus();
         });
  return call;
}

grpc::ServerUnaryReactor* PlanningService::Observe(grpc::CallbackServerContext* ctx,
                                                   const v1::ObserveRequest* req,
                                                   v1::ObserveResponse* resp) {
  Call* call = new Call("Observe", req->session_id(), metrics_, options_.log_requests);
  if (!Admit(*ctx, call)) return call;
  absl::StatusOr<std::shared_ptr<Session>> session = Lookup(req->session_id());
  if (!session.ok()) {
    call->Done(session.status());
    return call;
  }
  Submit(call, [this, ctx, call, req, resp, session = *session](planner::PlannerWorkspace&,
                                                                std::chrono::microseconds) {
    std::lock_guard<std::mutex> lock(session->mutex);
    call->set_model(session->model);
    if (absl::Status st = CheckStillWanted(ctx->deadline(), call->cancelled()); !st.ok()) return st;
    // Decoded here, under the lock: the image must have the session's model's shape.
    absl::StatusOr<Observation> observation =
        ObservationFromProto(req->observation(), session->agent->domain().spec());
    if (!observation.ok()) return observation.status();
    absl::StatusOr<std::optional<int>> action = ExecutedMove(*session, *req);
    if (!action.ok()) return action.status();
    return ObserveLocked(*session, *action, *observation, metrics_, resp);
  });
  return call;
}

grpc::ServerUnaryReactor* PlanningService::Plan(grpc::CallbackServerContext* ctx,
                                                const v1::PlanRequest* req,
                                                v1::PlanResponse* resp) {
  Call* call = new Call("Plan", req->session_id(), metrics_, options_.log_requests);
  if (!Admit(*ctx, call)) return call;
  absl::StatusOr<std::shared_ptr<Session>> session = Lookup(req->session_id());
  if (!session.ok()) {
    call->Done(session.status());
    return call;
  }
  Submit(call, [this, ctx, call, req, resp, session = *session](planner::PlannerWorkspace& ws,
                                                                std::chrono::microseconds waited) {
    std::lock_guard<std::mutex> lock(session->mutex);
    call->set_model(session->model);
    absl::StatusOr<PlanSetup> setup =
        PreparePlan(*session, req->settings(), ctx->deadline(), call->cancelled());
    if (!setup.ok()) return setup.status();
    resp->mutable_diagnostics()->set_queue_ms(waited.count() / 1000.0);
    return PlanLocked(*session, std::move(*setup), ws, metrics_, resp);
  });
  return call;
}

grpc::ServerUnaryReactor* PlanningService::ObserveAndPlan(grpc::CallbackServerContext* ctx,
                                                          const v1::ObserveAndPlanRequest* req,
                                                          v1::ObserveAndPlanResponse* resp) {
  Call* call = new Call("ObserveAndPlan", req->session_id(), metrics_, options_.log_requests);
  if (!Admit(*ctx, call)) return call;
  absl::StatusOr<std::shared_ptr<Session>> session = Lookup(req->session_id());
  if (!session.ok()) {
    call->Done(session.status());
    return call;
  }
  Submit(call, [this, ctx, call, req, resp, session = *session](planner::PlannerWorkspace& ws,
                                                                std::chrono::microseconds waited) {
    std::lock_guard<std::mutex> lock(session->mutex);
    call->set_model(session->model);
    // Observation, settings and deadline are checked before the belief changes.
    if (absl::Status st = CheckStillWanted(ctx->deadline(), call->cancelled()); !st.ok()) return st;
    absl::StatusOr<Observation> observation =
        ObservationFromProto(req->observation(), session->agent->domain().spec());
    if (!observation.ok()) return observation.status();
    absl::StatusOr<PlanSetup> setup =
        PreparePlan(*session, req->settings(), ctx->deadline(), call->cancelled());
    if (!setup.ok()) return setup.status();
    absl::StatusOr<std::optional<int>> action = ExecutedMove(*session, *req);
    if (!action.ok()) return action.status();
    absl::Status st =
        ObserveLocked(*session, *action, *observation, metrics_, resp->mutable_observe());
    if (!st.ok()) return st;
    resp->mutable_plan()->mutable_diagnostics()->set_queue_ms(waited.count() / 1000.0);
    return PlanLocked(*session, std::move(*setup), ws, metrics_, resp->mutable_plan());
  });
  return call;
}

grpc::ServerUnaryReactor* PlanningService::CloseSession(grpc::CallbackServerContext* ctx,
                                                        const v1::CloseSessionRequest* req,
                                                        v1::CloseSessionResponse* resp) {
  Call* call = new Call("CloseSession", req->session_id(), metrics_, options_.log_requests);
  if (!Admit(*ctx, call)) return call;
  absl::Status st = CheckReady();
  // Closing only unlinks the session; a call in flight keeps its shared_ptr and completes.
  if (st.ok()) st = wire::CheckNameLength("session_id", req->session_id());
  if (st.ok()) st = store_.Close(req->session_id());
  call->Done(st);
  return call;
}

grpc::ServerUnaryReactor* PlanningService::GetBelief(grpc::CallbackServerContext* ctx,
                                                     const v1::GetBeliefRequest* req,
                                                     v1::GetBeliefResponse* resp) {
  Call* call = new Call("GetBelief", req->session_id(), metrics_, options_.log_requests);
  if (!Admit(*ctx, call)) return call;
  absl::StatusOr<std::shared_ptr<Session>> session = Lookup(req->session_id());
  if (!session.ok()) {
    call->Done(session.status());
    return call;
  }
  Submit(call, [resp, session = *session](planner::PlannerWorkspace&, std::chrono::microseconds) {
    std::lock_guard<std::mutex> lock(session->mutex);
    BeliefToProto(session->agent->belief(), resp);
    return absl::OkStatus();
  });
  return call;
}

grpc::ServerUnaryReactor* PlanningService::ListModels(grpc::CallbackServerContext* ctx,
                                                      const v1::ListModelsRequest* req,
                                                      v1::ListModelsResponse* resp) {
  Call* call = new Call("ListModels", "", metrics_, options_.log_requests);
  if (!Admit(*ctx, call)) return call;
  absl::Status st = CheckReady();
  if (st.ok()) {
    for (const auto& [name, entry] : registry_.entries()) {
      const domain::DomainSpec& spec = entry.default_domain->spec();
      v1::ModelInfo* info = resp->add_models();
      info->set_name(name);
      info->set_domain(spec.name);
      info->set_learned(entry.model->specs().learned);
      info->set_num_actions(spec.num_actions);
      info->set_state_dim(spec.state_dim);
      info->set_observation_dim(spec.observation_dim);
      info->set_image_height(spec.image_height);
      info->set_image_width(spec.image_width);
      info->set_image_channels(spec.image_channels);
    }
    for (const auto& [name, failed] : registry_.failed()) {
      v1::ModelInfo* info = resp->add_models();
      info->set_name(name);
      info->set_domain(failed.domain);
      info->set_error(failed.error.ToString());
    }
  }
  call->Done(st);
  return call;
}

}  // namespace vts::server
